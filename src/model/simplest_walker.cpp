// simplest_walker: physical validity of the heel-strike impact (see the header).
#include "stridemap/model/simplest_walker.hpp"

namespace stridemap {

// Hip at (-sin theta, cos theta) from the stance foot; at heel strike the new foot is at
// (-2 sin theta, 0) and the new leg points along (sin theta, cos theta). The massless leg transmits an
// impulse along itself: P = -v- . e_new = theta' sin(2 theta) per unit hip mass, and the hip then
// separates from the old foot at the rate v+ . e_old = P cos(2 theta).
void SimplestWalker::impact_validity(const Eigen::Vector4d& xm, double& normal_impulse, double& trailing_lift) const {
  normal_impulse = xm[2] * std::sin(2.0 * xm[0]);
  trailing_lift = normal_impulse * std::cos(2.0 * xm[0]);
}

}  // namespace stridemap
