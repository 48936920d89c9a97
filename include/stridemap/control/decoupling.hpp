// Decoupling control tau_dcp = M* qdd + C* qd, Eqs. (5)-(7): cancels the roll-to-pitch coupling
// (first column of the pitch rows of M and C). Because tau_dcp contains qdd, it is never evaluated
// with a lagged acceleration: the closed-loop solver moves M* qdd to the left-hand side and solves
// (M - M*) qdd = ... (see control/closed_loop.hpp). These helpers give both pieces.
#pragma once

#include <Eigen/Dense>

namespace stridemap {

// M - M*: the inertia matrix with the pitch rows' roll column removed (Eq. 5).
template <class T>
Eigen::Matrix<T, 3, 3> decoupled_inertia(const Eigen::Matrix<T, 3, 3>& M) {
  Eigen::Matrix<T, 3, 3> A = M;
  A(1, 0) = T(0.0);
  A(2, 0) = T(0.0);
  return A;
}

// C* qd (Eq. 6): the coupling velocity terms of the pitch rows.
template <class T>
Eigen::Matrix<T, 3, 1> decoupling_velocity_torque(const Eigen::Matrix<T, 3, 3>& C, const Eigen::Matrix<T, 3, 1>& qd) {
  return Eigen::Matrix<T, 3, 1>(T(0.0), C(1, 0) * qd[0], C(2, 0) * qd[0]);
}

// The full tau_dcp of Eq. (7), for recording once qdd is known.
template <class T>
Eigen::Matrix<T, 3, 1> decoupling_torque(const Eigen::Matrix<T, 3, 3>& M, const Eigen::Matrix<T, 3, 3>& C,
                                         const Eigen::Matrix<T, 3, 1>& qd, const Eigen::Matrix<T, 3, 1>& qdd) {
  return Eigen::Matrix<T, 3, 1>(T(0.0), M(1, 0) * qdd[0] + C(1, 0) * qd[0], M(2, 0) * qdd[0] + C(2, 0) * qd[0]);
}

}  // namespace stridemap
