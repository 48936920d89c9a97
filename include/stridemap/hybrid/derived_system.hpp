// A described walker (model/walker_description.hpp) as a hybrid system: the vector field, the impact
// and all their derivatives come from model/derived_dynamics.hpp; events follow hybrid/events.hpp
// (the declared arming guard, e.g. legs pass; touchdown of the declared next contact; the hip below
// falls.min_hip_height); disturbances follow hybrid/disturbance.hpp. Passive (Control = NoControl),
// or with the controller of control/joint_control.hpp (a PD on a reference, a run-time function):
// M qdd + C qd + g = tau, tau the sum of its terms (control/controller.hpp).
// A description with a locking joint (the swing knee) gets three modes a step: knee free after heel
// strike, the knee strike (the simulator's lock event: the joint's return to its stop, reset by the
// plastic lock, lock_reset), knee locked (the constrained field, passive); heel strike is armed only
// once the knee is locked (a touchdown with a flexed knee is scuffing, ignored like the one before
// legs pass).
// Registering DerivedSystem<D> (scenario/models.hpp) gives the walker every command of stridemap.
#pragma once

#include <nlohmann/json.hpp>

#include <Eigen/Dense>
#include <cmath>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "stridemap/config/config.hpp"
#include "stridemap/control/joint_control.hpp"
#include "stridemap/hybrid/disturbance.hpp"
#include "stridemap/hybrid/events.hpp"
#include "stridemap/hybrid/fall_limits.hpp"
#include "stridemap/hybrid/walker_traits.hpp"
#include "stridemap/model/derived_dynamics.hpp"
#include "stridemap/report/eigen_json.hpp"

namespace stridemap {

template <class D, class Control = NoControl>
class DerivedSystem : public EventLayout, public WalkerTraits {
 public:
  using Description = D;
  using Controller = Control;
  using Model = DerivedModel<D>;
  static constexpr int nq = D::nq;
  static constexpr int N = 2 * nq;
  static constexpr int dim = D::dim;
  using State = Eigen::Matrix<double, N, 1>;
  template <class T> using StateT = Eigen::Matrix<T, N, 1>;
  using Q = Eigen::Matrix<double, nq, 1>;
  template <class T> using QT = Eigen::Matrix<T, nq, 1>;

  static constexpr bool has_support_side = DescriptionTraits<D>::alternates_side;
  static constexpr bool has_push_model = DescriptionTraits<D>::has_push_model;
  static constexpr bool dimensionless = DescriptionTraits<D>::dimensionless;
  static constexpr int locking_joint = DescriptionTraits<D>::locking_joint;
  static constexpr bool has_locking_joint = DescriptionTraits<D>::has_locking_joint;
  static constexpr bool has_controller = !std::is_same_v<Control, NoControl>;

  DerivedSystem() = default;
  DerivedSystem(const Model& model, const FallLimits& falls, const Control& control = Control())
      : model_(model), falls_(falls), control_(control) {}
  const Model& model() const { return model_; }
  const Control& control() const { return control_; }
  Control& control() { return control_; }
  const FallLimits& falls() const { return falls_; }
  static const char* name() { return D::name(); }
  static const char* summary() { return D::summary(); }
  static std::vector<std::string> coordinate_names() {
    std::vector<std::string> n;
    for (const Coordinate& c : D::coordinates()) n.push_back(c.name);
    for (const Coordinate& c : D::coordinates()) n.push_back(c.rate_name);
    return n;
  }
  bool time_dependent() const { return control_.time_dependent(); }

  // ---- the model registry's hooks (hybrid/walker_traits.hpp)
  static KeyGroup parameter_keys() { return D::parameters(); }
  static double leg_length(const Config& c) { return D(c).template hip_height<double>(Q::Zero()); }
  static DerivedSystem build(const Config& c, FallLimits falls, SystemSetup& setup) {
    const D d(c);
    setup.x0 = initial_state_from_config(c, d.default_q(), d.default_qd());
    setup.mode0.side = has_support_side && c.string("initial.side") == "left" ? -1 : 1;
    Control ctl;
    if constexpr (has_controller) {
      ctl = Control::from_config(c, DescriptionTraits<D>::mirror_signs(), D::name());
      setup.control_description = ctl.description();
    }
    return DerivedSystem(Model(d, c.number("ground.slope")), falls, ctl);
  }

