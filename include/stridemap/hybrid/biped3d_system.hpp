// The closed-loop biped3d as a hybrid system: continuous dynamics of Eq. (1) under any combination of
// the paper's control terms (Eq. 30 and Section III-B), the events of hybrid/events.hpp, and the heel
// strike reset (Eq. 2, Eq. 24, mirror). State x = (q1, q2, q3, qd1, qd2, qd3), world roll sense.
//
// Closed-loop accelerations. With tau = tau_dcp + tau_g + tau_ef3 + tau_roll + tau_lock and
// tau_dcp = M* qdd + C* qd (Eq. 7), Eq. (1) becomes
//     (M - M*) qdd = tau_g + tau_ef3 + tau_roll + C* qd - C qd - g + J^T lambda,
// solved together with qdd3 = 0 and lambda when the hip is locked (Eqs. 19-21). Solving the coupled
// system is what "no lagged qdd" means: tau_dcp is recomputed from the same qdd for the record.
//
// Plant and controller can differ (config `disturbance`, robustness/): a controller model (model
// mismatch: the controller's M, C, g and energies come from nominal masses and lengths while the plant
// is model()), actuator torque limits, and per-step controller noise (hybrid/disturbance.hpp). Any of
// these switches rhs() to rhs_perturbed(), a separate path, so that the nominal field is unchanged
// bit for bit and costs one predictable branch.
#pragma once

#include <nlohmann/json_fwd.hpp>

#include <Eigen/Dense>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

#include "stridemap/control/biped3d_terms.hpp"
#include "stridemap/hybrid/disturbance.hpp"
#include "stridemap/hybrid/events.hpp"
#include "stridemap/hybrid/fall_limits.hpp"
#include "stridemap/hybrid/walker_traits.hpp"
#include "stridemap/model/biped3d.hpp"
#include "stridemap/model/biped3d_description.hpp"
#include "stridemap/model/biped3d_impact.hpp"

namespace stridemap {

// Torque terms at one instant (for records and reports).
struct Biped3dTorques {
  Eigen::Vector3d dcp = Eigen::Vector3d::Zero(), g = Eigen::Vector3d::Zero(), ef = Eigen::Vector3d::Zero(),
                  lock = Eigen::Vector3d::Zero(), roll = Eigen::Vector3d::Zero(), user = Eigen::Vector3d::Zero();
  double ef_denominator = 0.0;
  Eigen::Vector3d total() const { return dcp + g + ef + lock + roll + user; }
  // a term's torque by its channel (control/controller.hpp compose_torque)
  void add(int channel, const Eigen::Vector3d& tau) {
    Eigen::Vector3d* slot[kTorqueChannels] = {&dcp, &g, &ef, &lock, &roll, &user};
    *slot[channel] += tau;
  }
};

class Biped3dSystem : public EventLayout, public WalkerTraits {
 public:
  static constexpr int N = 6;
  static constexpr int nq = 3;
  using State = Eigen::Matrix<double, N, 1>;
  template <class T> using StateT = Eigen::Matrix<T, N, 1>;
  using Description = Biped3dDescription;  // the same walker through the interface (tested equal)

  Biped3dSystem() = default;
  Biped3dSystem(const Biped3d& model, const Biped3dControl& control, const FallLimits& falls)
      : model_(model), control_(control), falls_(falls) {}
  const Biped3d& model() const { return model_; }
  const Biped3dControl& control() const { return control_; }
  Biped3dControl& control() { return control_; }
  const FallLimits& falls() const { return falls_; }
  static const char* name() { return "biped3d"; }
  static std::vector<std::string> coordinate_names() { return {"q1", "q2", "q3", "qd1", "qd2", "qd3"}; }
  bool time_dependent() const { return control_.time_dependent(); }

