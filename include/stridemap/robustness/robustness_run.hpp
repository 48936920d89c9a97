// The run of `stridemap robustness` (and of the Python module's robustness): one measure
// (robustness/measure.hpp) at the config's gait, along a branch of it (robustness.along.*,
// robustness/along.hpp) or side by side on several configs, and its JSON document. Files, MPI and
// progress are the caller's (SweepOptions).
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "stridemap/config/config.hpp"
#include "stridemap/robustness/along.hpp"
#include "stridemap/robustness/measures.hpp"

namespace stridemap {

struct RobustnessRun {
  std::string measure;
  std::string mode;     // "" (the measure alone), "along" or "compare"
  MeasureResult result;  // mode ""
  MeasureTable table;    // along, compare
  bool complete() const { return mode.empty() ? result.complete : table.complete; }
};

// The input checks made before anything is computed (ConfigError naming the key): the model, the
// disturbance section, robustness.along.*, and compare with along refused. Returns the mode.
std::string robustness_mode(const Config& config, bool compare);
// configs (compare): (name, config) pairs, the first one the config itself, giving the disturbances.
RobustnessRun run_robustness(const std::string& measure, const std::string& mode, const Config& config,
                             const std::vector<std::pair<std::string, Config>>& configs, const SweepOptions& sweep);
// `stridemap robustness --json` (and MEASURE.json): measure, config, complete, then summary and
// records, or the table (along / compare, columns, rows).
nlohmann::json robustness_json(const RobustnessRun& run, const std::string& config_label);

}  // namespace stridemap