  // ---- disturbances (hybrid/disturbance.hpp)
  void apply_step_disturbance(const StepDisturbance& d) {
    ground_height_ = d.ground_height;
    if (d.slope_offset != 0.0) model_.set_slope(model_.slope() + d.slope_offset);
  }
  double ground_height() const { return ground_height_; }
  Q push_velocity_change(const State& x, const Mode& mode, const Eigen::Vector3d& P) const {
    Eigen::Matrix<double, dim, 1> p;
    if constexpr (dim == 2) {
      p << P[0], P[2];
    } else {
      p = P;
    }
    return model_.push_velocity_change(Q(x.template head<nq>()), mode.side, p);
  }
  static void rotate_frame(State& x, double angle) {
    if constexpr (DescriptionTraits<D>::can_rotate_frame) {
      Q q = x.template head<nq>();
      D::rotate_frame(q, angle);
      x.template head<nq>() = q;
    } else {
      throw std::runtime_error(std::string(D::name()) + ": the description declares no rotate_frame (slope changes)");
    }
  }

  // ---- the hybrid system
  // The controller's torque, recorded as tau_user (T = double only).
  struct UserTorque {
    Q user = Q::Zero();
    void add(int, const Q& tau) { user += tau; }
  };
  template <class T>
  void rhs(double t, const StateT<T>& x, const Mode& mode, StateT<T>& xd, UserTorque* record = nullptr) const {
    const QT<T> q = x.template head<nq>(), qd = x.template tail<nq>();
    xd.template head<nq>() = qd;
    if (has_locking_joint && mode.locked) {  // the constrained field of the locked knee (passive)
      xd.template tail<nq>() = model_.locked_acceleration(q, qd, mode.side);
    } else if constexpr (has_controller) {
      QT<T> tau = QT<T>::Zero();
      compose_torque(control_, model_, ControlInput<T, nq>{t, q, qd, mode}, tau, record);
      xd.template tail<nq>() = model_.acceleration(q, qd, mode.side, tau);
    } else {
      xd.template tail<nq>() = model_.acceleration(q, qd, mode.side);
    }
  }
  template <class T>
  T guard(int root, const StateT<T>& x, const Mode& mode) const {
    const QT<T> q = x.template head<nq>();
    const D& d = model_.description();
    switch (root) {
      case kHeelStrike:
        return mode.armed && (mode.locked || !has_locking_joint)
                   ? T(d.template swing_contact<T>(q, mode.side)[dim - 1] - ground_height_)
                   : T(1.0);
      case kLegsPass: return mode.armed ? T(1.0) : arming<T>(q, mode.side);
      case kHipLock:  // knee strike: the locking joint's upward return to its stop
        if constexpr (has_locking_joint) {
          return mode.locked ? T(1.0) : T(-q[locking_joint]);
        } else {
          return T(1.0);
        }
      case kHipLow: return d.template hip_height<T>(q) - falls_.min_hip_height;
      case kTermEvent: return term_event_guard<kTermEvent, T>(control_, x, mode);
      default: return T(1.0);
    }
  }
  void guards(const State& x, const Mode& mode, double* g) const {
    for (int i = 0; i < kRoots; ++i) g[i] = guard<double>(i, x, mode);
  }
  template <class T>
  StateT<T> reset(const StateT<T>& xm, const Mode& mode) const {
    const auto r = model_.impact(QT<T>(xm.template head<nq>()), QT<T>(xm.template tail<nq>()), mode.side);
    return join<T>(r.q_plus, r.qd_plus);
  }
  // The lock event's reset (knee strike; hybrid/simulator.hpp): the joint at its stop, q_j = 0 (the
  // guard's root to the root finder's tolerance), and the rates of the plastic lock.
  template <class T>
  StateT<T> lock_reset(const StateT<T>& xm, const Mode& mode) const {
    if constexpr (has_locking_joint) {
      QT<T> q = xm.template head<nq>();
      q[locking_joint] = T(0.0);
      return join<T>(q, model_.lock_impact(q, QT<T>(xm.template tail<nq>()), mode.side));
    } else {
      throw std::logic_error(std::string(D::name()) + ": no locking joint, no lock event");
    }
  }
  // The reset of an event inside a step (the simulator differentiates it for T = Jet): kHipLock, the
  // knee strike (lock_reset, then the locked mode); kTermEvent, the controller's term's own.
  template <class T>
  void event_reset(int root, StateT<T>& x, Mode& mode) const {
    if (root == kHipLock) {
      x = lock_reset<T>(x, mode);
      mode.locked = true;
    } else if (!apply_term_event_reset<kTermEvent>(control_, x, mode)) {
      throw std::logic_error(std::string(D::name()) + ": an event no active control term declares");
    }
  }
  ImpactOutcome<N> impact(const State& xm, const Mode& mode) const {
    const Q q = xm.template head<nq>(), qd = xm.template tail<nq>();
    const auto r = model_.impact(q, qd, mode.side);
    ImpactOutcome<N> out;
    out.x_plus = join<double>(r.q_plus, r.qd_plus);
    out.mode_plus = Mode{r.side_plus, false, false};
    out.impulse = ground_vector(r.impulse);
    out.step_length = model_.description().template swing_contact<double>(q, mode.side)[0];
    out.kinetic_energy_loss = model_.kinetic_energy(q, qd, mode.side) -
                              model_.kinetic_energy(Q(r.q_plus), Q(r.qd_plus), r.side_plus);
    const double tol = 1e-9;
    if (r.impulse[dim - 1] < -tol) {
      out.valid = false;
      out.invalid_reason = "negative normal impulse at heel strike";
    } else if (r.trailing_velocity[dim - 1] < -tol) {
      out.valid = false;
      out.invalid_reason = "trailing foot would be pulled into the ground";
    }
    return out;
  }
  // Structural zeros: the section's, and with a locking joint the new swing knee's angle (the old
  // stance knee, straight); its rate is the lock's (return_map.cpp counts it when every step locks).
  static int impact_structural_zeros() { return has_locking_joint ? 2 : 1; }
  static std::string impact_structural_zero_explanation() {
    std::string s = WalkerTraits::impact_structural_zero_explanation();
    if (has_locking_joint)
      s += "; 1 from the straight stance knee (the new swing knee starts at its stop, " +
           D::coordinates()[locking_joint].name + "+ = 0)";
    return s;
  }
  static std::string lock_structural_zero_explanation() {
    if constexpr (has_locking_joint) {
      return "1 from the knee lock (" + D::coordinates()[locking_joint].rate_name +
             " = 0 is imposed at knee strike and held through heel strike)";
    } else {
      return WalkerTraits::lock_structural_zero_explanation();
    }
  }
  static State mirror(const State& x) {
    const Q s = DescriptionTraits<D>::mirror_signs();
    State y = x;
    for (int i = 0; i < nq; ++i) {
      y[i] *= s[i];
      y[nq + i] *= s[i];
    }
    return y;
  }
  static std::vector<std::string> channel_names() {
    std::vector<std::string> n;
    if constexpr (dim == 2) {
      n = {"energy", "com_x", "com_z", "toe_height"};
    } else {
      n = {"energy", "com_x", "com_y", "com_z", "toe_height"};
    }
    if constexpr (has_controller)
      for (int i = 1; i <= nq; ++i) n.push_back("tau_user" + std::to_string(i));
    return n;
  }
  void channels(double t, const State& x, const Mode& mode, double* out) const {
    const Q q = x.template head<nq>(), qd = x.template tail<nq>();
    int k = 0;
    out[k++] = model_.energy(q, qd, mode.side);
    const Eigen::Matrix<double, dim, 1> c = model_.com(q, mode.side);
    for (int i = 0; i < dim; ++i) out[k++] = c[i];
    out[k++] = model_.description().template swing_contact<double>(q, mode.side)[dim - 1];
    if constexpr (has_controller) {
      State xd;
      UserTorque tau;
      rhs<double>(t, x, mode, xd, &tau);
      for (int i = 0; i < nq; ++i) out[k++] = tau.user[i];
    }
  }
  double hip_height(const State& x) const { return model_.description().template hip_height<double>(Q(x.template head<nq>())); }