  // the model registry's hooks (hybrid/walker_traits.hpp); build() in scenario/model_setup.cpp
  static constexpr bool has_support_side = true;
  static constexpr bool has_controller = true;
  static const char* summary() { return Description::summary(); }
  static KeyGroup parameter_keys() { return Description::parameters(); }
  static double leg_length(const Config& c) { return c.number("model.l1"); }
  static Biped3dSystem build(const Config& c, FallLimits falls, SystemSetup& setup);
  void describe(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, int side, nlohmann::json& out) const;
  void impact_report(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, int side, bool inverse,
                     nlohmann::json& out) const;
  DrawnBodies drawn_bodies(const Eigen::VectorXd& q, int side) const;

  // Plant/controller differences (see the header comment). The controller model must have the
  // plant's structure (same equations); torque limits apply to the total commanded torque of each
  // joint (roll, ankle pitch, hip); infinity: no limit.
  void set_controller_model(const Biped3d& m) {
    controller_model_ = m;
    has_controller_model_ = true;
    update_perturbed();
  }
  void set_torque_limits(const Eigen::Vector3d& limits) {
    torque_limit_ = limits;
    saturate_ = limits.minCoeff() < std::numeric_limits<double>::infinity();
    update_perturbed();
  }
  const Biped3d& controller_model() const { return has_controller_model_ ? controller_model_ : model_; }
  const Eigen::Vector3d& torque_limits() const { return torque_limit_; }
  bool perturbed() const { return perturbed_; }
  // Per-step disturbance: landing height, slope (the controller keeps the nominal one), noise.
  void apply_step_disturbance(const StepDisturbance& d);
  double ground_height() const { return ground_height_; }
  // Velocity jump of a push P [N s] on the pelvis midpoint (hybrid/disturbance.hpp).
  Eigen::Vector3d push_velocity_change(const State& x, const Mode& mode, const Eigen::Vector3d& P) const;
  // This step's ground frame from the previous one's (hybrid/disturbance.hpp): stance pitch only.
  static void rotate_frame(State& x, double angle) { x[1] -= angle; }

  // Closed-loop vector field. `torques`, if given, receives every term (double only).
  template <class T>
  [[gnu::flatten]] void rhs(double t, const StateT<T>& x, const Mode& mode, StateT<T>& xd,
                            Biped3dTorques* torques = nullptr) const {
    if (perturbed_) {
      rhs_perturbed(t, x, mode, xd, torques);
      return;
    }
    const int s = mode.side;
    const Vec3T<T> q = x.template head<3>(), qd = x.template tail<3>();
    const Mat3T<T> M = model_.mass_matrix(q, s);
    const Mat3T<T> C = model_.coriolis(q, qd, s);
    const Vec3T<T> G = model_.gravity(q, s);
    // the controller's terms (control/biped3d_terms.hpp), on the plant's own M and C
    const Biped3dInputT<T> in{t, q, qd, mode, &M, &C};
    Vec3T<T> tau = Vec3T<T>::Zero();
    compose_torque(control_, model_, in, tau, static_cast<NoRecord*>(nullptr));
    Vec3T<T> r = tau - C * qd - G;
    Mat3T<T> A = M;
    cancel_model_terms(control_, model_, in, A, r);  // (M - M*) qdd = ... + C* qd
    Vec3T<T> qdd;
    T lambda = T(0.0);
    solve_accelerations(A, r, mode.locked, qdd, lambda);
    xd.template head<3>() = qd;
    xd.template tail<3>() = qdd;
    if constexpr (std::is_same_v<T, double>) {
      if (torques) {
        record_terms(model_, in, *torques);
        record_solution(qd, lambda, control_.decoupling ? decoupling_torque(M, C, qd, qdd) : Eigen::Vector3d::Zero(),
                        *torques);
      }
    }
  }

