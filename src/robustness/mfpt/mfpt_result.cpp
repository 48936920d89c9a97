// The mean first-passage time's output edge (Byl & Tedrake 2009): the typed figures as the summary
// and records `stridemap robustness --measure mfpt` writes; field names are the output's contract.
#include "mfpt_result.hpp"

namespace stridemap::robustness_detail {

std::optional<bool> MfptAtRoughness::chain_within_interval() const {
  if (!chain || !monte_carlo || !monte_carlo->estimate) return std::nullopt;
  const double m = chain->markov;
  return m >= monte_carlo->ci_low && (!monte_carlo->ci_high || m <= *monte_carlo->ci_high);
}

namespace {

json chain_json(const SampledChainFigures& f) {
  json rounds = json::array();
  for (const SampledChainRound& r : f.rounds) {
    json j = {{"round", r.round}, {"markov", r.markov}, {"nodes", r.nodes}, {"exit_probability", r.exit_probability}};
    if (r.estimated) {
      j["error_estimate"] = r.error_estimate;
      j["error_indicator_sum"] = r.error_indicator_sum;
    }
    rounds.push_back(j);
  }
  return {{"markov", f.markov},
          {"markov_exit_probability", f.exit_probability},
          {"markov_states", f.states},
          {"markov_fall_transitions", f.fall_transitions},
          {"markov_fall_labels", f.fall_labels},
          {"markov_exit_transitions", f.exit_transitions},
          {"sampled_generations", f.generations},
          {"sampled_rounds", rounds},
          {"sampled_budget_reached", f.budget_reached},
          {"sampled_budget_left_out", f.budget_left_out},
          {"sampled_snap_mean", f.snap_mean},
          {"sampled_snap_max", f.snap_max},
          {"sampled_spacing", f.spacing},
          {"start_walk_probability", f.start_walk_probability}};
}

json monte_carlo_json(const MonteCarloFigures& f) {
  return {{"mc_samples", f.samples},
          {"mc_falls", f.falls},
          {"mc_censored", f.censored},
          {"monte_carlo", f.estimate ? json(*f.estimate) : json()},
          {"ci", {f.ci_low, f.ci_high ? json(*f.ci_high) : json()}},
          {"ci_method", f.ci_method}};
}

}  // namespace

MeasureResult to_measure_result(const MfptResult& result, const json& reference) {
  MeasureResult r;
  r.measure = "mfpt";
  json per = json::array();
  for (const MfptAtRoughness& at : result.per_roughness) {
    json entry = {{"roughness", at.roughness},
                  {"terrain_heights", at.terrain.h},
                  {"terrain_probabilities", at.terrain.p}};
    if (at.chain) entry.update(chain_json(*at.chain));
    if (at.monte_carlo) entry.update(monte_carlo_json(*at.monte_carlo));
    if (const std::optional<bool> within = at.chain_within_interval()) entry["markov_within_ci"] = *within;
    per.push_back(entry);
  }
  for (const auto& [roughness, w] : result.walks)
    r.records.push_back(
        {{"sample", w.sample}, {"steps", w.steps}, {"outcome", w.outcome}, {"fell", w.fell}, {"roughness", roughness}});
  r.csv_columns = {"roughness", "sample", "steps", "outcome", "fell"};
  r.summary["reference"] = reference;
  r.summary["results"] = per;
  r.summary["terrain_nodes"] = result.terrain_nodes;
  r.summary["chain"] = "sampled";
  r.summary["terrain_bins"] = result.split_tails ? "split_tails" : "equal_probability";
  r.summary["confidence"] = result.confidence;
  r.summary["eigen_moduli"] = result.multiplier_moduli;
  r.summary["input_vector"] = result.height_input;
  r.complete = result.complete;
  r.computed = result.computed;
  r.resumed = result.resumed;
  return r;
}

}  // namespace stridemap::robustness_detail