  // ---- `stridemap report`'s drawing: the swing contact as the toe, the description's hip_position
  // (model/walker_description.hpp; without one, hip_height above the stance contact), its drawing()
  DrawnBodies drawn_bodies(const Eigen::VectorXd& qv, int side) const {
    const Q q = qv;
    const D& d = model_.description();
    DrawnBodies b;
    Eigen::Matrix<double, dim, 1> hip = Eigen::Matrix<double, dim, 1>::Zero();
    if constexpr (description_detail::has_hip_position<D>::value) {
      hip = d.template hip_position<double>(q, side);
    } else {
      hip[dim - 1] = d.template hip_height<double>(q);
    }
    b.hip = b.pelvis = b.swing_hip = ground_vector_xyz(hip);
    b.toe = ground_vector_xyz(Eigen::Matrix<double, dim, 1>(d.template swing_contact<double>(q, side)));
    DrawingSink sink{b};  // the description's segments and joints (its bodies as joints without a drawing())
    DescriptionTraits<D>::draw(d, q, side, sink);
    return b;
  }

  // ---- `stridemap model` and `stridemap impact`
  void describe(const Eigen::VectorXd& qv, const Eigen::VectorXd& qdv, int side, nlohmann::json& j) const {
    const Q q = qv, qd = qdv;
    if (!has_support_side) side = 1;
    if (has_support_side) j["side"] = side_name(side);
    j["M"] = matrix_json(model_.mass_matrix(q, side));
    j["C"] = matrix_json(model_.coriolis(q, qd, side));
    j["g"] = vector_json(model_.gravity(q, side));
    if (model_.orders() > 1)
      j["note"] = std::string(D::name()) + " is a massless limit: each row of M, C, g is taken at its own order";
    j["qdd"] = vector_json(model_.acceleration(q, qd, side));
    j["kinetic_energy"] = model_.kinetic_energy(q, qd, side);
    j["potential_energy"] = model_.potential_energy(q, side);
    const Eigen::Matrix<double, dim, 1> toe = model_.description().template swing_contact<double>(q, side);
    j["toe_height"] = toe[dim - 1];
    j["toe_forward"] = toe[0];
    j["com"] = vector_json(model_.com(q, side));
    const Eigen::Vector3d L = model_.angular_momentum(q, qd, side, Eigen::Matrix<double, dim, 1>::Zero());
    if constexpr (dim == 2) {
      j["angular_momentum_about_stance_foot"] = L[1];
    } else {
      j["angular_momentum_about_stance_foot"] = vector_json(L);
    }
  }
  void impact_report(const Eigen::VectorXd& qv, const Eigen::VectorXd& qdv, int side, bool inverse,
                     nlohmann::json& j) const {
    Q q = qv, qd = qdv;
    if (!has_support_side) side = 1;
    if (inverse) {  // input is post-impact on `side`: the impact is linear in the rates, qd+ = A(q-) qd-
      const Q qm = model_.unrelabel(q);
      int sm = side;
      if (DescriptionTraits<D>::side_after(side) != side) sm = -side;
      Eigen::Matrix<double, nq, nq> A;
      for (int k = 0; k < nq; ++k) A.col(k) = model_.impact(qm, Q(Q::Unit(k)), sm).qd_plus;
      // a locking joint is locked before and after the impact: its rate is 0 on both sides
      if constexpr (has_locking_joint) A.col(locking_joint) = Q::Unit(locking_joint);
      j["q_plus"] = vector_json(q);
      j["qd_plus"] = vector_json(qd);
      qd = A.partialPivLu().solve(qd);
      q = qm;
      side = sm;
    }
    const auto r = model_.impact(q, qd, side);
    if (has_support_side) {
      j["side_minus"] = side_name(side);
      j["side_plus"] = side_name(r.side_plus);
    }
    const ImpactOutcome<N> out = impact(join<double>(q, qd), Mode{side, true, false});
    add_impact_json(j, inverse, q, qd, Q(r.q_plus), Q(r.qd_plus), r.impulse, r.trailing_velocity,
                    model_.kinetic_energy(q, qd, side), model_.kinetic_energy(Q(r.q_plus), Q(r.qd_plus), r.side_plus),
                    out.valid, out.invalid_reason);
    // The impulse acts at the new contact, so the angular momentum about it is kept (the physics
    // suite's check, tests/test_physics_suite.cpp): before, about the landing point in the old
    // description; after, about the new stance contact (the origin) in the new one. Massless bodies
    // of a limit carry none.
    using P = Eigen::Matrix<double, dim, 1>;
    const Eigen::Vector3d Lm =
        model_.angular_momentum(q, qd, side, P(model_.description().template swing_contact<double>(q, side)));
    const Eigen::Vector3d Lp = model_.angular_momentum(Q(r.q_plus), Q(r.qd_plus), r.side_plus, P::Zero());
    if constexpr (dim == 2) {
      j["angular_momentum_about_impact_point"] = {{"before", Lm[1]}, {"after", Lp[1]}};
    } else {
      j["angular_momentum_about_impact_point"] = {{"before", vector_json(Lm)}, {"after", vector_json(Lp)}};
    }
  }

