// The model's keys and ModelOptions::from_config (scenario/model_options.hpp). Table I of the paper
// gives biped3d's defaults; the compass gait's are Goswami's.
#include "stridemap/scenario/model_options.hpp"

#include <cmath>

namespace stridemap {

KeyGroup model_keys() {
  return {
        string_key("model.type", "biped3d", {"biped3d", "compass_gait", "simplest_walker"},
            "walking model: the paper's 3D biped, the planar compass gait, or Garcia's simplest walker"),
        number_key("model.m1", "kg", 5.0, 1e-6, 1e4, "biped3d: stance-leg point mass at the leg midpoint (Table I)"),
        number_key("model.m2", "kg", 10.0, 1e-6, 1e4, "biped3d: pelvis point mass at the pelvis midpoint (Table I)"),
        number_key("model.m3", "kg", 5.0, 1e-6, 1e4, "biped3d: swing-leg point mass at the leg midpoint (Table I)"),
        number_key("model.l1", "m", 1.0, 1e-3, 100, "biped3d: stance-leg length (Table I)"),
        number_key("model.l2", "m", 0.3, 1e-3, 100, "biped3d: pelvis length (Table I)"),
        number_key("model.l3", "m", 1.0, 1e-3, 100,
            "biped3d: swing-leg length (Table I); heel strike on flat ground needs l3 = l1 for the mirror"),
        number_key("model.g", "m/s^2", 9.81, 1e-6, 1e3, "gravitational acceleration (biped3d, compass_gait)"),
        number_key("model.leg_mass", "kg", 5.0, 1e-6, 1e4, "compass_gait: leg point mass m"),
        number_key("model.hip_mass", "kg", 10.0, 0.0, 1e4, "compass_gait: hip point mass m_h"),
        number_key("model.a", "m", 0.5, 0.0, 100, "compass_gait: distance from the foot to the leg mass"),
        number_key("model.b", "m", 0.5, 0.0, 100, "compass_gait: distance from the leg mass to the hip"),
        number_key("ground.slope", "rad", 0.0, -0.5, 0.5,
            "ground slope, downhill positive; the paper's controlled gaits walk on level ground (0)"),
  };
}

ModelOptions ModelOptions::from_config(const Config& c) {
  ModelOptions o;
  o.type = c.string("model.type");
  o.slope = c.number("ground.slope");
  Biped3dParams& p = o.biped3d;
  p.m1 = c.number("model.m1");
  p.m2 = c.number("model.m2");
  p.m3 = c.number("model.m3");
  p.l1 = c.number("model.l1");
  p.l2 = c.number("model.l2");
  p.l3 = c.number("model.l3");
  p.g = c.number("model.g");
  CompassGaitParams& cg = o.compass_gait;
  cg.m = c.number("model.leg_mass");
  cg.mh = c.number("model.hip_mass");
  cg.a = c.number("model.a");
  cg.b = c.number("model.b");
  cg.g = c.number("model.g");
  if (o.type == "biped3d" && std::abs(p.l1 - p.l3) > 1e-12)
    throw ConfigError("model.l3: must equal model.l1 (" + std::to_string(p.l1) +
                      "): with unequal legs the relabelled walker does not stand on flat ground after heel strike");
  if (o.type == "compass_gait" && cg.a + cg.b <= 0.0) throw ConfigError("model.a: leg length a + b must be positive");
  return o;
}

}  // namespace stridemap
