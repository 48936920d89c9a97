// The mean first-passage time's figures, typed (Byl & Tedrake 2009), and their one conversion to the
// measure's JSON summary and CSV records. Not installed.
#pragma once

#include <optional>
#include <utility>
#include <vector>

#include "monte_carlo.hpp"
#include "sampled_chain.hpp"
#include "terrain_bins.hpp"

namespace stridemap::robustness_detail {

struct MfptAtRoughness {
  double roughness = 0.0;
  TerrainBins terrain;
  std::optional<SampledChainFigures> chain;        // none: its sweeps stopped before their end
  std::optional<MonteCarloFigures> monte_carlo;    // likewise
  // the chain's figure inside the Monte Carlo's interval (none: either is missing, or no walk fell)
  std::optional<bool> chain_within_interval() const;
};

struct MfptResult {
  std::vector<MfptAtRoughness> per_roughness;
  std::vector<std::pair<double, MonteCarloWalk>> walks;  // (roughness, walk), the CSV records
  int terrain_nodes = 0;                                 // before the tails are split
  bool split_tails = false;
  double confidence = 0.0;
  std::vector<double> multiplier_moduli;  // of the one-step map at the cycle, largest first
  std::vector<double> height_input;       // dP/dh at the cycle
  bool complete = true;
  long computed = 0, resumed = 0;
};

// `reference`: reference_json of the cycle the walks start from.
MeasureResult to_measure_result(const MfptResult& result, const json& reference);

}  // namespace stridemap::robustness_detail
