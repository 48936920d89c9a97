// build() of the hand-written systems (hybrid/walker_traits.hpp): each reads its model's keys (through
// its description), the slope, its controller and plant mismatch (biped3d), and sets the initial state
// (initial.q, initial.qd or the defaults documented in docs/config.md). Described walkers build
// themselves (hybrid/derived_system.hpp).
#include "stridemap/hybrid/biped3d_system.hpp"
#include "stridemap/hybrid/planar_systems.hpp"
#include "stridemap/scenario/control_options.hpp"

namespace stridemap {

Biped3dSystem Biped3dSystem::build(const Config& c, FallLimits falls, SystemSetup& setup) {
  const Biped3dDescription d(c);
  const Biped3dParams& p = d.p;
  const double slope = c.number("ground.slope");
  const Biped3dControl ctl = build_biped3d_control(c);
  // Model mismatch (disturbance.plant.*): the plant is scaled, the controller keeps the model.* values.
  Biped3dParams plant = p;
  const std::vector<double> ms = c.optional_vector("disturbance.plant.mass_scale", 3).value_or(std::vector<double>{1, 1, 1});
  const std::vector<double> ls = c.optional_vector("disturbance.plant.length_scale", 3).value_or(std::vector<double>{1, 1, 1});
  if (ls[0] != ls[2])
    throw ConfigError("disturbance.plant.length_scale: l1 and l3 must be scaled alike (heel strike on flat ground)");
  plant.m1 *= ms[0];
  plant.m2 *= ms[1];
  plant.m3 *= ms[2];
  plant.l1 *= ls[0];
  plant.l2 *= ls[1];
  plant.l3 *= ls[2];
  Biped3dSystem sys(Biped3d(plant, slope), ctl, falls);
  const bool mismatch = ms != std::vector<double>{1, 1, 1} || ls != std::vector<double>{1, 1, 1};
  if (mismatch) sys.set_controller_model(Biped3d(p, slope));
  if (auto lim = c.optional_vector("disturbance.torque.limit", 3))
    sys.set_torque_limits(Eigen::Vector3d((*lim)[0], (*lim)[1], (*lim)[2]));
  setup.x0 = initial_state_from_config(c, d.default_q(), d.default_qd());
  setup.mode0.side = c.string("initial.side") == "left" ? -1 : 1;
  setup.control_description = control_description(ctl);
  return sys;
}

CompassGaitSystem CompassGaitSystem::build(const Config& c, FallLimits falls, SystemSetup& setup) {
  const CompassGaitDescription d(c);
  setup.x0 = initial_state_from_config(c, d.default_q(), d.default_qd());
  return CompassGaitSystem(CompassGait(d.p, c.number("ground.slope")), falls);
}

SimplestWalkerSystem SimplestWalkerSystem::build(const Config& c, FallLimits falls, SystemSetup& setup) {
  const SimplestWalkerDescription d(c);
  // dimensionless time and lengths: its own defaults for the fall limits
  if (!c.has("falls.max_step_time")) falls.max_step_time = 20.0;
  if (!c.has("falls.min_hip_height")) falls.min_hip_height = 0.5;
  setup.x0 = initial_state_from_config(c, d.default_q(), d.default_qd());
  return SimplestWalkerSystem(SimplestWalker(c.number("ground.slope")), falls);
}

}  // namespace stridemap
