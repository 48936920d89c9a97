// The passive planar walkers as hybrid systems, with the same event layout as Biped3dSystem
// (hybrid/events.hpp). State x = (q, qd) with q as in the model headers.
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "stridemap/hybrid/biped3d_system.hpp"
#include "stridemap/hybrid/events.hpp"
#include "stridemap/hybrid/fall_limits.hpp"
#include "stridemap/model/compass_gait.hpp"
#include "stridemap/model/simplest_walker.hpp"

namespace stridemap {

class CompassGaitSystem {
 public:
  static constexpr int N = 4;
  static constexpr int nq = 2;
  using State = Eigen::Matrix<double, N, 1>;
  template <class T> using StateT = Eigen::Matrix<T, N, 1>;
  // same event layout as Biped3dSystem
  static constexpr int kHeelStrike = Biped3dSystem::kHeelStrike, kLegsPass = Biped3dSystem::kLegsPass,
                       kHipLock = Biped3dSystem::kHipLock, kHipLow = Biped3dSystem::kHipLow,
                       kRollLimit = Biped3dSystem::kRollLimit, kCounter = Biped3dSystem::kCounter,
                       kRoots = Biped3dSystem::kRoots;

  CompassGaitSystem() = default;
  CompassGaitSystem(const CompassGait& model, const FallLimits& falls) : model_(model), falls_(falls) {}
  const CompassGait& model() const { return model_; }
  const FallLimits& falls() const { return falls_; }
  static const char* name() { return "compass_gait"; }
  static std::vector<std::string> coordinate_names() { return {"q_stance", "q_hip", "qd_stance", "qd_hip"}; }
  bool time_dependent() const { return false; }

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
      case Biped3dSystem::kHeelStrike: return mode.armed ? l * (cos(x[0]) - cos(x[0] + x[1])) : T(1.0);
      case Biped3dSystem::kLegsPass: return mode.armed ? T(1.0) : l * (sin(x[0]) - sin(x[0] + x[1]));
      case Biped3dSystem::kHipLow: return l * cos(x[0]) - falls_.min_hip_height;
      default: return T(1.0);
    }
  }
  static void root_directions(int* dir) { Biped3dSystem::root_directions(dir); }  // touchdown: downward
  void guards(const State& x, const Mode& mode, double* g) const {
    for (int i = 0; i < kRoots; ++i) g[i] = guard<double>(i, x, mode);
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
};

class SimplestWalkerSystem {
 public:
  static constexpr int N = 4;
  static constexpr int nq = 2;
  using State = Eigen::Matrix<double, N, 1>;
  template <class T> using StateT = Eigen::Matrix<T, N, 1>;
  // same event layout as Biped3dSystem
  static constexpr int kHeelStrike = Biped3dSystem::kHeelStrike, kLegsPass = Biped3dSystem::kLegsPass,
                       kHipLock = Biped3dSystem::kHipLock, kHipLow = Biped3dSystem::kHipLow,
                       kRollLimit = Biped3dSystem::kRollLimit, kCounter = Biped3dSystem::kCounter,
                       kRoots = Biped3dSystem::kRoots;

  SimplestWalkerSystem() = default;
  SimplestWalkerSystem(const SimplestWalker& model, const FallLimits& falls) : model_(model), falls_(falls) {}
  const SimplestWalker& model() const { return model_; }
  const FallLimits& falls() const { return falls_; }
  static const char* name() { return "simplest_walker"; }
  static std::vector<std::string> coordinate_names() { return {"theta", "phi", "theta_dot", "phi_dot"}; }
  bool time_dependent() const { return false; }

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
      // h = 2 sin((2 theta - phi) / 2) |sin(phi / 2)|; touchdown is its downward zero.
      case Biped3dSystem::kHeelStrike: return mode.armed ? 2.0 * x[0] - x[1] : T(1.0);
      // legs pass when the swing toe moves ahead: phi crosses zero downward
      case Biped3dSystem::kLegsPass: return mode.armed ? T(1.0) : -x[1];
      case Biped3dSystem::kHipLow: return cos(x[0]) - falls_.min_hip_height;
      default: return T(1.0);
    }
  }
  static void root_directions(int* dir) { Biped3dSystem::root_directions(dir); }  // touchdown: downward
  void guards(const State& x, const Mode& mode, double* g) const {
    for (int i = 0; i < kRoots; ++i) g[i] = guard<double>(i, x, mode);
  }
  template <class T>
  StateT<T> reset(const StateT<T>& xm, const Mode&) const {
    StateT<T> xp;
    model_.impact<T>(xm, xp);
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
};

}  // namespace stridemap
