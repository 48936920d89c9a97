// What disturbs one step: the per-step input of HybridSimulator::step (robustness/ builds these from
// the config section `disturbance` and each sample's random streams).
//
// Semantics (every model follows them):
//   ground height  the heel strike that ends the step lands on ground `ground_height` above the stance
//                  foot (a step up for > 0): the heel-strike guard is toe_height - ground_height. The
//                  walker's coordinates are relative to the stance foot, so the next step starts on
//                  the new level; heights are relative from step to step (terraces).
//   slope          the step is walked on ground of slope ground.slope + slope_offset (gravity tilted
//                  accordingly). The ramp starts at the stance foot, so the toe lands on it as on flat
//                  ground. The start state is given in the frame of the previous step's ground; the
//                  simulator turns it into this step's frame by `frame_rotation` (this step's slope
//                  minus the previous one's): the angles from the vertical are unchanged, the stance
//                  pitch measured from the ground normal moves by the rotation. biped3d: only the
//                  pitch is rotated; the yaw that a pitch rotation of a rolled body would need (of
//                  order q1 * rotation) is neglected, the model has no yaw freedom.
//                  For biped3d the controller keeps the nominal slope: it does not know the ground.
//   push           an impulse P [N s] on the pelvis midpoint (biped3d) or the hip (compass_gait) at
//                  step time push_time, ground frame of the step (x forward/downhill, y left, z up):
//                  qd+ = qd- + M^-1 J^T P (with the hip locked: the impulsive problem with qd3 = 0
//                  kept). The simulator stops the integration at push_time, applies it and restarts.
//                  A push later than the heel strike is not applied (StepResult::push_applied).
//   controller noise (biped3d) constant offsets for the step: the controller sees q + q_offset,
//                  qd + qd_offset and commands torques + torque_offset. Constant within the step, so
//                  the closed-loop field stays smooth for CVODES.
// A default StepDisturbance disturbs nothing, and the step is then bit-identical to an undisturbed one.
#pragma once

#include <Eigen/Dense>

namespace stridemap {

struct StepDisturbance {
  double ground_height = 0.0;   // landing ground above the stance foot [m; planar: as the model's lengths]
  double slope_offset = 0.0;    // this step's slope minus ground.slope [rad]
  double frame_rotation = 0.0;  // this step's slope minus the slope of the frame x0 is given in [rad]
  bool push = false;
  double push_time = 0.0;                                      // step time of the push [s]
  Eigen::Vector3d push_impulse = Eigen::Vector3d::Zero();      // [N s], ground frame
  bool controller_noise = false;                               // biped3d
  Eigen::Vector3d torque_offset = Eigen::Vector3d::Zero();     // [N m]
  Eigen::Vector3d q_offset = Eigen::Vector3d::Zero();          // [rad]
  Eigen::Vector3d qd_offset = Eigen::Vector3d::Zero();         // [rad/s]

  // Whether the system itself changes for the step (guard, slope, controller inputs).
  bool changes_system() const { return ground_height != 0.0 || slope_offset != 0.0 || controller_noise; }
  bool any() const { return changes_system() || frame_rotation != 0.0 || push; }
};

}  // namespace stridemap
