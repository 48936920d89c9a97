// compass_gait: CoM, toe, angular momenta and the angular-momentum impact (see the header).
#include "stridemap/model/compass_gait.hpp"

namespace stridemap {

namespace {
double cross_y(const Eigen::Vector2d& r, const Eigen::Vector2d& v) { return planar_cross<double>(r, v); }
}  // namespace

Eigen::Vector2d CompassGait::com(const Eigen::Vector2d& q) const {
  const Kinematics<double> pv = kinematics<double>(q);
  return (p_.m * pv.stance + p_.mh * pv.hip + p_.m * pv.swing) / p_.total_mass();
}

double CompassGait::toe_height(const Eigen::Vector2d& q) const {
  return p_.leg_length() * (std::cos(q[0]) - std::cos(q[0] + q[1]));
}
double CompassGait::toe_forward(const Eigen::Vector2d& q) const {
  return p_.leg_length() * (std::sin(q[0]) - std::sin(q[0] + q[1]));
}

double CompassGait::angular_momentum(const Eigen::Vector2d& q, const Eigen::Vector2d& qd,
                                     const Eigen::Vector2d& about) const {
  const Kinematics<double> pv = kinematics<double>(q);
  return p_.m * cross_y(pv.stance - about, pv.Js * qd) + p_.mh * cross_y(pv.hip - about, pv.Jh * qd) +
         p_.m * cross_y(pv.swing - about, pv.Jw * qd);
}

double CompassGait::swing_leg_angular_momentum_about_hip(const Eigen::Vector2d& q, const Eigen::Vector2d& qd) const {
  const Kinematics<double> pv = kinematics<double>(q);
  return p_.m * cross_y(pv.swing - pv.hip, pv.Jw * qd);
}

double CompassGait::stance_leg_angular_momentum_about_hip(const Eigen::Vector2d& q, const Eigen::Vector2d& qd) const {
  const Kinematics<double> pv = kinematics<double>(q);
  return p_.m * cross_y(pv.stance - pv.hip, pv.Js * qd);
}

CompassImpactResult CompassGait::impact(const Eigen::Vector2d& qm, const Eigen::Vector2d& qdm) const {
  CompassImpactResult r;
  r.q_plus = Eigen::Vector2d(qm[0] + qm[1], -qm[1]);
  r.qd_plus = impact_rates<double>(qm, qdm);
  // Impulse from the change of linear momentum; the new foot sits at the old toe.
  const Kinematics<double> km = kinematics<double>(qm), kp = kinematics<double>(r.q_plus);
  const Eigen::Vector2d Pm = (p_.m * km.Js + p_.mh * km.Jh + p_.m * km.Jw) * qdm;
  const Eigen::Vector2d Pp = (p_.m * kp.Js + p_.mh * kp.Jh + p_.m * kp.Jw) * r.qd_plus;
  r.impulse = Pp - Pm;
  // The old stance foot is the new swing toe.
  r.trailing_foot_velocity = kp.Jt * r.qd_plus;
  return r;
}

}  // namespace stridemap
