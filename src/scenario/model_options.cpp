// The model's keys and ModelOptions::from_config (scenario/model_options.hpp). Table I of the paper
// gives biped3d's defaults; the compass gait's are Goswami's.
#include "stridemap/scenario/model_options.hpp"

#include <algorithm>
#include <cmath>
#include <map>

namespace stridemap {

KeyGroup model_keys() {
  return {
        required_in_file(string_key("model.type", "biped3d", {"biped3d", "compass_gait", "simplest_walker"},
            "walking model: the paper's 3D biped, the planar compass gait, or Garcia's simplest walker (required in a config file)")),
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
        number_key("model.b", "m", 0.5, 1e-3, 100,  // a leg of a nanometre walked at 1e5 rad/s
            "compass_gait: distance from the leg mass to the hip"),
        number_key("ground.slope", "rad", 0.0, -0.5, 0.5,
            "ground slope, downhill positive; the paper's controlled gaits walk on level ground (0)"),
  };
}

namespace {
// The model.* keys each model reads: a key of another model's is an error, not silently ignored.
const std::vector<std::string>& keys_of_model(const std::string& type) {
  static const std::map<std::string, std::vector<std::string>> keys = {
      {"biped3d", {"model.m1", "model.m2", "model.m3", "model.l1", "model.l2", "model.l3", "model.g"}},
      {"compass_gait", {"model.leg_mass", "model.hip_mass", "model.a", "model.b", "model.g"}},
      {"simplest_walker", {}}};
  return keys.at(type);
}
}  // namespace

ModelOptions ModelOptions::from_config(const Config& c) {
  ModelOptions o;
  o.type = c.string("model.type");
  const std::vector<std::string>& own = keys_of_model(o.type);
  for (const std::string& key : c.keys())
    if (key.rfind("model.", 0) == 0 && key != "model.type" && std::find(own.begin(), own.end(), key) == own.end()) {
      std::string list;
      for (const std::string& k : own) list += (list.empty() ? "" : ", ") + k;
      throw ConfigError(key + ": does not apply to model.type " + o.type + " (its keys: " +
                        (list.empty() ? "none; the slope is ground.slope" : list) + ")");
    }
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
