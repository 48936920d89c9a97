// biped3d heel strike: the fully inelastic impact of Eq. (2), the relabelling of Eq. (24) and the
// left/right mirror, plus the inverse map used by the paper's Eq. (25).
//
// The impact is solved as an impulsive problem in extended coordinates qe = (p, q), p the stance-foot
// position (Westervelt, Grizzle et al., "Feedback Control of Dynamic Bipeds", ch. 3):
//     Me(q) (qde+ - qde-) = E^T F,   E qde+ = 0,   qde- = (0, qd-),
// where E = [I, d r_toe/dq] is the Jacobian of the new contact point and F the ground impulse.
// Consequences (tests): the angular momentum about the impact point is conserved in its roll (x) and
// pitch (R e_y) components; its yaw component is not, because the model has no yaw freedom (the flat
// stance foot holds yaw). Kinetic energy is lost, never gained. Everything is templated on the scalar so
// that the reset Jacobian of the saltation matrix comes from automatic differentiation.
#pragma once

#include "stridemap/model/biped3d.hpp"
#include "stridemap/model/dense_solve.hpp"

namespace stridemap {

template <class T> struct Biped3dImpactResult {
  Vec3T<T> q_plus;                 // post-impact joint angles, new support (relabelled, Eq. 24)
  Vec3T<T> qd_plus;                // post-impact joint rates, new support
  Vec3T<T> qd_minus_old_stance;    // joint rates just after impact in the *old* labelling
  Vec3T<T> impulse;                // ground impulse on the new stance foot [N s], ground frame
  Vec3T<T> trailing_foot_velocity; // velocity of the old stance foot just after impact [m/s]
  int side_plus = 0;               // new support side
};

// Jacobian of a rolled-frame point (x(q2,q3), y const, z(q2,q3)) mapped to the ground frame.
template <class T>
Mat3T<T> biped3d_rolled_jacobian(const T& S1, const T& C1, const T& y, const T& z, const T& dx2,
                                 const T& dx3, const T& dz2, const T& dz3) {
  Mat3T<T> J;
  J(0, 0) = T(0.0);
  J(1, 0) = -S1 * y + C1 * z;
  J(2, 0) = -C1 * y - S1 * z;
  J(0, 1) = dx2;
  J(0, 2) = dx3;
  J(1, 1) = S1 * dz2;
  J(1, 2) = S1 * dz3;
  J(2, 1) = C1 * dz2;
  J(2, 2) = C1 * dz3;
  return J;
}

// Relabelling of Eq. (24): new stance pitch = old swing-leg pitch, hip angle negated, roll shared.
template <class T>
Vec3T<T> biped3d_relabel(const Vec3T<T>& v) {
  return Vec3T<T>(v[0], v[1] + v[2], -v[2]);
}
template <class T>
Vec3T<T> biped3d_unrelabel(const Vec3T<T>& v) {  // inverse of biped3d_relabel
  return Vec3T<T>(v[0], v[1] + v[2], -v[2]);
}

template <class T>
Biped3dImpactResult<T> biped3d_impact(const Biped3d& model, const Vec3T<T>& q, const Vec3T<T>& qd,
                                      int sigma) {
  using std::cos;
  using std::sin;
  const Biped3dParams& p = model.params();
  const double mt = p.total_mass();
  const T S1 = sin(q[0]), C1 = cos(q[0]), S2 = sin(q[1]), C2 = cos(q[1]);
  const T S23 = sin(q[1] + q[2]), C23 = cos(q[1] + q[2]);
  const double be = model.beta(), ga = model.gamma(), al = model.alpha();
  // CoM Jacobian: sum m x = beta S2 - gamma S23, sum m y = sigma alpha, sum m z = beta C2 - gamma C23.
  const Mat3T<T> Jc = biped3d_rolled_jacobian<T>(S1, C1, T(sigma * al / mt), (be * C2 - ga * C23) / mt,
                                                 (be * C2 - ga * C23) / mt, T(-ga / mt) * C23,
                                                 (-be * S2 + ga * S23) / mt, (ga / mt) * S23);
  const Mat3T<T> Jt = biped3d_rolled_jacobian<T>(S1, C1, T(sigma * p.l2), p.l1 * C2 - p.l3 * C23,
                                                 p.l1 * C2 - p.l3 * C23, -p.l3 * C23, -p.l1 * S2 + p.l3 * S23,
                                                 p.l3 * S23);
  const Mat3T<T> M = model.mass_matrix(q, sigma);

  // [Me -E^T; E 0] [qde+; F] = [Me qde-; 0]
  Eigen::Matrix<T, 9, 9> A = Eigen::Matrix<T, 9, 9>::Zero();
  A.template block<3, 3>(0, 0) = mt * Mat3T<T>::Identity();
  A.template block<3, 3>(0, 3) = mt * Jc;
  A.template block<3, 3>(3, 0) = mt * Jc.transpose();
  A.template block<3, 3>(3, 3) = M;
  A.template block<3, 3>(0, 6) = -Mat3T<T>::Identity();
  A.template block<3, 3>(3, 6) = -Jt.transpose();
  A.template block<3, 3>(6, 0) = Mat3T<T>::Identity();
  A.template block<3, 3>(6, 3) = Jt;
  Eigen::Matrix<T, 9, 1> b = Eigen::Matrix<T, 9, 1>::Zero();
  b.template segment<3>(0) = mt * Jc * qd;
  b.template segment<3>(3) = M * qd;
  const Eigen::Matrix<T, 9, 1> sol = dense_solve<T, 9>(A, b);  // not Eigen's LU on Jets: model/dense_solve.hpp

  Biped3dImpactResult<T> r;
  r.trailing_foot_velocity = sol.template segment<3>(0);
  r.qd_minus_old_stance = sol.template segment<3>(3);
  r.impulse = sol.template segment<3>(6);
  r.q_plus = biped3d_relabel<T>(q);
  r.qd_plus = biped3d_relabel<T>(r.qd_minus_old_stance);
  r.side_plus = -sigma;
  return r;
}

// The impact is linear in the pre-impact rates: qd+ = A(q-) qd-. The inverse map (Eq. 25) solves it
// for qd- given the post-impact state (q+, qd+) of the new support side sigma_plus.
inline Eigen::Vector3d biped3d_inverse_impact(const Biped3d& model, const Eigen::Vector3d& q_plus,
                                              const Eigen::Vector3d& qd_plus, int sigma_plus,
                                              Eigen::Vector3d* q_minus_out = nullptr) {
  const Eigen::Vector3d q_minus = biped3d_unrelabel<double>(q_plus);
  const int sigma_minus = -sigma_plus;
  Eigen::Matrix3d A;
  for (int j = 0; j < 3; ++j)
    A.col(j) = biped3d_impact<double>(model, q_minus, Eigen::Vector3d::Unit(j), sigma_minus).qd_plus;
  if (q_minus_out) *q_minus_out = q_minus;
  return A.partialPivLu().solve(qd_plus);
}

}  // namespace stridemap
