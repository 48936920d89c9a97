// The mean first-passage time's Markov chain on sampled true post-impact states (Byl & Tedrake 2009;
// cell mapping on the reachable states in the spirit of Saglam & Byl, RSS 2014). Not installed.
#pragma once

#include <Eigen/Dense>
#include <map>
#include <string>
#include <vector>

#include "../measure_common.hpp"
#include "mfpt_options.hpp"
#include "terrain_bins.hpp"

namespace stridemap::robustness_detail {

// The walker at its cycle, linearised, and the terrain the chain steps on.
struct SampledChainSetup {
  Eigen::VectorXd xs;          // the cycle's post-impact state (the start, node 0)
  int side = 1;
  bool biped = false;          // mirror the end state to the starting side
  Eigen::MatrixXd A;           // dP/dx at the cycle
  Eigen::VectorXd bh;          // dP/dh at the cycle (landing height)
  double sd = 0.0;             // terrain height standard deviation
  TerrainBins terrain;
  std::string tag;             // the roughness's tag in the journals' names
};

// One solve of the chain: after the exploration (round 0) and after each refinement round.
struct SampledChainRound {
  int round = 0;
  double markov = 0.0;
  long nodes = 0;
  double exit_probability = 0.0;
  bool estimated = false;      // the last round has no error estimate (nothing is refined after it)
  double error_estimate = 0.0, error_indicator_sum = 0.0;
};

struct SampledChainFigures {
  double markov = 0.0;                 // expected steps from the cycle
  double exit_probability = 0.0;       // a walk ends by leaving the sampled states
  double start_walk_probability = 0.0;
  long states = 0, fall_transitions = 0, exit_transitions = 0, generations = 0;
  std::map<std::string, long> fall_labels;
  std::vector<SampledChainRound> rounds;
  bool budget_reached = false;
  long budget_left_out = 0;
  double snap_mean = 0.0, snap_max = 0.0, spacing = 0.0;
};

struct SampledChainResult {
  bool complete = false;       // false: a sweep stopped before its end (stop_after, other ranks)
  long computed = 0, resumed = 0;
  SampledChainFigures figures;
};

// `fingerprint`: what the chain's sweeps depend on (MfptOptions::fingerprint, Stage::kChain).
SampledChainResult sampled_chain(const Config& config, const std::string& fingerprint, const SweepOptions& base,
                                 const SampledChainOptions& options, const SampledChainSetup& setup);

}  // namespace stridemap::robustness_detail
