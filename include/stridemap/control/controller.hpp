// The controller interface (issue 17, part 2): a controller is a value made of control terms, each
// a small type that declares its keys, its torque tau(t, q, qd, mode, support side), and any events
// and resets of its own. A walker's system composes its terms at compile time (no virtual call per
// right-hand side); `control.terms` says which act. docs/conventions.md, "Writing a controller".
//
// Closed loop. A term adds a torque on the generalised coordinates; a model-cancelling term (the
// paper's decoupling, Eq. 7) also declares a part proportional to qdd, tau = M* qdd + C* qd, which
// the solver moves to the left-hand side,
//     (M - M*) qdd = sum of torques - C qd - g + C* qd   (+ constraint forces of a locked mode),
// so that no term is ever evaluated with a lagged acceleration.
//
// A term (see control/biped3d_terms.hpp for the paper's, PdTerm below for a user's) is a struct
// deriving from ControlTerm with
//   static const char* name();            its entry in control.terms
//   static KeyGroup keys();               its control.<name>.* keys (declared next to from_config)
//   static Term from_config(const Config&, ...);   reads them
//   static constexpr int channel;         the recorded torque it belongs to (the system's channels)
//   template <class T, class Plant>
//   Vec<T> torque(const Plant& controller_model, const ControlInput<T, nq>& in) const;
// templated on the scalar, so that ceres::Jet gives the exact Jacobians of the closed loop. Optional:
//   static constexpr bool cancels = true;     and cancellation(plant, in, lhs, rhs): lhs -= M*, rhs += C* qd
//   static constexpr bool has_torque = false; a term made of an event only (the hip lock)
//   bool time_dependent() const;              tau depends on the step time t (reset to 0 at each
//                                             heel strike, the one reset every term shares)
// and an event of its own (the hip lock, control/biped3d_terms.hpp; a user's, tests/test_controllers.cpp):
//   static constexpr int event_root;          EventLayout::kTermEvent (any term), kHipLock (the lock)
//   template <class T, class X> T guard(const X& x, const Mode& mode) const;   the event is its zero
//   template <class X> void reset(X& x, Mode& mode) const;   the state and mode after it
// The simulator locates the guard's zero (hybrid/simulator.hpp), applies the declared reset and, for
// the exact Jacobian, differentiates it (ceres::Jet) into the saltation matrix. A kTermEvent happens
// at most once a step: mode.term_event is set after it (a term reads it, e.g. to switch a reference)
// and turns the guard off until the next heel strike. The hip lock is nothing but the paper's term's
// event: no system or simulator applies a lock of its own to a term-controlled walker.
#pragma once

#include <Eigen/Dense>
#include <string>
#include <type_traits>
#include <vector>

#include "stridemap/hybrid/events.hpp"

