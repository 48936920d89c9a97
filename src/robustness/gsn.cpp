// The gait sensitivity norm (Hobbelen & Wisse, "A disturbance rejection measure for limit cycle
// walkers: the gait sensitivity norm", IEEE T-RO 23(6), 2007): for a unit disturbance e at step k0,
// the responses of the gait indicators g_k = (step time, step length) of the steps k = k0 .. k0+K-1,
//     GSN = sqrt( sum_k || dg_k / de ||^2 ).
// Linearised: the disturbed step gives dg_0/de and the input vector b = dx_1/de (central differences
// of that step with +-h); then dx_{k+1} = A_k dx_k with the exact step Jacobians A_k of the return
// map's segments at the cycle, and dg_k = G_k dx_k with G_k the indicators' gradients (central
// differences of the segments' step time and length). Simulated: walks from the cycle with a
// disturbance epsilon and without, dg_k = (g_k(epsilon) - g_k(0)) / epsilon.
#include <cmath>

#include "measure_common.hpp"
#include "stridemap/returnmap/return_map.hpp"
#include "stridemap/scenario/models.hpp"

namespace stridemap::robustness_detail {

MeasureResult run_gsn(const Config& config, const SweepOptions&, const GaitReference* given) {
  const Context c = make_context(config, true, given);
  if (!c.ref.on_cycle) throw ConfigError("robustness.start: the gait sensitivity norm is taken at the limit cycle (cycle)");
  const GsnOptions o = GsnOptions::from_config(config);
  const std::string& kind = o.disturbance;
  const bool push = kind == "push";
  if (push && !model_info(c.spec.model_type).has_push_model)
    throw ConfigError("robustness.gsn.disturbance: " + c.spec.model_type + " has no push model; use height");
  const long K = o.steps;
  const double eps = o.epsilon, h = o.fd_step;
  const long k0 = push ? c.spec.push.step : c.spec.height_step;

  auto map = make_return_map(config);
  auto walker = make_walker(config);
  const int S = map->steps_per_evaluation(), N = map->dim();
  const bool mirrored_segments = map->kind() == "step" && map->has_support_side();
  std::vector<Eigen::VectorXd> xs(S + 1);
  std::vector<Eigen::MatrixXd> A(S), G(S);
  xs[0] = c.ref.x;
  auto indicators = [&](int j, const Eigen::VectorXd& x) {
    const MapEvaluation ev = map->evaluate_segment(j, x, false);
    if (!ev.ok) throw std::runtime_error("gsn: a finite-difference evaluation fell: " + ev.detail);
    return Eigen::Vector2d(ev.time, ev.length);
  };
  for (int j = 0; j < S; ++j) {
    const MapEvaluation ev = map->evaluate_segment(j, xs[j], true);
    if (!ev.ok) throw std::runtime_error("gsn: the cycle falls: " + ev.detail);
    A[j] = ev.jacobian;
    xs[j + 1] = ev.x_next;
    G[j].resize(2, N);
    for (int i = 0; i < N; ++i) {
      Eigen::VectorXd xp = xs[j], xm = xs[j];
      xp[i] += h;
      xm[i] -= h;
      G[j].col(i) = (indicators(j, xp) - indicators(j, xm)) / (2.0 * h);
    }
  }
  // the disturbed step, in the map's coordinates (segment j0 of the cycle)
  const int j0 = static_cast<int>(k0 % S);
  const int side0 = c.ref.side;
  const int side_j0 = (map->kind() == "stride" && j0 % 2 == 1) ? -side0 : side0;
  auto disturbance = [&](double e) {
    StepDisturbance d;
    if (push) {
      d.push = true;
      d.push_time = c.spec.push.time();
      d.push_impulse = e * c.spec.push.direction;
    } else {
      d.ground_height = e;
    }
    return d;
  };
  auto disturbed_step = [&](double e, Eigen::VectorXd& x_next) {
    const StepDisturbance d = disturbance(e);
    const StepSummary s = walker->step(xs[j0], side_j0, &d);
    if (s.outcome != Outcome::kWalking) throw std::runtime_error("gsn: the disturbed step fell: " + s.detail);
    x_next = mirrored_segments ? walker->mirror(s.x_plus) : s.x_plus;
    return Eigen::Vector2d(s.duration, s.step_length);
  };
  Eigen::VectorXd xp, xm;
  const Eigen::Vector2d gp = disturbed_step(h, xp), gm = disturbed_step(-h, xm);
  const Eigen::VectorXd b = (xp - xm) / (2.0 * h);
  std::vector<Eigen::Vector2d> lin(static_cast<size_t>(K));
  lin[0] = (gp - gm) / (2.0 * h);
  Eigen::VectorXd dx = b;
  for (long k = 1; k < K; ++k) {
    const int j = static_cast<int>((j0 + k) % S);
    lin[k] = G[j] * dx;
    dx = A[j] * dx;
  }
  // simulation: from the cycle, k0 + K steps with and without the disturbance at step k0
  auto walk_indicators = [&](double e) {
    std::vector<Eigen::Vector2d> g;
    const StepDisturbance d = disturbance(e);
    const WalkOutcome w = walker->walk(
        c.ref.x, side0, k0 + K, [&](long k) { return (k == k0 && e != 0.0) ? &d : nullptr; },
        [&](long k, const StepSummary& s) {
          if (k >= k0 && s.outcome == Outcome::kWalking) g.emplace_back(s.duration, s.step_length);
          return true;
        });
    if (w.outcome != Outcome::kWalking) throw std::runtime_error("gsn: the simulated walk fell: " + w.detail);
    return g;
  };
  const std::vector<Eigen::Vector2d> g0 = walk_indicators(0.0), ge = walk_indicators(eps);
  double sum_lin = 0.0, sum_sim = 0.0, sum_lin_t = 0.0, sum_lin_l = 0.0;
  MeasureResult r;
  r.measure = "gsn";
  for (long k = 0; k < K; ++k) {
    const Eigen::Vector2d sim = (ge[k] - g0[k]) / eps;
    sum_lin += lin[k].squaredNorm();
    sum_lin_t += lin[k][0] * lin[k][0];
    sum_lin_l += lin[k][1] * lin[k][1];
    sum_sim += sim.squaredNorm();
    r.records.push_back({{"step", k0 + k},
                         {"dtime_linear", lin[k][0]},
                         {"dlength_linear", lin[k][1]},
                         {"dtime_simulated", sim[0]},
                         {"dlength_simulated", sim[1]}});
  }
  r.csv_columns = {"step", "dtime_linear", "dlength_linear", "dtime_simulated", "dlength_simulated"};
  const double gl = std::sqrt(sum_lin), gs = std::sqrt(sum_sim);
  r.summary["reference"] = reference_json(c);
  r.summary["disturbance"] = kind;
  r.summary["units"] = push ? "s and m per N s of push"
                             : (model_info(c.spec.model_type).dimensionless ? "sqrt(l/g) and l per l of landing height"
                                                                       : "s and m per m of landing height");
  if (push) {
    r.summary["push_time"] = c.spec.push.time();
    r.summary["direction"] = {c.spec.push.direction[0], c.spec.push.direction[1], c.spec.push.direction[2]};
  }
  r.summary["disturbed_step"] = k0;
  r.summary["steps"] = K;
  r.summary["gsn_linear"] = gl;
  r.summary["gsn_simulated"] = gs;
  r.summary["relative_difference"] = std::abs(gl - gs) / std::max(gl, 1e-300);
  r.summary["gsn_linear_step_time"] = std::sqrt(sum_lin_t);
  r.summary["gsn_linear_step_length"] = std::sqrt(sum_lin_l);
  r.summary["epsilon"] = eps;
  r.summary["fd_step"] = h;
  r.summary["input_vector"] = std::vector<double>(b.data(), b.data() + b.size());
  // tail left out of the sum: the response decays like the spectral radius^k
  r.summary["last_step_response"] = lin[K - 1].norm();
  return r;
}

HeadlineFigures gsn_headline(const MeasureResult& r) {
  const json& s = r.summary;
  return {{"gsn_linear", s["gsn_linear"]},
          {"gsn_simulated", s["gsn_simulated"]},
          {"gsn_relative_difference", s["relative_difference"]}};
}

std::string gsn_text(const MeasureResult& r) {
  const json& s = r.summary;
  return format("gait sensitivity norm (%s, %s): linearised %.6g, simulated %.6g (relative difference %.2e)\n",
                s["disturbance"].get<std::string>().c_str(), s["units"].get<std::string>().c_str(),
                s["gsn_linear"].get<double>(), s["gsn_simulated"].get<double>(), s["relative_difference"].get<double>());
}

}  // namespace stridemap::robustness_detail
