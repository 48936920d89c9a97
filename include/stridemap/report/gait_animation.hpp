// The walker's bodies over one stride of a limit cycle, for drawing it walk (stridemap report): the
// positions of the stance foot, hip, pelvis end and swing toe in the ground frame (x downhill along
// the slope, y to the left, z normal to the ground; docs/conventions.md section 1), sampled in time,
// with the support side and the hip lock of each sample. A map of an odd number of steps is followed
// by its mirror image (the next step, on the other leg), so that the frames cover both legs' steps and
// the stride repeats by a translation.
#pragma once

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include "stridemap/returnmap/return_map.hpp"

namespace stridemap {

// From the post-impact state x on the map's section, about `samples` samples per map evaluation.
// JSON: model, dimensions (3 or 2), slope [rad], length_unit, time_unit, seconds_per_time_unit,
// duration, stride (x, y displacement of the stance foot per stride), and per sample t, side, locked,
// step and the bodies' positions (stance_foot, hip, swing_hip, toe; biped3d also pelvis); columns and
// rows: the map's own samples (ReturnMap::trajectory: time, mode, state, channels such as torques).
// Planar walkers also: drawing {limbs (per sample, each segment [x0, y0, z0, x1, y1, z1]), limb_parts
// (each segment's part: stance, swing, idle), joints (per sample)}, from the description's drawing().
// torques: the recorded torque channels that carry a term of the controller, [{column (the prefix of
// its columns <column>1 .. <column>nq), terms (the control.terms names summed in it)}].
nlohmann::json gait_animation(ReturnMap& map, const Eigen::VectorXd& x, int samples = 240);

}  // namespace stridemap
