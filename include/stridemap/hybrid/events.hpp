// Discrete state of a walking step and the labelled outcomes of the hybrid simulation.
//
// Event semantics (written down once; every model follows them):
//   legs pass   the swing toe moves ahead of the stance foot (toe_forward crosses 0 upward). It arms
//               heel strike: before it, toe-ground contact is foot scuffing and is ignored (rigid
//               legs without knees pass through the ground near mid-stance; Garcia et al. 1998).
//   heel strike the first touchdown after arming: the toe height (simplest walker: 2 theta - phi,
//               which has its sign once the legs have passed) crossing zero downward. A toe that is
//               below the ground when the legs pass (the stance leg already past vertical, or biped3d
//               rolled toward the swing side) first re-emerges; that upward zero ends the scuffing and
//               is not a heel strike. This is Garcia et al.'s rule of ignoring the collision condition
//               at mid-stance, written as a direction instead of an angle threshold.
//   hip lock    (biped3d with tau_lock) the first upward zero of qd3 after arming: the end of the
//               forward swing; from then on qd3 = 0 is a constraint until heel strike (Eqs. 19-21).
//               The lock slot is the event of the paper's HipLockTerm (control/biped3d_terms.hpp) or
//               a described walker's knee strike; its reset is the one they declare.
//   term event  a control term's own event (control/controller.hpp): its guard's zero, either
//               direction, at most once a step (mode.term_event), reset as the term declares.
//   falls       hip below a height, |q1| beyond a limit, no heel strike within a time limit.
// A mode that starts exactly on a guard does not trigger it again: CVODES masks a root function
// that is zero at the initial time until it moves away from zero, and after an impact the new step
// starts disarmed anyway.
#pragma once

#include <Eigen/Dense>
#include <string>

namespace stridemap {

struct Mode {
  int side = 1;         // +1 right support, -1 left support (planar models: +1 always)
  bool armed = false;   // legs have passed: heel strike may happen
  bool locked = false;  // hip locked (biped3d with tau_lock)
  bool term_event = false;  // a control term's own event (kTermEvent) has happened this step
};

enum class Outcome {
  kWalking,           // every requested step completed
  kHipTooLow,         // the hip fell below falls.min_hip_height
  kRollLimit,         // |q1| exceeded falls.max_roll
  kNoHeelStrike,      // no heel strike within falls.max_step_time
  kIntegratorError,   // CVODES reported an error
  kInvalidImpact,     // negative normal impulse or trailing foot pulled into the ground
  kNonFinite,         // a state or a torque became NaN or infinite
  kModeSequence,      // a shooting segment met another event than the one that ends it
};

// How a simulation segment ends (HybridSimulator::step and ::segment): a whole step (through the hip
// lock), or a shooting segment that ends at the hip lock, at heel strike, or after a fixed duration.
enum class SegmentEnd { kStep, kHipLock, kHeelStrike, kDuration };

inline const char* outcome_name(Outcome o) {
  switch (o) {
    case Outcome::kWalking: return "walking";
    case Outcome::kHipTooLow: return "hip_too_low";
    case Outcome::kRollLimit: return "roll_limit";
    case Outcome::kNoHeelStrike: return "no_heel_strike";
    case Outcome::kIntegratorError: return "integrator_error";
    case Outcome::kInvalidImpact: return "invalid_impact";
    case Outcome::kNonFinite: return "non_finite";
    case Outcome::kModeSequence: return "mode_sequence_changed";
  }
  return "unknown";
}

// A heel strike of any system: the post-impact state and mode, or why the impact is not physical.
template <int N> struct ImpactOutcome {
  Eigen::Matrix<double, N, 1> x_plus;
  Mode mode_plus;
  bool valid = true;
  std::string invalid_reason;
  Eigen::Vector3d impulse = Eigen::Vector3d::Zero();  // ground frame (planar: x, z, 0)
  double step_length = 0.0;                           // toe position along the walking direction
  double kinetic_energy_loss = 0.0;
};

// The event functions of every hybrid system, in this order (indices into the root function vector), and
// the direction in which each one counts: touchdown, the hip falling too low and the roll growing past
// its limit downward, the legs passing and the hip locking upward, the energy-feedback counter and a
// control term's own event either way.
// Each system derives from it, so the planar walkers and the 3D biped share one layout.
struct EventLayout {
  enum Root { kHeelStrike = 0, kLegsPass, kHipLock, kHipLow, kRollLimit, kCounter, kTermEvent, kRoots };
  static void root_directions(int* dir) {
    dir[kHeelStrike] = -1;
    dir[kLegsPass] = 1;
    dir[kHipLock] = 1;
    dir[kHipLow] = -1;
    dir[kRollLimit] = -1;
    dir[kCounter] = 0;
    dir[kTermEvent] = 0;
  }
};

inline const char* side_name(int side) { return side > 0 ? "right" : "left"; }

}  // namespace stridemap
