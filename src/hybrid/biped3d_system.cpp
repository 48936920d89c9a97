// biped3d closed loop: heel-strike outcome with validity checks, and trajectory channels.
#include "stridemap/hybrid/biped3d_system.hpp"

#include "stridemap/report/eigen_json.hpp"

#include <ceres/jet.h>
#include <nlohmann/json.hpp>

#include <cmath>

namespace stridemap {

ImpactOutcome<6> Biped3dSystem::impact(const State& xm, const Mode& mode) const {
  const Eigen::Vector3d q = xm.head<3>(), qd = xm.tail<3>();
  const Biped3dImpactResult<double> r = biped3d_impact<double>(model_, q, qd, mode.side);
  ImpactOutcome<6> out;
  out.x_plus << r.q_plus, r.qd_plus;
  out.mode_plus = Mode{r.side_plus, false, false};
  out.impulse = r.impulse;
  out.step_length = model_.toe_forward(q, mode.side);
  out.kinetic_energy_loss = model_.kinetic_energy(q, qd, mode.side) -
                            model_.kinetic_energy(Eigen::Vector3d(r.q_plus), Eigen::Vector3d(r.qd_plus), r.side_plus);
  // Validity: the ground can only push (F_z >= 0), and the trailing foot must leave the ground.
  const double tol = 1e-9;
  if (r.impulse[2] < -tol) {
    out.valid = false;
    out.invalid_reason = "negative normal impulse at heel strike";
  } else if (r.trailing_foot_velocity[2] < -tol) {
    out.valid = false;
    out.invalid_reason = "trailing foot would be pulled into the ground";
  }
  return out;
}

void Biped3dSystem::apply_step_disturbance(const StepDisturbance& d) {
  ground_height_ = d.ground_height;
  if (d.slope_offset != 0.0) {
    // the plant walks on the changed ground; the controller keeps its own (nominal) model and slope
    if (!has_controller_model_) {
      controller_model_ = model_;
      has_controller_model_ = true;
    }
    model_ = Biped3d(model_.params(), model_.slope() + d.slope_offset);
  }
  if (d.controller_noise) {
    noise_ = true;
    noise_tau_ = d.torque_offset;
    noise_q_ = d.q_offset;
    noise_qd_ = d.qd_offset;
  }
  update_perturbed();
}

// Impulsive push: M (qd+ - qd-) = J^T P with J the pelvis-midpoint Jacobian (the plant's M and J).
// With the hip locked the impulse problem keeps qd3 = 0: [M e3; e3^T 0] [dqd; L] = [J^T P; 0], whose
// solution has dqd3 = 0 and the first two rows of M for dqd1, dqd2.
Eigen::Vector3d Biped3dSystem::push_velocity_change(const State& x, const Mode& mode, const Eigen::Vector3d& P) const {
  const Eigen::Vector3d q = x.head<3>();
  const Eigen::Matrix3d M = model_.mass_matrix(q, mode.side);
  const Eigen::Vector3d f = model_.point_jacobian(q, mode.side, 2).transpose() * P;
  if (!mode.locked) return M.ldlt().solve(f);
  Eigen::Vector3d d = Eigen::Vector3d::Zero();
  d.head<2>() = M.topLeftCorner<2, 2>().ldlt().solve(f.head<2>());
  return d;
}

// The perturbed closed loop (see the header).
template <class T>
void Biped3dSystem::rhs_perturbed(double t, const StateT<T>& x, const Mode& mode, StateT<T>& xd,
                                  Biped3dTorques* torques) const {
  const int s = mode.side;
  const Vec3T<T> q = x.template head<3>(), qd = x.template tail<3>();
  const Mat3T<T> M = model_.mass_matrix(q, s);
  const Vec3T<T> h = model_.coriolis(q, qd, s) * qd + model_.gravity(q, s);
  const Biped3d& cm = controller_model();
  Vec3T<T> qm = q, qdm = qd;
  if (noise_)
    for (int i = 0; i < 3; ++i) {
      qm[i] += noise_q_[i];
      qdm[i] += noise_qd_[i];
    }
  // the controller's terms on its own model and the measured state (no M, C given: the terms that
  // need them compute the controller model's)
  const Biped3dInputT<T> in{t, qm, qdm, mode};
  Vec3T<T> b = Vec3T<T>::Zero(), cstar = Vec3T<T>::Zero();
  compose_torque(control_, cm, in, b, static_cast<NoRecord*>(nullptr));
  if (noise_)
    for (int i = 0; i < 3; ++i) b[i] += noise_tau_[i];
  // M* and C* qd of the cancelling terms, kept apart: a saturated joint's row gets neither
  Mat3T<T> Ms = Mat3T<T>::Zero();
  if (cancel_model_terms(control_, cm, in, Ms, cstar)) {
    Ms = -Ms;  // cancel_model_terms subtracts M*
    b += cstar;
  }
  bool sat[3] = {false, false, false};
  double sat_value[3] = {0.0, 0.0, 0.0};
  const int actuated = mode.locked ? 2 : 3;
  Vec3T<T> qdd;
  T lambda = T(0.0);
  for (int pass = 0; pass < 4; ++pass) {
    Mat3T<T> A = M;
    Vec3T<T> r = -h;
    for (int i = 0; i < 3; ++i) {
      if (sat[i]) {
        r[i] += sat_value[i];
      } else {
        for (int j = 0; j < 3; ++j) A(i, j) -= Ms(i, j);
        r[i] += b[i];
      }
    }
    solve_accelerations(A, r, mode.locked, qdd, lambda);
    if (!saturate_) break;
    int worst = -1;
    double excess = 0.0, worst_tau = 0.0;
    for (int i = 0; i < actuated; ++i) {
      if (sat[i]) continue;
      const double tau = scalar_value(T(Ms(i, 0) * qdd[0] + b[i]));  // M* has only roll-column entries
      const double e = std::abs(tau) - torque_limit_[i];
      if (e > excess) {
        excess = e;
        worst = i;
        worst_tau = tau;
      }
    }
    if (worst < 0) break;
    sat[worst] = true;
    sat_value[worst] = worst_tau > 0.0 ? torque_limit_[worst] : -torque_limit_[worst];
  }
  xd.template head<3>() = qd;
  xd.template tail<3>() = qdd;
  if constexpr (std::is_same_v<T, double>) {
    if (torques) {
      record_terms(cm, in, *torques);
      record_solution(qdm, lambda, Ms * qdd + cstar, *torques);
    }
  }
}

void Biped3dSystem::record_terms(const Biped3d& cm, const Biped3dInput& in, Biped3dTorques& torques) const {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  compose_torque(control_, cm, in, sum, &torques);
}

template void Biped3dSystem::rhs_perturbed<double>(double, const StateT<double>&, const Mode&, StateT<double>&,
                                                   Biped3dTorques*) const;
template void Biped3dSystem::rhs_perturbed<ceres::Jet<double, 6>>(double, const StateT<ceres::Jet<double, 6>>&,
                                                                  const Mode&, StateT<ceres::Jet<double, 6>>&,
                                                                  Biped3dTorques*) const;

std::vector<std::string> Biped3dSystem::channel_names() {
  std::vector<std::string> n;
  for (int channel = 0; channel <= kTorqueChannels; ++channel)  // the channels, then their sum
    for (int i = 1; i <= 3; ++i)
      n.push_back(std::string(channel < kTorqueChannels ? torque_channel_prefix(channel) : "tau") + std::to_string(i));
  for (const char* c : {"energy", "pitch_energy", "com_x", "com_y", "com_z", "toe_height", "ef_denominator"})
    n.push_back(c);
  return n;
}

void Biped3dSystem::channels(double t, const State& x, const Mode& mode, double* out) const {
  State xd;
  Biped3dTorques tq;
  rhs<double>(t, x, mode, xd, &tq);
  const Eigen::Vector3d terms[] = {tq.dcp, tq.g, tq.ef, tq.lock, tq.roll, tq.user, tq.total()};
  int k = 0;
  for (const Eigen::Vector3d& v : terms)
    for (int i = 0; i < 3; ++i) out[k++] = v[i];
  const Eigen::Vector3d q = x.head<3>(), qd = x.tail<3>();
  out[k++] = model_.kinetic_energy(q, qd, mode.side) + model_.potential_energy(q, mode.side);
  out[k++] = model_.pitch_energy(q, qd, mode.side);
  const Eigen::Vector3d c = model_.com(q, mode.side);
  for (int i = 0; i < 3; ++i) out[k++] = c[i];
  out[k++] = model_.toe_height(q, mode.side);
  out[k++] = tq.ef_denominator;
}


// `stridemap model`
DrawnBodies Biped3dSystem::drawn_bodies(const Eigen::VectorXd& q, int side) const {
  const Biped3dPoints<double> p = model_.points<double>(q.head<3>(), side);
  DrawnBodies b;
  b.hip = p.hip;
  b.pelvis = p.pelvis;
  b.swing_hip = p.swing_hip;
  b.toe = p.toe;
  return b;
}

void Biped3dSystem::describe(const Eigen::VectorXd& qv, const Eigen::VectorXd& qdv, int s, nlohmann::json& j) const {
  const Eigen::Vector3d q = qv, qd = qdv;
  const Biped3d& m = model_;
  j["side"] = side_name(s);
  j["M"] = matrix_json(m.mass_matrix(q, s));
  j["C"] = matrix_json(m.coriolis(q, qd, s));
  j["g"] = vector_json(m.gravity(q, s));
  j["kinetic_energy"] = m.kinetic_energy(q, qd, s);
  j["potential_energy"] = m.potential_energy(q, s);
  j["pitch_energy"] = m.pitch_energy(q, qd, s);
  j["toe_height"] = m.toe_height(q, s);
  j["toe_forward"] = m.toe_forward(q, s);
  j["com"] = vector_json(m.com(q, s));
  j["com_velocity"] = vector_json(m.com_velocity(q, qd, s));
  j["angular_momentum_about_stance_foot"] = vector_json(m.angular_momentum(q, qd, s, Eigen::Vector3d::Zero()));
  j["eq8_constants"] = {{"alpha", m.alpha()}, {"beta", m.beta()}, {"gamma", m.gamma()}};
}

// `stridemap impact` (with --inverse: the paper's Eq. 25)
void Biped3dSystem::impact_report(const Eigen::VectorXd& qv, const Eigen::VectorXd& qdv, int s, bool inverse,
                                  nlohmann::json& j) const {
  Eigen::Vector3d q = qv, qd = qdv;
  const Biped3d& m = model_;
  if (inverse) {  // input is post-impact on side s; find the pre-impact state on side -s
    Eigen::Vector3d qm;
    const Eigen::Vector3d qdm = biped3d_inverse_impact(m, q, qd, s, &qm);
    j["q_plus"] = vector_json(q);
    j["qd_plus"] = vector_json(qd);
    q = qm;
    qd = qdm;
    s = -s;
  }
  const auto r = biped3d_impact<double>(m, q, qd, s);
  j["side_minus"] = side_name(s);
  j["side_plus"] = side_name(r.side_plus);
  j["toe_height_before"] = m.toe_height(q, s);
  const State x = (State() << q, qd).finished();
  const auto out = impact(x, Mode{s, true, false});
  add_impact_json(j, inverse, q, qd, Eigen::Vector3d(r.q_plus), Eigen::Vector3d(r.qd_plus), r.impulse,
                  r.trailing_foot_velocity, m.kinetic_energy(q, qd, s),
                  m.kinetic_energy(Eigen::Vector3d(r.q_plus), Eigen::Vector3d(r.qd_plus), r.side_plus), out.valid,
                  out.invalid_reason);
}

}  // namespace stridemap