  // The field with the controller's own model, measured state (q + q_offset, qd + qd_offset), torque
  // noise and saturation. The commanded torque is tau_cmd = M* qdd + b (Eq. 7 with the controller's
  // M* and C*, b = C* qd + tau_g + tau_ef + tau_roll + noise); the plant applies tau_i = tau_cmd_i on
  // free joints and +-limit_i on saturated ones: M qdd + C qd + g = tau (+ e3 lambda when locked).
  // Saturated joints are found by an active-set loop (the worst violation added per pass). With the
  // hip locked, the hip torque is the lock's constraint force and is not limited. Records (torques)
  // show the commanded terms.
  // Defined in biped3d_system.cpp for T = double and ceres::Jet<double, 6> (the simulator's): out of
  // line so that rhs() stays small enough to inline on the nominal path (inlined, the perturbed
  // body made the nominal field about 2x slower per call).
  template <class T>
  void rhs_perturbed(double t, const StateT<T>& x, const Mode& mode, StateT<T>& xd, Biped3dTorques* torques) const;

  // Event functions (hybrid/events.hpp); inactive ones are the constant 1.
  template <class T>
  T guard(int root, const StateT<T>& x, const Mode& mode) const {
    const Vec3T<T> q = x.template head<3>();
    switch (root) {
      case kHeelStrike: return mode.armed ? model_.toe_height(q, mode.side) - ground_height_ : T(1.0);
      case kLegsPass: return mode.armed ? T(1.0) : model_.toe_forward(q, mode.side);
      case kHipLock: return term_event_guard<kHipLock, T>(control_, x, mode);
      case kHipLow: {
        using std::cos;
        return cos(x[0]) * model_.params().l1 * cos(x[1]) - falls_.min_hip_height;
      }
      case kRollLimit: return falls_.max_roll * falls_.max_roll - x[0] * x[0];
      case kCounter: return control_.energy_feedback.template counter_guard<T>(x);
      case kTermEvent: return term_event_guard<kTermEvent, T>(control_, x, mode);
    }
    return T(1.0);
  }
  // heel strike is a touchdown: the toe height crossing zero downward (hybrid/events.hpp)
  // All event functions at once, sharing the trigonometry (the root function is called at every
  // integrator step; it must stay cheap). Same values as guard<double>(i, ...).
  void guards(const State& x, const Mode& mode, double* g) const {
    const Biped3dParams& p = model_.params();
    const double S1 = std::sin(x[0]), C1 = std::cos(x[0]), C2 = std::cos(x[1]);
    const double S23 = std::sin(x[1] + x[2]), C23 = std::cos(x[1] + x[2]), S2 = std::sin(x[1]);
    const double zr = p.l1 * C2 - p.l3 * C23, yr = mode.side * p.l2;
    g[kHeelStrike] = mode.armed ? -S1 * yr + C1 * zr - ground_height_ : 1.0;
    g[kLegsPass] = mode.armed ? 1.0 : p.l1 * S2 - p.l3 * S23;
    g[kHipLock] = term_event_guard<kHipLock, double>(control_, x, mode);
    g[kHipLow] = C1 * p.l1 * C2 - falls_.min_hip_height;
    g[kRollLimit] = falls_.max_roll * falls_.max_roll - x[0] * x[0];
    g[kCounter] = control_.energy_feedback.counter_guard<double>(x);
    g[kTermEvent] = term_event_guard<kTermEvent, double>(control_, x, mode);
  }
  // The reset of a controller's event (kHipLock: the paper's hip lock; kTermEvent: a term's own), as
  // its term declares it (control/controller.hpp); the simulator differentiates it for T = Jet.
  template <class T>
  void event_reset(int root, StateT<T>& x, Mode& mode) const {
    const bool applied = root == kHipLock ? apply_term_event_reset<kHipLock>(control_, x, mode)
                                          : apply_term_event_reset<kTermEvent>(control_, x, mode);
    if (!applied) throw std::logic_error("biped3d: an event no active control term declares");
  }

