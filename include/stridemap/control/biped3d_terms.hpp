// The paper's control terms for the 3D biped ("Three-Dimensional Limit Cycle Walking with Joint
// Actuation", Eq. 30 and Section III-B) as terms of the controller interface (control/controller.hpp),
// and Biped3dControl, the composition `control.terms` selects: decoupling (Eq. 7), gravity
// reconstruction (Eq. 9), energy feedback (Eq. 18, with its denominator counter), the hip lock
// (Eqs. 19-21: an event and a reset, no torque of its own), one roll law (Eq. 27 or Eq. 29), and the
// terms any walker can take: the PD reference (control/pd_reference.hpp) and a run-time function
// (control/runtime_controller.hpp). The formulas live in the headers included below; each term's keys and
// from_config in src/control/biped3d_terms.cpp; control.terms in scenario/control_options.hpp.
#pragma once

#include <string>

#include "stridemap/config/config.hpp"
#include "stridemap/config/keys.hpp"
#include "stridemap/control/controller.hpp"
#include "stridemap/control/decoupling.hpp"
#include "stridemap/control/empirical_roll.hpp"
#include "stridemap/control/energy_feedback.hpp"
#include "stridemap/control/gravity_reconstruction.hpp"
#include "stridemap/control/pd_reference.hpp"
#include "stridemap/control/runtime_controller.hpp"
#include "stridemap/control/spline_roll.hpp"
#include "stridemap/model/biped3d.hpp"

namespace stridemap {

using Biped3dInput = ControlInput<double, 3>;
template <class T> using Biped3dInputT = ControlInput<T, 3>;

// tau_dcp = M* qdd + C* qd, Eq. (7): cancels the roll-to-pitch coupling of the controller's model.
struct DecouplingTerm : ControlTerm {
  using ControlTerm::operator=;
  static const char* name() { return "decoupling"; }
  static constexpr bool has_torque = false;
  static constexpr bool cancels = true;
  static constexpr int channel = kDecouplingTorque;
  // lhs -= M* (Eq. 5: the pitch rows' roll column), rhs += C* qd (Eq. 6)
  template <class T>
  void cancellation(const Biped3d& model, const Biped3dInputT<T>& in, Mat3T<T>& lhs, Vec3T<T>& rhs) const {
    if (in.M) {  // the nominal loop: the plant's M and C, already computed
      lhs(1, 0) -= (*in.M)(1, 0);
      lhs(2, 0) -= (*in.M)(2, 0);
      rhs += decoupling_velocity_torque(*in.C, in.qd);
    } else {
      const Mat3T<T> M = model.mass_matrix(in.q, in.mode.side);
      lhs(1, 0) -= M(1, 0);
      lhs(2, 0) -= M(2, 0);
      rhs += decoupling_velocity_torque(model.coriolis(in.q, in.qd, in.mode.side), in.qd);
    }
  }
};

// tau_g, Eq. (9).
struct GravityTerm : ControlTerm {
  using ControlTerm::operator=;
  static const char* name() { return "gravity"; }
  static constexpr int channel = kGravityTorque;
  template <class T>
  Vec3T<T> torque(const Biped3d& model, const Biped3dInputT<T>& in) const {
    return gravity_reconstruction_torque(model, in.q, in.mode.side);
  }
};

// tau_ef3, Eq. (18); its own event is the counter of the zeros of its denominator mu qd2 + qd3.
struct EnergyFeedbackTerm : ControlTerm {
  using ControlTerm::operator=;
  static const char* name() { return "energy_feedback"; }
  static KeyGroup keys();
  static EnergyFeedbackTerm from_config(const Config& c);
  static constexpr int channel = kEnergyFeedbackTorque;
  EnergyFeedbackParams params;
  template <class T>
  Vec3T<T> torque(const Biped3d& model, const Biped3dInputT<T>& in) const {
    return energy_feedback_torque(model, params, in.q, in.qd);
  }
  // the counter event (hybrid/events.hpp kCounter): counted, changes nothing
  template <class T, class X>
  T counter_guard(const X& x) const {
    return on ? T(params.mu * x[4] + x[5]) : T(1.0);
  }
};

// tau_lock, Eqs. (19)-(21): the first upward zero of qd3 after the legs pass (the end of the
// forward swing) locks the hip; its reset sets qd3 = 0 and the locked mode, in which qd3 = 0 is a
// constraint until heel strike and tau_lock is the constraint's multiplier (the system's solver).
struct HipLockTerm : ControlTerm {
  using ControlTerm::operator=;
  static const char* name() { return "hip_lock"; }
  static constexpr bool has_torque = false;
  static constexpr int channel = kLockTorque;
  static constexpr int event_root = EventLayout::kHipLock;  // the simulator's lock slot
  template <class T, class X>
  T guard(const X& x, const Mode& mode) const {
    return (on && mode.armed && !mode.locked) ? T(x[5]) : T(1.0);
  }
  template <class X>
  static void reset(X& x, Mode& mode) {
    x[5] = typename X::Scalar(0.0);
    mode.locked = true;
  }
};

// tau_spl, Eq. (27).
struct SplineRollTerm : ControlTerm {
  using ControlTerm::operator=;
  static const char* name() { return "spline_roll"; }
  static KeyGroup keys();
  static SplineRollTerm from_config(const Config& c);
  static constexpr int channel = kRollTorque;
  SplineRollReference reference;
  bool time_dependent() const { return true; }
  template <class T>
  Vec3T<T> torque(const Biped3d&, const Biped3dInputT<T>& in) const {
    return Vec3T<T>(spline_roll_torque(reference, in.t, in.mode.side, in.q[0], in.qd[0]), T(0.0), T(0.0));
  }
};

// tau_emp, Eq. (29).
struct EmpiricalRollTerm : ControlTerm {
  using ControlTerm::operator=;
  static const char* name() { return "empirical_roll"; }
  static KeyGroup keys();
  static EmpiricalRollTerm from_config(const Config& c);
  static constexpr int channel = kRollTorque;
  EmpiricalRollParams params;
  template <class T>
  Vec3T<T> torque(const Biped3d& model, const Biped3dInputT<T>& in) const {
    return Vec3T<T>(empirical_roll_torque(model, params, in.mode.side, in.q, in.qd), T(0.0), T(0.0));
  }
};

// The controller of the 3D biped: every term it can take, in the order they are summed.
struct Biped3dControl {
  DecouplingTerm decoupling;          // tau_dcp, Eq. (7)
  GravityTerm gravity;                // tau_g, Eq. (9)
  EnergyFeedbackTerm energy_feedback; // tau_ef3, Eq. (18)
  HipLockTerm hip_lock;               // tau_lock, Eqs. (19)-(21)
  SplineRollTerm spline_roll;         // tau_spl, Eq. (27)
  EmpiricalRollTerm empirical_roll;   // tau_emp, Eq. (29)
  PdTerm<3> pd;                       // tau_user: a PD on a reference
  RuntimeTerm<3> runtime;             // tau_user: a function given at run time (Python)

  template <class F> void for_each_term(F&& f) const {
    f(decoupling);
    f(gravity);
    f(energy_feedback);
    f(hip_lock);
    f(spline_roll);
    f(empirical_roll);
    f(pd);
    f(runtime);
  }
  bool any() const {
    bool a = false;
    for_each_term([&](const auto& t) { a = a || t.on; });
    return a;
  }
  bool time_dependent() const {
    bool a = false;
    for_each_term([&](const auto& t) { a = a || (t.on && t.time_dependent()); });
    return a;
  }
};

}  // namespace stridemap
