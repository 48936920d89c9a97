// Quintic roll reference of Eq. (26) from its boundary conditions (see the header).
#include "stridemap/control/spline_roll.hpp"

#include <Eigen/Dense>

namespace stridemap {

void SplineRollReference::set(const SplineRollParams& p) {
  p_ = p;
  const double T = p.duration;
  a_ = {p.q1_start, p.qd1_start, 0.0, 0.0, 0.0, 0.0};  // qdd1d(0) = 0
  // conditions at t_f: q, qd, qdd (= 0) for the remaining coefficients a3, a4, a5
  Eigen::Matrix3d A;
  A << std::pow(T, 3), std::pow(T, 4), std::pow(T, 5), 3 * T * T, 4 * std::pow(T, 3), 5 * std::pow(T, 4), 6 * T,
      12 * T * T, 20 * std::pow(T, 3);
  const Eigen::Vector3d b(p.q1_end - p.q1_start - p.qd1_start * T, p.qd1_end - p.qd1_start, 0.0);
  const Eigen::Vector3d c = A.partialPivLu().solve(b);
  a_[3] = c[0];
  a_[4] = c[1];
  a_[5] = c[2];
}

}  // namespace stridemap