  // Heel strike: impact (Eq. 2), relabelling (Eq. 24), side switch (mirror).
  template <class T>
  StateT<T> reset(const StateT<T>& xm, const Mode& mode) const {
    const Biped3dImpactResult<T> r = biped3d_impact<T>(model_, Vec3T<T>(xm.template head<3>()),
                                                       Vec3T<T>(xm.template tail<3>()), mode.side);
    StateT<T> xp;
    xp << r.q_plus, r.qd_plus;
    return xp;
  }
  ImpactOutcome<N> impact(const State& xm, const Mode& mode) const;
  // Left/right mirror: y -> -y maps (q1, qd1) -> (-q1, -qd1) and swaps the support side.
  static State mirror(const State& x) {
    State y = x;
    y[0] = -x[0];
    y[3] = -x[3];
    return y;
  }
  // Values recorded along trajectories, with their names.
  static std::vector<std::string> channel_names();
  void channels(double t, const State& x, const Mode& mode, double* out) const;
  double hip_height(const State& x) const { return model_.hip_height(x.head<3>()); }

 private:
  // A qdd = r, with the hip locked (Eqs. 19-21): qdd3 = 0, rows 1-2 give qdd1 and qdd2, row 3 the
  // lock's multiplier lambda. Free: the 3x3 cofactor inverse (no allocation, works for Jets).
  template <class T>
  static void solve_accelerations(const Mat3T<T>& A, const Vec3T<T>& r, bool locked, Vec3T<T>& qdd, T& lambda) {
    if (locked) {
      const T det = A(0, 0) * A(1, 1) - A(0, 1) * A(1, 0);
      qdd[0] = (r[0] * A(1, 1) - A(0, 1) * r[1]) / det;
      qdd[1] = (A(0, 0) * r[1] - A(1, 0) * r[0]) / det;
      qdd[2] = T(0.0);
      lambda = A(2, 0) * qdd[0] + A(2, 1) * qdd[1] - r[2];
    } else {
      qdd = A.inverse() * r;
    }
  }
  // What rhs() records besides the terms' torques: tau_dcp = M* qdd + C* qd, the lock's multiplier,
  // the energy-feedback denominator (control/biped3d_terms.hpp; records only, off the hot path).
  // Each term's torque by its channel, evaluated again (records only: the field's own sum keeps no
  // record, so that the hot path has no branch per term); `cm`: the model the controller uses.
  void record_terms(const Biped3d& cm, const Biped3dInput& in, Biped3dTorques& torques) const;
  // qd_measured: the rates the controller saw.
  void record_solution(const Eigen::Vector3d& qd_measured, double lambda, const Eigen::Vector3d& dcp,
                       Biped3dTorques& torques) const {
    torques.dcp = dcp;
    torques.lock = Eigen::Vector3d(0.0, 0.0, lambda);
    torques.ef_denominator =
        control_.energy_feedback ? control_.energy_feedback.params.mu * qd_measured[1] + qd_measured[2] : 0.0;
  }
  template <class T>
  static double scalar_value(const T& v) {
    if constexpr (std::is_same_v<T, double>) {
      return v;
    } else {
      return v.a;
    }
  }
  void update_perturbed() { perturbed_ = has_controller_model_ || saturate_ || noise_; }

  Biped3d model_;
  Biped3dControl control_;
  FallLimits falls_;
  // plant/controller differences (all off by default: rhs() takes the nominal path)
  bool perturbed_ = false;
  bool has_controller_model_ = false;
  Biped3d controller_model_;
  bool saturate_ = false;
  Eigen::Vector3d torque_limit_ = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  bool noise_ = false;
  Eigen::Vector3d noise_tau_ = Eigen::Vector3d::Zero(), noise_q_ = Eigen::Vector3d::Zero(),
                  noise_qd_ = Eigen::Vector3d::Zero();
  double ground_height_ = 0.0;  // landing height of this step's heel strike (hybrid/disturbance.hpp)
};

}  // namespace stridemap
