// From a validated Config to the objects that run: the hybrid system (model + control + falls), the
// initial state, the integrator options and the return-map choice. All model-dependent checks
// (vector lengths, l1 = l3 for biped3d's mirror) happen here, with messages naming the key.
#pragma once

#include <Eigen/Dense>
#include <string>
#include <variant>

#include "stridemap/config/config.hpp"
#include "stridemap/hybrid/biped3d_system.hpp"
#include "stridemap/hybrid/cvodes_integrator.hpp"
#include "stridemap/hybrid/planar_systems.hpp"

namespace stridemap {

using AnySystem = std::variant<Biped3dSystem, CompassGaitSystem, SimplestWalkerSystem>;

struct Scenario {
  Config config;
  std::string model_type;
  AnySystem system;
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
Biped3dControl build_biped3d_control(const Config& config);

}  // namespace stridemap
