// Many steps in a row: the walker's motion from an initial post-impact state, step after step, until
// the requested number of steps or a labelled fall. Step k may be disturbed (hybrid/disturbance.hpp):
// `disturbance(k)` gives its disturbance or nullptr; without the callback no step is disturbed.
#pragma once

#include <functional>
#include <vector>

#include "stridemap/hybrid/disturbance.hpp"
#include "stridemap/hybrid/simulator.hpp"

namespace stridemap {

template <int N> struct WalkResult {
  Outcome outcome = Outcome::kWalking;
  std::string detail;
  long steps_completed = 0;
  std::vector<StepResult<N>> steps;  // completed steps, then the failed one (if any)
};

template <class System>
WalkResult<System::N> walk(HybridSimulator<System>& sim, const typename System::State& x0, const Mode& m0, long n,
                           TrajectoryRecorder* rec = nullptr,
                           const std::function<const StepDisturbance*(long step)>& disturbance = {}) {
  WalkResult<System::N> w;
  typename System::State x = x0;
  Mode m = m0;
  for (long k = 0; k < n; ++k) {
    StepResult<System::N> s = sim.step(x, m, false, rec, disturbance ? disturbance(k) : nullptr);
    w.steps.push_back(s);
    if (s.outcome != Outcome::kWalking) {
      w.outcome = s.outcome;
      w.detail = s.detail;
      return w;
    }
    ++w.steps_completed;
    x = s.x_plus;
    m = s.mode_plus;
  }
  return w;
}

}  // namespace stridemap
