// From a validated Config to the objects that run: the hybrid system (model + control + falls), the
// initial state, the integrator options and the return-map choice. All model-dependent checks
// (vector lengths, l1 = l3 for biped3d's mirror) happen here, in the registered system's build()
// (scenario/models.hpp) or in the options the scenario reads, with messages naming the key.
#pragma once

#include <Eigen/Dense>
#include <string>
#include <variant>

#include "stridemap/config/keys.hpp"
#include "stridemap/hybrid/integrator.hpp"
#include "stridemap/scenario/control_options.hpp"
#include "stridemap/scenario/models.hpp"

namespace stridemap {

struct Scenario {
  Config config;
  std::string model_type;
  AnySystem system;     // one of the registered systems (scenario/models.hpp)
  Eigen::VectorXd x0;  // post-impact state of the first step
  Mode mode0;
  IntegratorOptions integrator;
  long steps = 20;
  double sample_dt = 0.005;
  std::string map = "step";  // resolved: step | stride
  int period = 1;
  std::string control_description;  // e.g. "decoupling + gravity + energy_feedback + hip_lock + spline_roll"
};

Scenario build_scenario(const Config& config);

// The keys the scenario itself reads: initial state, simulate, falls, section, biped3d's plant mismatch
// and torque limits.
KeyGroup scenario_keys();
// Every key group a Scenario is built from (model, control, integrator, scenario_keys): what a resumable
// run that depends on the walker fingerprints (config/keys.hpp effective_text).
std::vector<KeyGroup> scenario_key_groups();

}  // namespace stridemap