 private:
  // (q, qd) element by element (the comma initialiser of a 1 x 1 block trips GCC's -Warray-bounds)
  template <class T>
  static StateT<T> join(const QT<T>& q, const QT<T>& qd) {
    StateT<T> x;
    for (int i = 0; i < nq; ++i) {
      x[i] = q[i];
      x[nq + i] = qd[i];
    }
    return x;
  }
  template <class T>
  T arming(const QT<T>& q, int side) const {
    if constexpr (description_detail::has_arming<D>::value) {
      return model_.description().template arming<T>(q, side);
    } else {
      return model_.description().template swing_contact<T>(q, side)[0];
    }
  }
  static Eigen::Vector3d ground_vector(const Eigen::Matrix<double, dim, 1>& v) {
    if constexpr (dim == 2) {
      return Eigen::Vector3d(v[0], v[1], 0.0);  // planar impulses are (x, z, 0) (hybrid/events.hpp)
    } else {
      return v;
    }
  }
  // a position in the ground frame (x, y, z): planar (x, z) has y = 0
  static Eigen::Vector3d ground_vector_xyz(const Eigen::Matrix<double, dim, 1>& v) {
    if constexpr (dim == 2) {
      return Eigen::Vector3d(v[0], 0.0, v[1]);
    } else {
      return v;
    }
  }
  template <class M>
  static nlohmann::json matrix_json(const M& m) {
    nlohmann::json rows = nlohmann::json::array();
    for (int i = 0; i < m.rows(); ++i) {
      nlohmann::json r = nlohmann::json::array();
      for (int k = 0; k < m.cols(); ++k) r.push_back(m(i, k));
      rows.push_back(r);
    }
    return rows;
  }
  template <class V>
  static nlohmann::json vector_json(const V& v) {
    nlohmann::json a = nlohmann::json::array();
    for (int i = 0; i < v.size(); ++i) a.push_back(v[i]);
    return a;
  }

  Model model_;
  FallLimits falls_;
  Control control_;
  double ground_height_ = 0.0;  // landing height of this step's heel strike
};

}  // namespace stridemap
