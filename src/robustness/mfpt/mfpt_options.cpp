// The robustness.mfpt.* keys, declared beside their one reader (MfptOptions::from_config), in groups
// by the stage that reads them so that the sweeps' fingerprints name exactly those (Byl & Tedrake
// 2009; docs/mfpt.md: the method and its measured errors).
#include "mfpt_options.hpp"

#include "stridemap/robustness/disturbance.hpp"
#include "stridemap/robustness/measures.hpp"
#include "stridemap/scenario/scenario.hpp"

namespace stridemap::robustness_detail {

namespace {

KeyGroup monte_carlo_walk_keys() {
  return {
      integer_key("robustness.mfpt.max_steps", 20000, 1, 1e9, "mfpt: a Monte Carlo walk still walking is censored here"),
      string_key("robustness.mfpt.mc_terrain", "continuous", {"continuous", "nodes"},
                 "mfpt: the Monte Carlo's landing heights: drawn from the terrain distribution, or each draw replaced by "
                 "its bin's terrain node (the chain's own terrain, same streams: separates the chain's discretisation "
                 "from the terrain's)"),
  };
}

KeyGroup terrain_bin_keys() {
  return {
      integer_key("robustness.mfpt.terrain_nodes", 41, 2, 1001,
                  "mfpt: equal-probability bins (represented as robustness.mfpt.node_placement says) that discretise "
                  "the terrain in the Markov chain, before robustness.mfpt.terrain_bins splits the outer ones "
                  "(docs/mfpt.md: the terrain's error against their number)"),
      string_key("robustness.mfpt.terrain_bins", "split_tails", {"equal_probability", "split_tails"},
                 "mfpt: the chain's terrain bins: Q of equal probability, or (normal heights) those with each outer bin "
                 "cut into robustness.mfpt.terrain_tail_bins, each with its probability (represents the tails that "
                 "equal-probability bins cut off at about 2 sd: the paper's controlled gait falls from them)"),
      integer_key("robustness.mfpt.terrain_tail_bins", 4, 2, 100,
                  "mfpt, terrain_bins split_tails: bins each outer equal-probability bin is cut into (equal widths out to "
                  "robustness.mfpt.terrain_tail_sd, then the rest of the tail)"),
      number_key("robustness.mfpt.terrain_tail_sd", "-", 4.0, 0.5, 20,
                 "mfpt, terrain_bins split_tails: the split outer bins reach out to this many standard deviations, the "
                 "last one beyond"),
      string_key("robustness.mfpt.node_placement", "variance_matched", {"variance_matched", "conditional_mean"},
                 "mfpt: heights of the Markov chain's terrain nodes: the bins' conditional means scaled so their "
                 "variance is the terrain's, or the conditional means themselves (they lose the within-bin variance, "
                 "3.6% at 11 nodes)"),
  };
}

KeyGroup sampled_chain_keys() {
  return {
      number_key("robustness.mfpt.radius", "-", 100.0, 0.5, 1e6,
                 "mfpt: end states further from the cycle than this (in standard deviations of the linearised "
                 "stationary spread, each direction's variance floored at 1% of the largest) do not become nodes"),
      number_key("robustness.mfpt.spacing", "-", 0.5, 1e-3, 10,
                 "mfpt: the chain's node spacing, in standard deviations of the next state's linearised spread (a snap "
                 "to a node moves the next state by at most this much)"),
      number_key("robustness.mfpt.spacing_own_weight", "-", 0.1, 0.0, 10,
                 "mfpt: weight of the state's own deviation in the snapping metric, beside the next state's (the "
                 "directions a step forgets at first order still act at second order)"),
      integer_key("robustness.mfpt.max_nodes", 200000, 1, 1e8,
                  "mfpt: the chain's most nodes; end states left further than the spacing from every node end the "
                  "chain's walk (markov_exit_probability)"),
      integer_key("robustness.mfpt.min_nodes", 20000, 0, 1e8,
                  "mfpt: the chain's fewest nodes before refinement: while the exploration gives fewer, the spacing "
                  "shrinks by a factor 0.8 and the end states already stepped are covered at it"),
      integer_key("robustness.mfpt.refine_rounds", 8, 0, 1000,
                  "mfpt: rounds of refinement after the exploration: each adds, as nodes, the end states of the snaps "
                  "that carry the largest first-order share of the chain's error"),
      number_key("robustness.mfpt.refine_fraction", "-", 0.1, 1e-6, 10,
                 "mfpt: nodes each refinement round adds, as a fraction of the nodes it starts with"),
  };
}

}  // namespace

MfptOptions MfptOptions::from_config(const Config& config) {
  MfptOptions o;
  if (config.has("robustness.mfpt.roughness")) o.roughness = config.vector("robustness.mfpt.roughness");
  for (double r : o.roughness)
    if (r <= 0.0)
      throw ConfigError("robustness.mfpt.roughness: every roughness must be positive (or set disturbance.terrain.height_sd)");
  o.monte_carlo.samples = config.integer("robustness.mfpt.samples");
  o.monte_carlo.max_steps = config.integer("robustness.mfpt.max_steps");
  o.monte_carlo.confidence = config.number("robustness.mfpt.confidence");
  o.monte_carlo.on_terrain_nodes = config.string("robustness.mfpt.mc_terrain") == "nodes";
  o.terrain.nodes = static_cast<int>(config.integer("robustness.mfpt.terrain_nodes"));
  o.terrain.split_tails = config.string("robustness.mfpt.terrain_bins") == "split_tails";
  o.terrain.tail_bins = static_cast<int>(config.integer("robustness.mfpt.terrain_tail_bins"));
  o.terrain.tail_sd = config.number("robustness.mfpt.terrain_tail_sd");
  o.terrain.variance_matched = config.string("robustness.mfpt.node_placement") == "variance_matched";
  o.chain.spacing = config.number("robustness.mfpt.spacing");
  o.chain.own_weight = config.number("robustness.mfpt.spacing_own_weight");
  o.chain.radius = config.number("robustness.mfpt.radius");
  o.chain.max_nodes = config.integer("robustness.mfpt.max_nodes");
  o.chain.min_nodes = config.integer("robustness.mfpt.min_nodes");
  o.chain.refine_rounds = static_cast<int>(config.integer("robustness.mfpt.refine_rounds"));
  o.chain.refine_fraction = config.number("robustness.mfpt.refine_fraction");
  return o;
}

std::string MfptOptions::fingerprint(const Config& config, Stage stage) const {
  std::vector<KeyGroup> groups = scenario_key_groups();
  groups.push_back(disturbance_keys());
  if (stage == Stage::kMonteCarlo) {
    groups.push_back(monte_carlo_walk_keys());
    if (monte_carlo.on_terrain_nodes) groups.push_back(terrain_bin_keys());
  } else {
    groups.push_back(terrain_bin_keys());
    groups.push_back(sampled_chain_keys());
  }
  return effective_text(config, groups);
}

}  // namespace stridemap::robustness_detail

namespace stridemap {

KeyGroup mfpt_keys() {
  using namespace robustness_detail;
  KeyGroup keys = {
      vector_key("robustness.mfpt.roughness", "m", "[disturbance.terrain.height_sd]", 0.0, 0.5,
                 "mfpt: terrain height standard deviations to evaluate (first-passage time against roughness)"),
      integer_key("robustness.mfpt.samples", 400, 2, 1e8, "mfpt: Monte Carlo walks per roughness"),
      number_key("robustness.mfpt.confidence", "-", 0.95, 0.5, 0.9999, "mfpt: confidence level of the Monte Carlo interval"),
  };
  for (const KeyGroup& g : {monte_carlo_walk_keys(), terrain_bin_keys(), sampled_chain_keys()})
    keys.insert(keys.end(), g.begin(), g.end());
  return keys;
}

}  // namespace stridemap
