// The walking model chosen by the config: model.type, its parameters and the ground slope (keys
// declared in scenario/model_options.cpp, read there and nowhere else).
#pragma once

#include <string>

#include "stridemap/config/keys.hpp"
#include "stridemap/model/biped3d.hpp"
#include "stridemap/model/compass_gait.hpp"

namespace stridemap {

struct ModelOptions {
  std::string type;       // model.type: biped3d | compass_gait | simplest_walker
  double slope = 0.0;     // ground.slope [rad], downhill positive
  Biped3dParams biped3d;  // model.m1..m3, l1..l3, g
  CompassGaitParams compass_gait;  // model.leg_mass, hip_mass, a, b, g
  // Reads and checks the keys (l3 = l1 for biped3d's mirror, a + b > 0); ConfigError names the key.
  static ModelOptions from_config(const Config& c);
};

KeyGroup model_keys();

}  // namespace stridemap
