// The passive planar walkers as hybrid systems, with the event layout of every system
// (hybrid/events.hpp: EventLayout). State x = (q, qd) with q as in the model headers.
#pragma once

#include <nlohmann/json_fwd.hpp>

#include <Eigen/Dense>
#include <stdexcept>
#include <string>
#include <vector>

#include "stridemap/hybrid/disturbance.hpp"
#include "stridemap/hybrid/events.hpp"
#include "stridemap/hybrid/fall_limits.hpp"
#include "stridemap/hybrid/walker_traits.hpp"
#include "stridemap/model/compass_gait.hpp"
#include "stridemap/model/compass_gait_description.hpp"
#include "stridemap/model/simplest_walker.hpp"
#include "stridemap/model/simplest_walker_description.hpp"

namespace stridemap {

class CompassGaitSystem : public EventLayout, public WalkerTraits {
 public:
  static constexpr int N = 4;
  static constexpr int nq = 2;
  using State = Eigen::Matrix<double, N, 1>;
  template <class T> using StateT = Eigen::Matrix<T, N, 1>;
  using Description = CompassGaitDescription;  // the same walker through the interface (tested equal)

  CompassGaitSystem() = default;
  CompassGaitSystem(const CompassGait& model, const FallLimits& falls) : model_(model), falls_(falls) {}
  const CompassGait& model() const { return model_; }
  const FallLimits& falls() const { return falls_; }
  static const char* name() { return "compass_gait"; }
  static std::vector<std::string> coordinate_names() { return {"q_stance", "q_hip", "qd_stance", "qd_hip"}; }
  bool time_dependent() const { return false; }

  // the model registry's hooks (hybrid/walker_traits.hpp); build() in scenario/model_setup.cpp
  static const char* summary() { return Description::summary(); }
  static KeyGroup parameter_keys() { return Description::parameters(); }
  static double leg_length(const Config& c) { return c.number("model.a") + c.number("model.b"); }
  static CompassGaitSystem build(const Config& c, FallLimits falls, SystemSetup& setup);
  void describe(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, int side, nlohmann::json& out) const;
  void impact_report(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, int side, bool inverse,
                     nlohmann::json& out) const;
  DrawnBodies drawn_bodies(const Eigen::VectorXd& q, int side) const;

  // Per-step disturbance (hybrid/disturbance.hpp): landing height and slope; no controller.
  void apply_step_disturbance(const StepDisturbance& d) {
    ground_height_ = d.ground_height;
    if (d.slope_offset != 0.0) model_ = CompassGait(model_.params(), model_.slope() + d.slope_offset);
  }
  double ground_height() const { return ground_height_; }
  // Velocity jump of a push P [N s] on the hip (x, z components of P): M (qd+ - qd-) = J_hip^T P.
  Eigen::Vector2d push_velocity_change(const State& x, const Mode&, const Eigen::Vector3d& P) const {
    const Eigen::Vector2d q = x.head<2>();
    const Eigen::Matrix2d Jh = model_.kinematics<double>(q).Jh;
    return model_.mass_matrix<double>(q).ldlt().solve(Jh.transpose() * Eigen::Vector2d(P[0], P[2]));
  }
  // Angles from the vertical are unchanged: the stance pitch from the new ground normal moves.
  static void rotate_frame(State& x, double angle) { x[0] -= angle; }

