// The options of the mean first-passage time (Byl & Tedrake, "Metastable walking machines", IJRR
// 28(8), 2009): the robustness.mfpt.* keys, parsed once into typed fields, and the fingerprints of
// its resumable sweeps, made from exactly the key groups each sweep reads. Not installed.
#pragma once

#include <string>
#include <vector>

#include "stridemap/config/config.hpp"
#include "stridemap/config/keys.hpp"

namespace stridemap::robustness_detail {

// The Monte Carlo: walks from the cycle, each on its own terrain, until a fall or max_steps.
struct MonteCarloOptions {
  long samples = 400;
  long max_steps = 20000;
  double confidence = 0.95;
  bool on_terrain_nodes = false;  // mc_terrain = nodes: each drawn height replaced by its bin's node
};

// The chain's terrain: `nodes` equal-probability bins, the outer ones split (normal heights).
struct TerrainBinOptions {
  int nodes = 41;
  bool split_tails = true;        // terrain_bins = split_tails
  int tail_bins = 4;
  double tail_sd = 4.0;
  bool variance_matched = true;   // node_placement = variance_matched (else conditional_mean)
};

// The Markov chain on sampled true post-impact states (sampled_chain.hpp).
struct SampledChainOptions {
  double spacing = 0.5;
  double own_weight = 0.1;        // spacing_own_weight
  double radius = 100.0;
  long max_nodes = 200000;
  long min_nodes = 20000;
  int refine_rounds = 8;
  double refine_fraction = 0.1;
};

struct MfptOptions {
  std::vector<double> roughness;  // terrain height sds; empty: disturbance.terrain.height_sd
  MonteCarloOptions monte_carlo;
  TerrainBinOptions terrain;
  SampledChainOptions chain;

  // ConfigError for a roughness that is not positive.
  static MfptOptions from_config(const Config& config);

  // What a sweep's results depend on: the walker, the disturbances and the keys of its own stage
  // (the Monte Carlo: its walks, and the terrain bins if it walks on them; the chain: the terrain
  // bins and its own keys). A key no stage reads (samples is in the journal's header, confidence is
  // only in the summary) leaves the journals valid.
  enum class Stage { kMonteCarlo, kChain };
  std::string fingerprint(const Config& config, Stage stage) const;
};

}  // namespace stridemap::robustness_detail
