// The key groups of every layer, in the order `stridemap keys` and docs/config.md list them. A layer
// that reads new keys declares them beside its reader and is named here once.
#include "stridemap/config/keys.hpp"
#include "stridemap/returnmap/compute_budget.hpp"
#include "stridemap/robustness/along.hpp"
#include "stridemap/robustness/disturbance.hpp"
#include "stridemap/robustness/measures.hpp"
#include "stridemap/scenario/control_options.hpp"
#include "stridemap/scenario/integrator_options.hpp"
#include "stridemap/scenario/model_options.hpp"
#include "stridemap/scenario/scenario.hpp"

namespace stridemap {

std::vector<KeyGroup> all_key_groups() {
  return {model_keys(),      control_keys(),   scenario_keys(), integrator_keys(), disturbance_keys(),
          shared_measure_keys(), push_limit_keys(), push_map_keys(), recovery_keys(), basin_keys(),
          gsn_keys(),        mfpt_keys(),      along_keys(),    budget_keys()};
}

}  // namespace stridemap
