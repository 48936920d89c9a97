// The mean first-passage time by Monte Carlo (Byl & Tedrake, IJRR 28(8), 2009): each walk on its own
// random stream (robustness/disturbance.hpp), so the chain and the Monte Carlo on its terrain nodes
// can walk the same terrain as the Monte Carlo on the true one.
#include "monte_carlo.hpp"

#include <algorithm>
#include <cmath>
#include <memory>

namespace stridemap::robustness_detail {

MonteCarloRun run_monte_carlo(const Config& config, const GaitReference& ref, const DisturbanceSpec& spec,
                              const MonteCarloOptions& options, const TerrainBins& bins, const SweepOptions& stage) {
  const Eigen::VectorXd x0 = ref.x;
  const int side = ref.side;
  const long steps_cap = options.max_steps;
  const bool on_nodes = options.on_terrain_nodes;
  const double sd = spec.terrain_height_sd;
  const SweepResult sw = run_sweep(
      options.samples,
      [config, x0, side, spec, steps_cap, on_nodes, sd, hq = bins.h, edges = bins.edges]() -> SampleTask {
        std::shared_ptr<DisturbedWalker> w(make_walker(config).release());
        return [w, x0, side, spec, steps_cap, on_nodes, sd, hq, edges](long i) {
          SampleDisturbances sdist(spec, static_cast<std::uint64_t>(i));
          StepDisturbance on_node;
          auto disturbance = [&](long k) {
            const StepDisturbance& d = sdist.step(k);
            if (!on_nodes) return &d;
            on_node = d;
            // the bin whose edges (standard units) hold the drawn height
            const long bin = std::clamp(
                long(std::upper_bound(edges.begin(), edges.end(), d.ground_height / sd) - edges.begin()) - 1, 0L,
                long(hq.size()) - 1);
            on_node.ground_height = hq[static_cast<size_t>(bin)];
            return static_cast<const StepDisturbance*>(&on_node);
          };
          const WalkOutcome o = w->walk(x0, side, steps_cap, disturbance);
          return json{{"sample", i}, {"steps", o.steps_completed}, {"outcome", outcome_name(o.outcome)},
                      {"fell", o.outcome != Outcome::kWalking}};
        };
      },
      stage);
  MonteCarloRun run;
  run.complete = sw.complete;
  run.computed = sw.computed;
  run.resumed = sw.resumed;
  if (!sw.complete) return run;
  for (const json& rec : sw.records)
    run.walks.push_back({rec["sample"].get<long>(), rec["steps"].get<long>(), rec["outcome"].get<std::string>(),
                         rec["fell"].get<bool>()});
  return run;
}

namespace {

// Wilson-Hilferty quantile of a chi-square with k degrees of freedom.
double chi2_quantile(double p, double k) {
  const double z = normal_quantile(p), a = 2.0 / (9.0 * k);
  const double t = 1.0 - a + z * std::sqrt(a);
  return k * t * t * t;
}

}  // namespace

MonteCarloFigures monte_carlo_figures(const std::vector<MonteCarloWalk>& walks, double confidence) {
  MonteCarloFigures f;
  long C = 0;
  double sum = 0.0, sum2 = 0.0;
  for (const MonteCarloWalk& w : walks) {
    f.falls += w.fell;
    C += w.steps;
    sum += double(w.steps);
    sum2 += double(w.steps) * double(w.steps);
  }
  f.samples = long(walks.size());
  f.censored = f.samples - f.falls;
  const double n = double(f.samples), mean = sum / n;
  const double z = normal_quantile(0.5 + 0.5 * confidence);
  if (f.falls == f.samples) {
    const double sdev = std::sqrt(std::max(0.0, (sum2 - n * mean * mean) / (n - 1)));
    f.estimate = mean;
    f.ci_low = mean - z * sdev / std::sqrt(n);
    f.ci_high = mean + z * sdev / std::sqrt(n);
    f.ci_method = "normal approximation of the mean";
  } else if (f.falls > 0) {
    const double a = 1.0 - confidence, F = double(f.falls);
    const double Flo = 0.5 * chi2_quantile(a / 2, 2.0 * F), Fhi = 0.5 * chi2_quantile(1 - a / 2, 2.0 * F + 2);
    f.estimate = double(C) / F;
    f.ci_low = double(C) / Fhi;
    f.ci_high = double(C) / Flo;
    f.ci_method = "geometric MLE with censoring, Poisson bounds on the number of falls";
  } else {
    f.ci_low = double(C);
    f.ci_method = "no falls: only a lower bound";
  }
  return f;
}

}  // namespace stridemap::robustness_detail
