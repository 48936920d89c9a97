// compass_gait: CoM, toe, angular momenta and the angular-momentum impact (see the header).
#include "stridemap/model/compass_gait.hpp"
#include "stridemap/model/compass_gait_description.hpp"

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

// ---- the walker-interface description (model/compass_gait_description.hpp): its keys and their reader

namespace stridemap {

KeyGroup CompassGaitDescription::parameters() {
  return {
      number_key("model.leg_mass", "kg", 5.0, 1e-6, 1e4, "compass_gait: leg point mass m"),
      number_key("model.hip_mass", "kg", 10.0, 0.0, 1e4, "compass_gait: hip point mass m_h"),
      number_key("model.a", "m", 0.5, 0.0, 100, "compass_gait: distance from the foot to the leg mass"),
      number_key("model.b", "m", 0.5, 1e-3, 100,  // a leg of a nanometre walked at 1e5 rad/s
                 "compass_gait: distance from the leg mass to the hip"),
      number_key("model.g", "m/s^2", 9.81, 1e-6, 1e3, "gravitational acceleration"),
  };
}

CompassGaitDescription::CompassGaitDescription(const Config& c) {
  p.m = c.number("model.leg_mass");
  p.mh = c.number("model.hip_mass");
  p.a = c.number("model.a");
  p.b = c.number("model.b");
  p.g = c.number("model.g");
  if (p.a + p.b <= 0.0) throw ConfigError("model.a: leg length a + b must be positive");
}

}  // namespace stridemap
