// The result of `stridemap design` (and of the Python module's design) as one JSON document: the
// free parameters solved for (fixedpoint/design.hpp), the designed cycle, the features achieved and,
// when the design converged, the stability report (report/stability_report.hpp) of the designed gait
// computed from a config that sets the parameters and starts on the designed cycle.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "stridemap/config/config.hpp"
#include "stridemap/fixedpoint/design.hpp"

namespace stridemap {

struct DesignReport {
  DesignResult result;
  nlohmann::json json;  // `stridemap design --json`
};

// `guess_by_simulation`: start from the state after 20 map iterations instead of the initial state.
// ConfigError for no free key, an unknown feature or a non-numeric key.
DesignReport design_report(const Config& config, const std::vector<std::string>& free_keys,
                             const std::vector<DesignTarget>& targets, bool guess_by_simulation);

}  // namespace stridemap
