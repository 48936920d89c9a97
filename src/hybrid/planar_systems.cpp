// Planar walkers: heel-strike outcomes with validity checks, and trajectory channels.
#include "stridemap/hybrid/planar_systems.hpp"

#include "stridemap/report/eigen_json.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <limits>

namespace stridemap {

ImpactOutcome<4> CompassGaitSystem::impact(const State& xm, const Mode& mode) const {
  const Eigen::Vector2d q = xm.head<2>(), qd = xm.tail<2>();
  const CompassImpactResult r = model_.impact(q, qd);
  ImpactOutcome<4> out;
  out.x_plus << r.q_plus, r.qd_plus;
  out.mode_plus = Mode{mode.side, false, false};
  out.impulse = Eigen::Vector3d(r.impulse[0], r.impulse[1], 0.0);
  out.step_length = model_.toe_forward(q);
  out.kinetic_energy_loss = model_.kinetic_energy<double>(q, qd) - model_.kinetic_energy<double>(r.q_plus, r.qd_plus);
  const double tol = 1e-9;
  if (r.impulse[1] < -tol) {
    out.valid = false;
    out.invalid_reason = "negative normal impulse at heel strike";
  } else if (r.trailing_foot_velocity[1] < -tol) {
    out.valid = false;
    out.invalid_reason = "trailing foot would be pulled into the ground";
  }
  return out;
}

void CompassGaitSystem::channels(double, const State& x, const Mode&, double* out) const {
  const Eigen::Vector2d q = x.head<2>(), qd = x.tail<2>();
  out[0] = model_.kinetic_energy<double>(q, qd) + model_.potential_energy<double>(q);
  const Eigen::Vector2d c = model_.com(q);
  out[1] = c[0];
  out[2] = c[1];
  out[3] = model_.toe_height(q);
}

ImpactOutcome<4> SimplestWalkerSystem::impact(const State& xm, const Mode& mode) const {
  ImpactOutcome<4> out;
  const State xp = reset<double>(xm, mode);  // Garcia's eq. (5), or its uneven-ground form
  out.x_plus = xp;
  out.mode_plus = Mode{mode.side, false, false};
  double P, lift;
  model_.impact_validity(xm, P, lift);
  out.impulse = Eigen::Vector3d(0.0, P, 0.0);
  out.step_length = model_.toe_forward(xm.head<2>());
  out.kinetic_energy_loss = 0.5 * (xm[2] * xm[2] - xp[2] * xp[2]);
  const double tol = 1e-12;
  if (P < -tol) {
    out.valid = false;
    out.invalid_reason = "negative normal impulse at heel strike";
  } else if (lift < -tol) {
    out.valid = false;
    out.invalid_reason = "trailing foot would be pulled into the ground";
  }
  return out;
}

void SimplestWalkerSystem::channels(double, const State& x, const Mode&, double* out) const {
  out[0] = model_.energy(x.head<2>(), x.tail<2>());
  out[1] = model_.toe_height(x.head<2>());
}


// `stridemap model` and `stridemap impact` for the compass gait (no support side)
DrawnBodies CompassGaitSystem::drawn_bodies(const Eigen::VectorXd& q, int) const {
  Eigen::Vector2d stance, hip, swing, toe;
  model_.points<double>(q.head<2>(), stance, hip, swing, toe);
  DrawnBodies b;
  b.hip = b.pelvis = b.swing_hip = {hip[0], 0.0, hip[1]};
  b.toe = {toe[0], 0.0, toe[1]};
  DrawingSink sink{b};  // legs and hip as the description draws them
  DescriptionTraits<Description>::draw(Description(model_.params()), q.head<2>(), 1, sink);
  return b;
}

void CompassGaitSystem::describe(const Eigen::VectorXd& qv, const Eigen::VectorXd& qdv, int, nlohmann::json& j) const {
  const Eigen::Vector2d q = qv, qd = qdv;
  const CompassGait& m = model_;
  j["M"] = matrix_json(m.mass_matrix(q));
  j["C"] = matrix_json(m.coriolis(q, qd));
  j["g"] = vector_json(m.gravity(q));
  j["kinetic_energy"] = m.kinetic_energy(q, qd);
  j["potential_energy"] = m.potential_energy(q);
  j["toe_height"] = m.toe_height(q);
  j["toe_forward"] = m.toe_forward(q);
  j["com"] = vector_json(m.com(q));
  j["angular_momentum_about_stance_foot"] = m.angular_momentum(q, qd, Eigen::Vector2d::Zero());
}

void CompassGaitSystem::impact_report(const Eigen::VectorXd& qv, const Eigen::VectorXd& qdv, int, bool inverse,
                                      nlohmann::json& j) const {
  Eigen::Vector2d q = qv, qd = qdv;
  const CompassGait& m = model_;
  if (inverse) {
    const Eigen::Vector2d qm(q[0] + q[1], -q[1]);
    Eigen::Matrix2d A;
    for (int k = 0; k < 2; ++k) A.col(k) = m.impact(qm, Eigen::Vector2d::Unit(k)).qd_plus;
    j["q_plus"] = vector_json(q);
    j["qd_plus"] = vector_json(qd);
    qd = A.partialPivLu().solve(qd);
    q = qm;
  }
  const CompassImpactResult r = m.impact(q, qd);
  const auto out = impact((State() << q, qd).finished(), Mode{});
  add_impact_json(j, inverse, q, qd, r.q_plus, r.qd_plus, r.impulse, r.trailing_foot_velocity,
                  m.kinetic_energy<double>(q, qd), m.kinetic_energy<double>(r.q_plus, r.qd_plus), out.valid,
                  out.invalid_reason);
}

// The m/M -> 0 limit has no mass matrix: the equations are given directly as accelerations.
// Garcia's geometry (the one toe_height and toe_forward use), in leg lengths: theta, the stance leg
// from the slope normal (positive: hip behind the foot), phi, between the legs.
DrawnBodies SimplestWalkerSystem::drawn_bodies(const Eigen::VectorXd& q, int) const {
  const double th = q[0], ph = q[1];
  DrawnBodies b;
  b.hip = b.pelvis = b.swing_hip = {-std::sin(th), 0.0, std::cos(th)};
  b.toe = b.hip + Eigen::Vector3d(std::sin(th - ph), 0.0, -std::cos(th - ph));
  DrawingSink sink{b};
  DescriptionTraits<Description>::draw(Description(), q.head<2>(), 1, sink);
  return b;
}

void SimplestWalkerSystem::describe(const Eigen::VectorXd& qv, const Eigen::VectorXd& qdv, int,
                                    nlohmann::json& j) const {
  const Eigen::Vector2d q = qv, qd = qdv;
  const SimplestWalker& w = model_;
  j["M"] = nullptr;
  j["C"] = nullptr;
  j["g"] = nullptr;
  j["note"] = "simplest_walker is the massless-leg limit: no M, C, g; see qdd and energy";
  j["qdd"] = vector_json(w.acceleration<double>(q, qd));
  j["kinetic_energy"] = 0.5 * qd[0] * qd[0];
  j["potential_energy"] = std::cos(q[0] - w.slope());
  j["toe_height"] = w.toe_height(q);
  j["toe_forward"] = w.toe_forward(q);
  j["com"] = {-std::sin(q[0]), std::cos(q[0])};
}

void SimplestWalkerSystem::impact_report(const Eigen::VectorXd& qv, const Eigen::VectorXd& qdv, int, bool inverse,
                                         nlohmann::json& j) const {
  State x;
  x << qv[0], qv[1], qdv[0], qdv[1];
  if (inverse) {
    // theta+ = -theta-, theta'+ = cos(2 theta-) theta'-
    const double th = -x[0];
    const double c2 = std::cos(2.0 * th);
    j["q_plus"] = {x[0], x[1]};
    j["qd_plus"] = {x[2], x[3]};
    x << th, 2.0 * th, x[2] / c2, 0.0;
    x[3] = std::numeric_limits<double>::quiet_NaN();  // phi' before impact does not enter the map
  }
  State xp;
  model_.impact<double>(x, xp);
  j["q_minus"] = {x[0], x[1]};
  j["qd_minus"] = {x[2], std::isfinite(x[3]) ? nlohmann::json(x[3]) : nlohmann::json(nullptr)};
  if (!inverse) {
    j["q_plus"] = {xp[0], xp[1]};
    j["qd_plus"] = {xp[2], xp[3]};
  }
  j["q"] = inverse ? j["q_minus"] : j["q_plus"];
  j["qd"] = inverse ? j["qd_minus"] : j["qd_plus"];
  const auto out = impact(x, Mode{});
  j["impulse"] = vector_json(out.impulse);
  j["valid"] = out.valid;
  if (!out.valid) j["invalid_reason"] = out.invalid_reason;
}

}  // namespace stridemap
