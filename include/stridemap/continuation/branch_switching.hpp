// Branch switching at a period-doubling point (COCO's PD2...: from a period-doubling point to the
// doubled branch).
//
// At a period-doubling point (x*, p*) of F with critical eigenvector v (F_x v = -v), the doubled map
// F o F has the multiplier +1 with the same eigenvector: (x*, p*) is a pitchfork point of F o F, where
// the period-2 branch crosses the period-1 branch with tangent (v, 0). The period-2 branch is started
// there: its first point is (x*, p*) itself (multipliers: the squares of the period-1 multipliers, one
// of them +1), with tangent (v, 0); the first PALC step then lands on the period-2 branch at distance
// ds along v, where p - p* is O(ds^2). Fold detection is skipped on that first interval (the test
// function is zero at the switch point by construction).
#pragma once

#include "stridemap/continuation/continuation.hpp"

namespace stridemap {

// `doubled` is F o F (ParametricMap::doubled() of the map whose branch holds `pd`); `pd` a located
// period-doubling point. `sign` = +1 / -1 picks x* + ds v or x* - ds v (the two halves of one
// period-2 orbit). opt.ds is the first step along v.
Branch pd_to_doubled_branch(ParametricMap& doubled, const Bifurcation& pd, const ContinuationOptions& opt,
                            int sign = 1);

}  // namespace stridemap
