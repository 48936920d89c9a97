// Planar walkers: heel-strike outcomes with validity checks, and trajectory channels.
#include "stridemap/hybrid/planar_systems.hpp"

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

}  // namespace stridemap
