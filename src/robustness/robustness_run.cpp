// The run of `stridemap robustness` (robustness/robustness_run.hpp).
#include "stridemap/robustness/robustness_run.hpp"

#include "stridemap/robustness/disturbance.hpp"
#include "stridemap/scenario/scenario.hpp"

namespace stridemap {

std::string robustness_mode(const Config& config, bool compare) {
  build_scenario(config);  // model checks first: bad input fails before anything is written
  disturbance_spec(config);
  const AlongSpec along = along_spec(config);
  if (compare && along.active())
    throw ConfigError("--compare: not together with --along (robustness.along.key); run them apart");
  return along.active() ? "along" : compare ? "compare" : "";
}

RobustnessRun run_robustness(const std::string& measure, const std::string& mode, const Config& config,
                             const std::vector<std::pair<std::string, Config>>& configs, const SweepOptions& sweep) {
  RobustnessRun r;
  r.measure = measure;
  r.mode = mode;
  if (mode == "along") {
    r.table = run_along(measure, config, sweep);
  } else if (mode == "compare") {
    r.table = run_compare(measure, configs, sweep);
  } else {
    r.result = run_measure(measure, config, sweep);
  }
  return r;
}

nlohmann::json robustness_json(const RobustnessRun& r, const std::string& config_label) {
  nlohmann::json j;
  j["measure"] = r.measure;
  j["config"] = config_label;
  j["complete"] = r.complete();
  if (r.mode.empty()) {
    j["summary"] = r.result.summary;
    j["records"] = r.result.records;
  } else {
    j[r.mode] = r.table.summary;
    j["columns"] = r.table.columns;
    j["rows"] = r.table.rows;
  }
  return j;
}

}  // namespace stridemap
