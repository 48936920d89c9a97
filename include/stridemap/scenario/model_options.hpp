// The walking model chosen by the config: model.type and the ground slope. model.type's choices and
// every model's own model.* keys come from the model registry (scenario/models.hpp); each model reads
// its keys itself (its description or system's build()).
#pragma once

#include <string>

#include "stridemap/config/keys.hpp"

namespace stridemap {

struct ModelOptions {
  std::string type;    // model.type: one of the registered models
  double slope = 0.0;  // ground.slope [rad], downhill positive
  // Reads model.type and ground.slope and refuses a model.* key of another model (ConfigError naming it).
  static ModelOptions from_config(const Config& c);
};

// model.type, every registered model's keys in registration order (a key read by several models once,
// its documentation naming them), ground.slope.
KeyGroup model_keys();

}  // namespace stridemap
