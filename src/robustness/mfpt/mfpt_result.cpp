// The mean first-passage time's output edge (Byl & Tedrake 2009): the typed figures as the summary
// and records `stridemap robustness --measure mfpt` writes; field names are the output's contract.
#include "mfpt_result.hpp"

#include <algorithm>
#include <cmath>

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

HeadlineFigures mfpt_headline(const MeasureResult& r) {
  HeadlineFigures f;
  for (const json& e : r.summary["results"]) {
    const std::string at = "@" + g6(e["roughness"].get<double>());
    f.emplace_back("markov" + at, e.contains("markov") ? e["markov"] : json());
    f.emplace_back("monte_carlo" + at, e.contains("monte_carlo") ? e["monte_carlo"] : json());
    f.emplace_back("ci_low" + at, e.contains("ci") ? e["ci"][0] : json());
    f.emplace_back("ci_high" + at, e.contains("ci") ? e["ci"][1] : json());
  }
  return f;
}

namespace {

// How the sampled chain was built and whether its refinement has settled (warnings say what to raise).
std::string chain_text(const json& e) {
  std::string t = format("  the chain on %ld sampled states (%ld generations; snaps %.3g on average, %.3g at most, in "
                         "standard deviations of the next state)\n",
                         e["markov_states"].get<long>(), e["sampled_generations"].get<long>(),
                         e["sampled_snap_mean"].get<double>(), e["sampled_snap_max"].get<double>());
  if (e.contains("sampled_rounds") && e["sampled_rounds"].size() > 1) {
    const json& rounds = e["sampled_rounds"];
    t += "  the chain over its refinement rounds:";
    for (size_t k = 0; k < rounds.size(); ++k)
      t += format("%s %.4g (%ld nodes)", k == 0 ? "" : ",", rounds[k]["markov"].get<double>(), rounds[k]["nodes"].get<long>());
    const double last = rounds[rounds.size() - 1]["markov"].get<double>();
    const double before = rounds[rounds.size() - 2]["markov"].get<double>();
    const double change = std::abs(last - before) / std::max(std::abs(last), 1e-300);
    t += format("\n  the last round moved the chain by %.2g%%\n", 100.0 * change);
    if (change > 0.01)
      t += "  warning: the chain still moves by more than 1% per refinement round: raise "
           "robustness.mfpt.refine_rounds\n";
  }
  if (e["sampled_budget_reached"].get<bool>())
    t += format("  warning: robustness.mfpt.max_nodes reached (%ld end states left out): raise it, or the spacing\n",
                e["sampled_budget_left_out"].get<long>());
  return t;
}

}  // namespace

std::string mfpt_text(const MeasureResult& r) {
  std::string t;
  for (const json& e : r.summary["results"]) {
    t += format("roughness %.6g: Markov chain %s, Monte Carlo %s", e["roughness"].get<double>(),
                e.contains("markov") ? std::to_string(e["markov"].get<double>()).c_str() : "-",
                e.contains("monte_carlo") && !e["monte_carlo"].is_null()
                    ? std::to_string(e["monte_carlo"].get<double>()).c_str()
                    : "-");
    if (e.contains("ci") && !e["ci"][0].is_null() && !e["ci"][1].is_null())
      t += format(" [%.4g, %.4g]", e["ci"][0].get<double>(), e["ci"][1].get<double>());
    if (e.contains("markov_within_ci")) t += format(" (%s)", e["markov_within_ci"].get<bool>() ? "agree" : "disagree");
    t += " steps\n";
    if (e.contains("markov_states")) t += chain_text(e);
    if (e.contains("markov_exit_probability"))
      t += format("  the chain's walks leave its sampled states (counted as falls) with probability %.3g\n",
                  e["markov_exit_probability"].get<double>());
  }
  return t;
}

}  // namespace stridemap::robustness_detail
