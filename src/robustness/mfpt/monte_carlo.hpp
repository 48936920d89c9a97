// The mean first-passage time by Monte Carlo (Byl & Tedrake 2009): walks from the limit cycle, each
// on its own random terrain, until a fall or the step cap, and the estimate with its interval.
// Not installed.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "../measure_common.hpp"
#include "mfpt_options.hpp"
#include "terrain_bins.hpp"

namespace stridemap::robustness_detail {

struct MonteCarloWalk {
  long sample = 0, steps = 0;
  std::string outcome;
  bool fell = false;
};

struct MonteCarloRun {
  bool complete = false;
  long computed = 0, resumed = 0;
  std::vector<MonteCarloWalk> walks;  // by sample (empty unless complete)
};

// The walks at terrain `spec` (its height sd the roughness); with options.on_terrain_nodes each
// drawn height is replaced by the node of the bin that holds it (same streams).
MonteCarloRun run_monte_carlo(const Config& config, const GaitReference& ref, const DisturbanceSpec& spec,
                              const MonteCarloOptions& options, const TerrainBins& bins, const SweepOptions& stage);

struct MonteCarloFigures {
  long samples = 0, falls = 0, censored = 0;
  std::optional<double> estimate;  // none: no walk fell
  double ci_low = 0.0;
  std::optional<double> ci_high;   // none: no walk fell (only a lower bound)
  std::string ci_method;
};

// Without censored walks: the mean of the steps walked, interval mean +- z s / sqrt(n). With some:
// the geometric maximum-likelihood estimate C / F (C steps walked in all, F falls), the interval from
// Wilson-Hilferty bounds on F (exact enough for F >= 5).
MonteCarloFigures monte_carlo_figures(const std::vector<MonteCarloWalk>& walks, double confidence);

}  // namespace stridemap::robustness_detail