  template <class T>
  void rhs(double, const StateT<T>& x, const Mode&, StateT<T>& xd) const {
    const Vec2T<T> q = x.template head<2>(), qd = x.template tail<2>();
    const Mat2T<T> M = model_.mass_matrix(q);
    const Vec2T<T> r = -model_.coriolis(q, qd) * qd - model_.gravity(q);
    xd.template head<2>() = qd;
    xd.template tail<2>() = M.inverse() * r;
  }
  template <class T>
  T guard(int root, const StateT<T>& x, const Mode& mode) const {
    using std::cos;
    using std::sin;
    const double l = model_.params().leg_length();
    switch (root) {
      // toe height l (cos q0 - cos(q0 + q1)), written as a product: the difference of cosines cancels
      // to exactly 0 near q0 = 0, q1 = 0 (legs passing under a vertical stance leg, e.g. after a push),
      // and CVODES stops with "root found at and very near t" on a function that is 0 on an interval.
      case kHeelStrike:
        return mode.armed ? 2.0 * l * sin(x[0] + 0.5 * x[1]) * sin(0.5 * x[1]) - ground_height_ : T(1.0);
      case kLegsPass: return mode.armed ? T(1.0) : l * (sin(x[0]) - sin(x[0] + x[1]));
      case kHipLow: return l * cos(x[0]) - falls_.min_hip_height;
      default: return T(1.0);
    }
  }
  void guards(const State& x, const Mode& mode, double* g) const {
    for (int i = 0; i < kRoots; ++i) g[i] = guard<double>(i, x, mode);
  }
  // no event inside a step (no lock, no controller)
  template <class T>
  void event_reset(int, StateT<T>&, Mode&) const {
    throw std::logic_error(std::string(name()) + ": no event inside a step");
  }
  template <class T>
  StateT<T> reset(const StateT<T>& xm, const Mode&) const {
    StateT<T> xp;
    xp << xm[0] + xm[1], -xm[1], model_.impact_rates<T>(xm.template head<2>(), xm.template tail<2>());
    return xp;
  }
  ImpactOutcome<N> impact(const State& xm, const Mode& mode) const;
  static State mirror(const State& x) { return x; }
  static std::vector<std::string> channel_names() { return {"energy", "com_x", "com_z", "toe_height"}; }
  void channels(double t, const State& x, const Mode& mode, double* out) const;
  double hip_height(const State& x) const { return model_.hip_height(x.head<2>()); }

 private:
  CompassGait model_;
  FallLimits falls_;
  double ground_height_ = 0.0;  // landing height of this step's heel strike [m]
};

class SimplestWalkerSystem : public EventLayout, public WalkerTraits {
 public:
  static constexpr int N = 4;
  static constexpr int nq = 2;
  using State = Eigen::Matrix<double, N, 1>;
  template <class T> using StateT = Eigen::Matrix<T, N, 1>;
  using Description = SimplestWalkerDescription;  // the same walker through the interface (tested equal)

  SimplestWalkerSystem() = default;
  SimplestWalkerSystem(const SimplestWalker& model, const FallLimits& falls) : model_(model), falls_(falls) {}
  const SimplestWalker& model() const { return model_; }
  const FallLimits& falls() const { return falls_; }
  static const char* name() { return "simplest_walker"; }
  static std::vector<std::string> coordinate_names() { return {"theta", "phi", "theta_dot", "phi_dot"}; }
  bool time_dependent() const { return false; }

  // the model registry's hooks (hybrid/walker_traits.hpp); build() in scenario/model_setup.cpp
  static constexpr bool has_push_model = false;  // the massless swing leg's response to a hip impulse is undefined
  static constexpr bool dimensionless = true;    // time in sqrt(l/g), lengths in leg lengths
  static int impact_structural_zeros() { return 2; }
  static std::string impact_structural_zero_explanation() {
    return "2 from the impact map (theta+, phi+ depend on theta- alone: the image is 2-dimensional)";
  }
  static const char* summary() { return Description::summary(); }
  static KeyGroup parameter_keys() { return Description::parameters(); }
  static double leg_length(const Config&) { return 1.0; }  // scaled by its leg
  static SimplestWalkerSystem build(const Config& c, FallLimits falls, SystemSetup& setup);
  void describe(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, int side, nlohmann::json& out) const;
  void impact_report(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, int side, bool inverse,
                     nlohmann::json& out) const;
  DrawnBodies drawn_bodies(const Eigen::VectorXd& q, int side) const;

