// Mean first-passage time on random terrain (Byl & Tedrake, "Metastable walking machines", IJRR
// 28(8), 2009): the expected number of steps walked from the limit cycle before a fall, two ways,
// for each roughness (landing heights drawn independently each step):
//   Monte Carlo (monte_carlo.cpp): walks from the cycle, each on its own terrain;
//   Markov chain (sampled_chain.cpp): the one-step map x_{k+1} = P(x_k, h_k) on post-impact states
//     (biped3d: mirrored to the starting side, which needs a symmetric gait), discretised on sampled
//     true states and terrain bins (terrain_bins.cpp).
// docs/mfpt.md has the method's measured errors and what was tried and not kept.
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "../measure_common.hpp"
#include "mfpt_options.hpp"
#include "mfpt_result.hpp"
#include "stridemap/returnmap/return_map.hpp"

namespace stridemap::robustness_detail {

namespace {

// The post-impact states alone are a Markov chain only under landing heights drawn each step.
void check_disturbances(const DisturbanceSpec& spec) {
  if (spec.terrain_slope_sd > 0.0)
    throw ConfigError("disturbance.terrain.slope_sd: mfpt uses landing heights only (the slope offset of a step "
                      "depends on the previous one's, so post-impact states alone are not a Markov chain)");
  if (spec.push.active() || spec.height_change != 0.0 || spec.slope_change != 0.0 || spec.controller_noise())
    throw ConfigError("disturbance.push.magnitude: mfpt takes random terrain only (set the other disturbances to 0)");
  if (spec.terrain_first_step != 0) throw ConfigError("disturbance.terrain.first_step: mfpt needs terrain from step 0");
}

// The one-step map at the cycle, in the starting side's coordinates: dP/dx, dP/dh (central
// differences in the landing height) and the moduli of dP/dx's eigenvalues.
struct CycleLinearisation {
  bool biped = false;
  Eigen::MatrixXd A;
  Eigen::VectorXd bh;
  std::vector<double> multiplier_moduli;  // largest first
};

CycleLinearisation linearise_at_cycle(const Config& config, const GaitReference& ref) {
  auto map = make_return_map(config);
  auto walker = make_walker(config);
  CycleLinearisation lin;
  lin.biped = map->has_support_side();
  auto one_step = [&](const Eigen::VectorXd& x, const StepDisturbance* d, bool& fell) {
    const StepSummary s = walker->step(x, ref.side, d);
    fell = s.outcome != Outcome::kWalking;
    if (fell) return Eigen::VectorXd();
    return lin.biped ? walker->mirror(s.x_plus) : s.x_plus;
  };
  bool fell = false;
  const Eigen::VectorXd x1 = one_step(ref.x, nullptr, fell);
  if (fell || (x1 - ref.x).lpNorm<Eigen::Infinity>() > 1e-6)
    throw ConfigError("robustness.start: the Markov chain needs a gait whose single step maps the cycle onto itself "
                      "(biped3d: a symmetric gait); |P(x*) - x*| = " +
                      std::to_string(fell ? INFINITY : (x1 - ref.x).lpNorm<Eigen::Infinity>()));
  const MapEvaluation seg = map->evaluate_segment(0, ref.x, true);
  lin.A = seg.jacobian;
  if (map->kind() == "stride") lin.A = map->mirror_matrix() * lin.A;
  const double hb = 1e-6;
  StepDisturbance dp, dm;
  dp.ground_height = hb;
  dm.ground_height = -hb;
  lin.bh = (one_step(ref.x, &dp, fell) - one_step(ref.x, &dm, fell)) / (2 * hb);
  const Eigen::EigenSolver<Eigen::MatrixXd> es(lin.A);
  for (int i = 0; i < lin.A.rows(); ++i) lin.multiplier_moduli.push_back(std::abs(es.eigenvalues()[i]));
  std::sort(lin.multiplier_moduli.rbegin(), lin.multiplier_moduli.rend());
  return lin;
}

}  // namespace

MeasureResult run_mfpt(const Config& config, const SweepOptions& base, const GaitReference* given) {
  const Context c = make_context(config, true, given);
  if (!c.ref.on_cycle) throw ConfigError("robustness.start: the first-passage time is taken from the limit cycle (cycle)");
  check_disturbances(c.spec);
  const MfptOptions options = MfptOptions::from_config(config);
  std::vector<double> roughness = options.roughness;
  if (roughness.empty()) roughness = {c.spec.terrain_height_sd};
  if (roughness[0] <= 0.0)
    throw ConfigError("robustness.mfpt.roughness: every roughness must be positive (or set disturbance.terrain.height_sd)");
  const CycleLinearisation lin = linearise_at_cycle(config, c.ref);
  const std::string chain_inputs = options.fingerprint(config, MfptOptions::Stage::kChain);
  const std::string walk_inputs = options.fingerprint(config, MfptOptions::Stage::kMonteCarlo);

  MfptResult result;
  result.terrain_nodes = options.terrain.nodes;
  result.split_tails = options.terrain.split_tails;
  result.confidence = options.monte_carlo.confidence;
  result.multiplier_moduli = lin.multiplier_moduli;
  result.height_input.assign(lin.bh.data(), lin.bh.data() + lin.bh.size());
  for (size_t ir = 0; ir < roughness.size(); ++ir) {
    MfptAtRoughness at;
    at.roughness = roughness[ir];
    at.terrain = make_terrain_bins(at.roughness, c.spec.terrain_uniform, options.terrain);
    char tag[32];
    std::snprintf(tag, sizeof tag, "r%zu", ir);
    SampledChainSetup setup;
    setup.xs = c.ref.x;
    setup.side = c.ref.side;
    setup.biped = lin.biped;
    setup.A = lin.A;
    setup.bh = lin.bh;
    setup.sd = at.roughness;
    setup.terrain = at.terrain;
    setup.tag = tag;
    const SampledChainResult sc = sampled_chain(config, chain_inputs, base, options.chain, setup);
    if (sc.complete) at.chain = sc.figures;
    DisturbanceSpec spec = c.spec;
    spec.terrain_height_sd = at.roughness;
    const MonteCarloRun mc = run_monte_carlo(
        config, c.ref, spec, options.monte_carlo, at.terrain,
        stage_options(base, "mfpt", std::string("mc_") + tag, walk_inputs, json{{"roughness", at.roughness}}));
    if (mc.complete) {
      at.monte_carlo = monte_carlo_figures(mc.walks, options.monte_carlo.confidence);
      for (const MonteCarloWalk& w : mc.walks) result.walks.emplace_back(at.roughness, w);
    }
    result.complete = result.complete && sc.complete && mc.complete;
    result.computed += mc.computed + sc.computed;
    result.resumed += mc.resumed + sc.resumed;
    result.per_roughness.push_back(at);
  }
  return to_measure_result(result, reference_json(c));
}

}  // namespace stridemap::robustness_detail