namespace stridemap {

// The recorded torques (trajectory channels tau_<name>1..nq): the paper's terms' and tau_user, the
// channel of a user's terms (control/pd_reference.hpp, control/runtime_controller.hpp).
enum TorqueChannel { kDecouplingTorque, kGravityTorque, kEnergyFeedbackTorque, kLockTorque, kRollTorque, kUserTorque,
                     kTorqueChannels };

// A channel's trajectory columns: <prefix>1 .. <prefix>nq; their sum over the channels is "tau".
inline const char* torque_channel_prefix(int channel) {
  static const char* const prefix[kTorqueChannels] = {"tau_dcp", "tau_g", "tau_ef", "tau_lock", "tau_roll", "tau_user"};
  return prefix[channel];
}

// The names (control.terms entries) of the terms of `controller` that act, by their channel: what
// each recorded torque column is made of (a figure names a torque by its terms, tau_user by "pd").
template <class Controller>
std::vector<std::vector<std::string>> acting_terms_by_channel(const Controller& controller) {
  std::vector<std::vector<std::string>> names(kTorqueChannels);
  controller.for_each_term([&](const auto& term) {
    using Term = std::decay_t<decltype(term)>;
    if (term.on) names[Term::channel].push_back(Term::name());
  });
  return names;
}

// What a term sees: the step time, the (measured) coordinates and rates, the mode (support side,
// armed, locked), and the controller model's M(q) and C(q, qd) when the system has them already
// (nullptr otherwise: a term that needs them computes them from its plant).
template <class T, int nq> struct ControlInput {
  using Vec = Eigen::Matrix<T, nq, 1>;
  using Mat = Eigen::Matrix<T, nq, nq>;
  double t;
  const Vec& q;
  const Vec& qd;
  const Mode& mode;
  const Mat* M = nullptr;
  const Mat* C = nullptr;
};

// The common part of every term: whether control.terms selected it. A term converts to bool and is
// switched by assigning one (ctl.gravity = true), so a controller reads like its list of terms.
struct ControlTerm {
  static constexpr bool has_torque = true;
  static constexpr bool cancels = false;
  bool on = false;
  explicit operator bool() const { return on; }
  ControlTerm& operator=(bool b) {
    on = b;
    return *this;
  }
  bool time_dependent() const { return false; }
};

// The event root a term declares (event_root), -1 for none.
template <class Term, class = void>
struct term_event_root : std::integral_constant<int, -1> {};
template <class Term>
struct term_event_root<Term, std::void_t<decltype(Term::event_root)>> : std::integral_constant<int, Term::event_root> {};

// The guard of the event the active term declares at `Root` (the constant 1, never crossing, when none
// does or a kTermEvent has happened this step). Compile-time dispatch over the terms: no virtual call.
template <int Root, class T, class Controller, class X>
inline T term_event_guard(const Controller& controller, const X& x, const Mode& mode) {
  T g = T(1.0);
  if (Root == EventLayout::kTermEvent && mode.term_event) return g;
  controller.for_each_term([&](const auto& term) {
    using Term = std::decay_t<decltype(term)>;
    if constexpr (term_event_root<Term>::value == Root) {
      if (term.on) g = term.template guard<T>(x, mode);
    }
  });
  return g;
}

// The reset of that term's event, applied to (x, mode); false when no active term declares `Root`.
template <int Root, class Controller, class X>
inline bool apply_term_event_reset(const Controller& controller, X& x, Mode& mode) {
  bool applied = false;
  controller.for_each_term([&](const auto& term) {
    using Term = std::decay_t<decltype(term)>;
    if constexpr (term_event_root<Term>::value == Root) {
      if (term.on && !applied) {
        term.reset(x, mode);
        applied = true;
      }
    }
  });
  if (applied && Root == EventLayout::kTermEvent) mode.term_event = true;
  return applied;
}

// No record of the terms' torques: the hot path.
struct NoRecord {};

// Sum of the active terms' torques of `controller` (anything with for_each_term(f), calling f on
// each term in its fixed order) at one instant, into `torque` (zero on entry). `record`, for
// T = double only, receives each term's torque by its channel: record->add(channel, tau). The order
// of the sum is the terms' order, so that a composition gives the same floating-point result
// wherever it is evaluated.
template <class Controller, class Plant, class T, int nq, class Record>
inline void compose_torque(const Controller& controller, const Plant& plant, const ControlInput<T, nq>& in,
                           Eigen::Matrix<T, nq, 1>& torque, Record* record = static_cast<NoRecord*>(nullptr)) {
  controller.for_each_term([&](const auto& term) {
    using Term = std::decay_t<decltype(term)>;
    if constexpr (Term::has_torque) {
      if (!term.on) return;
      const Eigen::Matrix<T, nq, 1> tau = term.torque(plant, in);
      torque += tau;
      if constexpr (std::is_same_v<T, double> && !std::is_same_v<Record, NoRecord>) {
        if (record) record->add(Term::channel, tau);
      }
    }
  });
}

// The model-cancelling terms' share of the closed loop, applied to the system's equation
// lhs qdd = rhs: lhs -= M*, rhs += C* qd (each term's cancellation() does both, touching only the
// entries its M* has). Returns whether any such term acts.
template <class Controller, class Plant, class T, int nq>
inline bool cancel_model_terms(const Controller& controller, const Plant& plant, const ControlInput<T, nq>& in,
                               Eigen::Matrix<T, nq, nq>& lhs, Eigen::Matrix<T, nq, 1>& rhs) {
  bool any = false;
  controller.for_each_term([&](const auto& term) {
    using Term = std::decay_t<decltype(term)>;
    if constexpr (Term::cancels) {
      if (!term.on) return;
      term.cancellation(plant, in, lhs, rhs);
      any = true;
    }
  });
  return any;
}

}  // namespace stridemap
