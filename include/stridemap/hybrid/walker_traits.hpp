// What the analyses may ask of a walking system without naming its model. Every hybrid system
// (biped3d_system.hpp, planar_systems.hpp, derived_system.hpp) derives from WalkerTraits and overrides
// what differs; the model registry (scenario/models.hpp) reads these, and nothing downstream of it
// compares a model's name.
//
// A system also provides, besides the vector field, guards and resets the simulator uses:
//   static const char* name();                  its model.type
//   static const char* summary();               one line for model.type's documentation
//   static KeyGroup parameter_keys();           its model.* keys
//   static double leg_length(const Config&);    the length a step is compared with (degenerate cycles)
//   static System build(const Config&, FallLimits, SystemSetup&);  from a validated config
//   void describe(q, qd, side, json&) const;    `stridemap model`: M, C, g, energies, toe, CoM
//   void impact_report(q, qd, side, inverse, json&) const;  `stridemap impact`
//   DrawnBodies drawn_bodies(q, side) const;    `stridemap report`'s drawing of the walker
#pragma once

#include <Eigen/Dense>
#include <string>
#include <utility>
#include <vector>

#include "stridemap/config/config.hpp"
#include "stridemap/hybrid/events.hpp"
#include "stridemap/model/walker_description.hpp"  // LimbPart

namespace stridemap {

struct WalkerTraits {
  // A spatial walker with a left and a right support (mirror images): the step map mirrors back to the
  // starting side, the default map is the stride map, pushes may be lateral, walks alternate the side.
  static constexpr bool has_support_side = false;
  // Reads control.* and the controller's disturbances (disturbance.plant.*, torque.*, sensor.*).
  static constexpr bool has_controller = false;
  // Models a push (disturbance.push.*): push_velocity_change() is defined.
  static constexpr bool has_push_model = true;
  // Time in sqrt(l/g) and lengths in leg lengths (the units robustness reports name).
  static constexpr bool dimensionless = false;
  // Structural zero multipliers of one step's map that come from the impact (hip lock aside): the image
  // of the map lies on the heel-strike guard (1), or the reset forgets more (the simplest walker's 2).
  static int impact_structural_zeros() { return 1; }
  static std::string impact_structural_zero_explanation() {
    return "1 from the section (the post-impact state lies on the heel-strike guard)";
  }
  // The structural zero of a lock event inside every step (biped3d's hip lock; a knee lock).
  static std::string lock_structural_zero_explanation() {
    return "1 from the hip lock (qd3 = 0 is imposed, its pre-lock value is forgotten)";
  }
};

// The points `stridemap report` draws the walker with (report/gait_animation.hpp): hip, pelvis end,
// swing hip and swing toe, relative to the stance contact in the ground frame (x forward, y left,
// z up; a planar walker's y is 0 and its pelvis and swing hip are its hip).
// A planar walker also gives its drawing: segments with their part in the gait, and joints
// (a description's drawing(), model/walker_description.hpp; biped3d is drawn by the page from its points).
struct DrawnBodies {
  Eigen::Vector3d hip = Eigen::Vector3d::Zero(), pelvis = Eigen::Vector3d::Zero(),
                  swing_hip = Eigen::Vector3d::Zero(), toe = Eigen::Vector3d::Zero();
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> limbs;
  std::vector<LimbPart> parts;  // one per limb
  std::vector<Eigen::Vector3d> joints;
};

// The sink of a description's drawing: positions (x, z) of a planar description, (x, y, z) of a
// spatial one, into DrawnBodies' ground frame.
struct DrawingSink {
  DrawnBodies& b;
  template <class P>
  static Eigen::Vector3d ground(const Eigen::MatrixBase<P>& p) {
    if constexpr (P::RowsAtCompileTime == 2) {
      return {p[0], 0.0, p[1]};
    } else {
      return p;
    }
  }
  template <class P, class R>
  void limb(const Eigen::MatrixBase<P>& from, const Eigen::MatrixBase<R>& to, LimbPart part) {
    b.limbs.emplace_back(ground(from), ground(to));
    b.parts.push_back(part);
  }
  template <class P>
  void joint(const Eigen::MatrixBase<P>& p) {
    b.joints.push_back(ground(p));
  }
};

// What a system's build() sets besides the system itself.
struct SystemSetup {
  Eigen::VectorXd x0;  // post-impact state of the first step (initial.q, initial.qd or the model's default)
  Mode mode0;
  std::string control_description = "passive";
};

// (initial.q, initial.qd), each of the model's length, or the model's defaults.
inline Eigen::VectorXd initial_state_from_config(const Config& c, const Eigen::VectorXd& q_def,
                                                 const Eigen::VectorXd& qd_def) {
  const size_t nq = static_cast<size_t>(q_def.size());
  const std::vector<double> dq(q_def.data(), q_def.data() + nq), dqd(qd_def.data(), qd_def.data() + nq);
  const std::vector<double> q = c.optional_vector("initial.q", nq).value_or(dq);
  const std::vector<double> qd = c.optional_vector("initial.qd", nq).value_or(dqd);
  Eigen::VectorXd x(2 * nq);
  for (size_t i = 0; i < nq; ++i) {
    x[i] = q[i];
    x[nq + i] = qd[i];
  }
  return x;
}

}  // namespace stridemap
