// Robustness measures of a walking gait under the disturbances of robustness/disturbance.hpp.
//
//   survival    each of robustness.samples walks (own random streams) from the reference gait under
//               the configured disturbances, robustness.steps steps: steps walked, fall label, and
//               whether and when the state came back to the cycle (robustness.recovery.tolerance).
//   recovery    the same, with the distance to the cycle after every step.
//   push_map    survival over a grid of push magnitudes (robustness.push_map.magnitudes) and phases
//               (robustness.phases), along disturbance.push.direction, at disturbance.push.step.
//   push_limit  per direction (robustness.directions) and phase: the largest push survived for
//               robustness.steps steps, by doubling then bisection. Bracket [survived, fell] with
//               fell - survived <= rtol * fell. Survival need not be monotone in the magnitude: the
//               bracket is a boundary point of the survived set, the first one met from below.
//   gsn         gait sensitivity norm (Hobbelen & Wisse 2007): the 2-norm over the steps k = 0 .. K-1
//               after a unit disturbance of the responses of step time and step length,
//               linearised (exact step Jacobians of the return map, indicator gradients and the
//               disturbance input vector by central differences) and simulated (robustness.gsn.epsilon).
//   basin       a 2D grid of initial-state perturbations of the cycle's post-impact state along two
//               coordinates, each walked robustness.steps steps: outcome and steps survived.
//   mfpt        mean first-passage time (mean steps walked before a fall) on random terrain
//               (landing heights), by a Markov chain on sampled true post-impact states and by Monte
//               Carlo with a confidence interval, for each roughness (src/robustness/mfpt/; docs/mfpt.md:
//               the method and its discretisation errors, measured).
// Every sweep runs on all cores, deterministically, resumably (robustness/sweep.hpp).
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "stridemap/config/config.hpp"
#include "stridemap/robustness/sweep.hpp"
#include "stridemap/robustness/walker.hpp"
#include "stridemap/config/keys.hpp"

namespace stridemap {

// The robustness.* keys of the measures, in `stridemap keys` order: the ones the walk-based measures
// share (steps, samples, start, phases, directions), then each measure's own (declared beside their
// options' from_config in src/robustness/measure_options.cpp; the first-passage time's in mfpt/).
KeyGroup shared_measure_keys();
KeyGroup push_limit_keys();
KeyGroup push_map_keys();
KeyGroup recovery_keys();
KeyGroup basin_keys();
KeyGroup gsn_keys();
KeyGroup mfpt_keys();

struct MeasureResult {
  std::string measure;
  nlohmann::json summary;                  // figures of the measure (and of the reference gait)
  std::vector<nlohmann::json> records;     // one per sample, by index
  std::vector<std::string> csv_columns;    // record fields written to the CSV
  bool complete = true;                    // false when stopped early (SweepOptions::stop_after)
  long computed = 0, resumed = 0;
};

const std::vector<std::string>& measure_names();

// Runs a measure. `sweep.journal`, if set, is a path prefix: each sweep of the measure journals to
// "<prefix>.<stage>.journal". ConfigError for bad input (before anything is computed).
// `reference`: the limit cycle to measure at, found by the caller (robustness/along.hpp continues it
// along a branch); only used with robustness.start = cycle. Null: found from the config's initial state.
MeasureResult run_measure(const std::string& measure, const Config& config, const SweepOptions& sweep,
                          const GaitReference* reference = nullptr);

// CSV of the records (columns as listed; numbers with 17 significant digits; null -> empty).
std::string measure_csv(const MeasureResult& r);

}  // namespace stridemap