  // Per-step disturbance (hybrid/disturbance.hpp): landing height [leg lengths] and slope.
  void apply_step_disturbance(const StepDisturbance& d) {
    ground_height_ = d.ground_height;
    if (d.slope_offset != 0.0) model_ = SimplestWalker(model_.slope() + d.slope_offset);
  }
  double ground_height() const { return ground_height_; }
  // The point-mass walker has no push model here (the massless swing leg's response to a hip impulse
  // is a limit the model does not define); the config layer rejects pushes for it.
  Eigen::Vector2d push_velocity_change(const State&, const Mode&, const Eigen::Vector3d&) const {
    throw std::logic_error("simplest_walker: pushes are not modelled");
  }
  // theta - slope is the stance angle from the vertical: unchanged by a new slope.
  static void rotate_frame(State& x, double angle) { x[0] += angle; }

  template <class T>
  void rhs(double, const StateT<T>& x, const Mode&, StateT<T>& xd) const {
    xd.template head<2>() = x.template tail<2>();
    xd.template tail<2>() = model_.acceleration<T>(x.template head<2>(), x.template tail<2>());
  }
  template <class T>
  T guard(int root, const StateT<T>& x, const Mode& mode) const {
    using std::cos;
    switch (root) {
      // 2 theta - phi has the sign of the toe height once the legs have passed (phi < 0):
      // h = 2 sin((2 theta - phi) / 2) |sin(phi / 2)|; touchdown is its downward zero. On uneven
      // ground the toe height itself, cos(theta) - cos(theta - phi), minus the landing height.
      case kHeelStrike:
        if (!mode.armed) return T(1.0);
        if (ground_height_ == 0.0) return 2.0 * x[0] - x[1];
        return cos(x[0]) - cos(x[0] - x[1]) - ground_height_;
      // legs pass when the swing toe moves ahead: phi crosses zero downward
      case kLegsPass: return mode.armed ? T(1.0) : -x[1];
      case kHipLow: return cos(x[0]) - falls_.min_hip_height;
      default: return T(1.0);
    }
  }
  void guards(const State& x, const Mode& mode, double* g) const {
    for (int i = 0; i < kRoots; ++i) g[i] = guard<double>(i, x, mode);
  }
  // no event inside a step (no lock, no controller)
  template <class T>
  void event_reset(int, StateT<T>&, Mode&) const {
    throw std::logic_error(std::string(name()) + ": no event inside a step");
  }
  // Garcia's eq. (5) uses phi = 2 theta at heel strike; on uneven ground the inter-leg angle phi-
  // takes its place (the impulsive dynamics see only the legs' relative angle):
  // theta+ = theta- - phi-, phi+ = -phi-, theta'+ = cos(phi-) theta'-, phi'+ = cos(phi-)(1 - cos(phi-)) theta'-.
  template <class T>
  StateT<T> reset(const StateT<T>& xm, const Mode&) const {
    StateT<T> xp;
    if (ground_height_ == 0.0) {
      model_.impact<T>(xm, xp);
    } else {
      using std::cos;
      const T c = cos(xm[1]);
      xp[0] = xm[0] - xm[1];
      xp[1] = -xm[1];
      xp[2] = c * xm[2];
      xp[3] = c * (1.0 - c) * xm[2];
    }
    return xp;
  }
  ImpactOutcome<N> impact(const State& xm, const Mode& mode) const;
  static State mirror(const State& x) { return x; }
  static std::vector<std::string> channel_names() { return {"energy", "toe_height"}; }
  void channels(double t, const State& x, const Mode& mode, double* out) const;
  double hip_height(const State& x) const { return model_.hip_height(x.head<2>()); }

 private:
  SimplestWalker model_;
  FallLimits falls_;
  double ground_height_ = 0.0;  // landing height of this step's heel strike [leg lengths]
};

}  // namespace stridemap
