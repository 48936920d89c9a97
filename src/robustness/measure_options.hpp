// The options of the robustness measures, parsed once from the config into typed fields: the ones
// every walk-based measure shares, then each measure's own. Each struct's keys are declared beside its
// from_config (measure_options.cpp); the key groups are listed in src/registered_keys.cpp. Not
// installed; the mean first-passage time's are in mfpt/mfpt_options.hpp.
#pragma once

#include <string>
#include <vector>

#include "stridemap/config/config.hpp"

namespace stridemap::robustness_detail {

// robustness.steps, samples, start, phases, directions.
struct SharedMeasureOptions {
  long steps = 20;             // a walk survives when it completes this many steps
  long samples = 1;            // survival, recovery
  bool start_on_cycle = true;  // robustness.start = cycle (else initial)
  std::vector<double> phases = {0.1, 0.3, 0.5, 0.7, 0.9};  // push_limit, push_map
  std::vector<std::string> directions;  // push_limit; empty when not given (the model's default applies)
  bool directions_given = false;
  static SharedMeasureOptions from_config(const Config& config);
};

// robustness.recovery.tolerance: the distance to the cycle within which a walk counts as back on it.
struct RecoveryOptions {
  double tolerance = 1e-3;
  static RecoveryOptions from_config(const Config& config);
};

// robustness.push_limit.*: doubling from `start` up to `max`, then bisection to rtol.
struct PushLimitOptions {
  double start = 1.0, max = 1000.0, rtol = 0.002;
  static PushLimitOptions from_config(const Config& config);
};

// robustness.push_map.magnitudes.
struct PushMapOptions {
  std::vector<double> magnitudes = {0, 5, 10, 15, 20, 25, 30};
  static PushMapOptions from_config(const Config& config);
};

// robustness.basin.*.
struct BasinOptions {
  std::vector<std::string> axes;  // when not given: the model's first two coordinates
  bool axes_given = false;
  std::vector<double> range = {-0.05, 0.05, -0.2, 0.2};
  long cells = 21;
  static BasinOptions from_config(const Config& config);
};

// robustness.gsn.*.
struct GsnOptions {
  std::string disturbance = "push";  // push or height
  long steps = 40;
  double epsilon = 1e-4, fd_step = 1e-6;
  static GsnOptions from_config(const Config& config);
};

}  // namespace stridemap::robustness_detail
