// A robustness measure along a branch of limit cycles, and several walkers side by side on the same
// disturbances.
//
// Along (robustness.along.key, .from, .to, .count; `stridemap robustness --along KEY=FROM:TO:COUNT`):
// the measure at count equally spaced values p_0 = from ... p_{count-1} = to of one numeric key (a
// slope, a controller gain), each at the limit cycle of that value:
//   p_0        the cycle is found exactly as the plain measure finds it (find_fixed_point from
//              initial.q, initial.qd), so the first value's result equals `stridemap robustness` with
//              KEY = p_0 bit for bit;
//   p_{i+1}    the cycle of p_i is followed by pseudo-arclength continuation (continuation.hpp) to the
//              target p_{i+1}, which PALC hits exactly (corrected at fixed p). Continuation rather than
//              a fixed-point solve warm-started from the previous value: its predictor follows the
//              branch's tangent, its step adapts where the branch bends, the bifurcations between two
//              values are located (and reported), and a fold between two values shows as the branch
//              turning back, instead of a solve that silently lands on another gait or fails.
//   lost       a branch that turns back (fold), reaches a fall boundary or whose corrector fails ends;
//              the value is then tried from the config's initial state (as p_0 is; the row says
//              "restarted"), and where that finds no cycle either the row is a labelled `no_cycle`
//              record. A measure that cannot be taken there (the reference gait falls, a simulated
//              walk of the gait sensitivity norm falls) is a labelled `measure_failed` record.
// robustness.start = initial: the measure walks from the config's initial state at every value; the
// cycle is still continued and its spectral radius recorded.
// Rows: the value, status, how the cycle was found, its spectral radius, stability, step time, fixed-
// point residual, and the measure's headline figures (headline_figures). Each value's measure journals
// to "<journal>.along<i>": a killed run resumes value by value (the continuation is recomputed: it
// depends only on the command). Deterministic for any thread count (the continuation is serial, the
// measures are).
//
// Side by side (`stridemap robustness A --compare B [--compare C]`): the same measure on several
// configs with the same disturbances: every disturbance.* and robustness.* key of the first config
// (file and --set) replaces the others' (keys the first leaves at their default are reset to it),
// except robustness.start, which stays each config's own: a passive walker without a stable cycle can
// be measured from its initial state (robustness.start = initial) beside a controlled one on its cycle;
// the row says which reference each had. Each config's measure journals to "<journal>.compare<j>".
#pragma once

#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "stridemap/config/config.hpp"
#include "stridemap/robustness/measures.hpp"
#include "stridemap/config/keys.hpp"

namespace stridemap {

// The robustness.along.* keys.
KeyGroup along_keys();

struct AlongSpec {
  std::string key;
  double from = 0.0, to = 0.0;
  long count = 1;
  bool active() const { return !key.empty(); }
  double value(long i) const;  // from + (to - from) i / (count - 1); exactly `to` at the end
};

// Reads and checks robustness.along.* (ConfigError naming the key: not a continuable number key,
// from or to missing or outside the key's bounds, from = to with count > 1).
AlongSpec along_spec(const Config& config);

// A table of measure results: one row per parameter value (along) or per config (side by side).
struct MeasureTable {
  std::string measure;
  std::vector<nlohmann::json> rows;    // headline figures and labels; "summary", "records": the measure's
  std::vector<std::string> columns;    // row fields written to the CSV
  std::vector<std::string> record_columns;  // the measure's own CSV columns
  nlohmann::json summary;
  bool complete = true;
  long computed = 0, resumed = 0;
};

MeasureTable run_along(const std::string& measure, const Config& config, const SweepOptions& sweep);

// `configs`: (name, config) pairs, the first one giving the disturbances.
MeasureTable run_compare(const std::string& measure, const std::vector<std::pair<std::string, Config>>& configs,
                         const SweepOptions& sweep);

// `target` with every disturbance.* and robustness.* key of `source` except robustness.start.
Config with_sections_of(const Config& target, const Config& source);

// The figures that summarise a measure's result, in a fixed order (name, number or null): its
// Measure::headline (robustness/measure.hpp).
std::vector<std::pair<std::string, nlohmann::json>> headline_figures(const MeasureResult& r);

// CSV of the rows (measure_csv's format).
std::string table_csv(const MeasureTable& t);
// Side by side: every config's records, a first column naming the config.
std::string compare_records_csv(const MeasureTable& t);

}  // namespace stridemap
