// biped3d: Jacobians, CoM velocity, angular momentum and the pitch-plane energy (see the header).
#include "stridemap/model/biped3d.hpp"
#include "stridemap/model/biped3d_description.hpp"

#include <ceres/jet.h>

namespace stridemap {

namespace {
using Jet3 = ceres::Jet<double, 3>;

Vec3T<Jet3> seed(const Eigen::Vector3d& q) {
  Vec3T<Jet3> qj;
  for (int i = 0; i < 3; ++i) qj[i] = Jet3(q[i], i);
  return qj;
}

Eigen::Matrix3d jac(const Vec3T<Jet3>& r) {
  Eigen::Matrix3d J;
  for (int i = 0; i < 3; ++i) J.row(i) = r[i].v.transpose();
  return J;
}
}  // namespace

Biped3d::Mat Biped3d::point_jacobian(const Vec& q, int sigma, int which) const {
  const Biped3dPoints<Jet3> b = points(seed(q), sigma);
  const Vec3T<Jet3>* all[] = {&b.stance_leg, &b.hip, &b.pelvis, &b.swing_hip, &b.swing_leg, &b.toe};
  return jac(*all[which]);
}

Biped3d::Mat Biped3d::com_jacobian(const Vec& q, int sigma) const { return jac(com(seed(q), sigma)); }

Biped3d::Vec Biped3d::com_velocity(const Vec& q, const Vec& qd, int sigma) const {
  return com_jacobian(q, sigma) * qd;
}

Biped3d::Vec Biped3d::angular_momentum(const Vec& q, const Vec& qd, int sigma, const Vec& about) const {
  const Biped3dPoints<Jet3> b = points(seed(q), sigma);
  const std::pair<const Vec3T<Jet3>*, double> masses[] = {
      {&b.stance_leg, p_.m1}, {&b.pelvis, p_.m2}, {&b.swing_leg, p_.m3}};
  Vec L = Vec::Zero();
  for (const auto& [r, m] : masses) {
    Vec pos, vel;
    for (int i = 0; i < 3; ++i) {
      pos[i] = (*r)[i].a;
      vel[i] = (*r)[i].v.dot(qd);
    }
    L += m * (pos - about).cross(vel);
  }
  return L;
}

double Biped3d::pitch_energy(const Vec& q, const Vec& qd, int sigma) const {
  const Vec q0(0.0, q[1], q[2]);
  const Eigen::Matrix2d Mpp = mass_matrix(q0, sigma).bottomRightCorner<2, 2>();
  const Eigen::Vector2d qdp = qd.tail<2>();
  return 0.5 * qdp.dot(Mpp * qdp) + potential_energy(q0, sigma);
}

}  // namespace stridemap

// ---- the walker-interface description (model/biped3d_description.hpp): its keys and their reader

namespace stridemap {

KeyGroup Biped3dDescription::parameters() {
  return {
      number_key("model.m1", "kg", 5.0, 1e-6, 1e4, "biped3d: stance-leg point mass at the leg midpoint (Table I)"),
      number_key("model.m2", "kg", 10.0, 1e-6, 1e4, "biped3d: pelvis point mass at the pelvis midpoint (Table I)"),
      number_key("model.m3", "kg", 5.0, 1e-6, 1e4, "biped3d: swing-leg point mass at the leg midpoint (Table I)"),
      number_key("model.l1", "m", 1.0, 1e-3, 100, "biped3d: stance-leg length (Table I)"),
      number_key("model.l2", "m", 0.3, 1e-3, 100, "biped3d: pelvis length (Table I)"),
      number_key("model.l3", "m", 1.0, 1e-3, 100,
                 "biped3d: swing-leg length (Table I); heel strike on flat ground needs l3 = l1 for the mirror"),
      number_key("model.g", "m/s^2", 9.81, 1e-6, 1e3, "gravitational acceleration"),
  };
}

Biped3dDescription::Biped3dDescription(const Config& c) {
  p.m1 = c.number("model.m1");
  p.m2 = c.number("model.m2");
  p.m3 = c.number("model.m3");
  p.l1 = c.number("model.l1");
  p.l2 = c.number("model.l2");
  p.l3 = c.number("model.l3");
  p.g = c.number("model.g");
  if (std::abs(p.l1 - p.l3) > 1e-12)
    throw ConfigError("model.l3: must equal model.l1 (" + std::to_string(p.l1) +
                      "): with unequal legs the relabelled walker does not stand on flat ground after heel strike");
}

}  // namespace stridemap
