// Stability analysis and its reports (see the header).
#include "stridemap/report/stability_report.hpp"
#include "stridemap/report/column_units.hpp"

#include "stridemap/fixedpoint/limit_cycle.hpp"
#include "stridemap/control/controller.hpp"
#include "stridemap/scenario/models.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

namespace stridemap {

using nlohmann::json;

namespace {

// A converged "cycle" whose step is a vanishing fraction of the leg is not a gait (a passive walker on
// level ground has no energy input and settles to standing still); the verdict alone would call it
// stable. Empty when the cycle is a gait.
std::string degenerate_cycle_warning(const ReturnMap& map, const MapEvaluation& at) {
  const Config& c = map.config();
  const ModelInfo& model = model_info(map.model_type());
  const double leg = model.leg_length(c);
  const double step = at.steps.empty() ? 0.0 : at.length / double(at.steps.size());
  if (!(std::abs(step) < 0.01 * leg)) return "";
  char buf[320];
  std::snprintf(buf, sizeof buf, "degenerate cycle: mean step length %.3g is below 1%% of the leg length %.3g",
                std::abs(step), leg);
  std::string w = buf;
  const double slope = c.number("ground.slope");
  if (!model.has_controller && slope <= 0.0) {
    std::snprintf(buf, sizeof buf, "; a passive walker with ground.slope = %g has no energy input, so this is "
                  "standing still, not a gait (set ground.slope > 0)", slope);
    w += buf;
  } else {
    w += "; not a gait";
  }
  return w;
}

json multiplier_json(const Multiplier& m) {
  return json{{"re", m.value.real()}, {"im", m.value.imag()}, {"abs", m.abs()}, {"angle", m.angle()}};
}

json vector_named(const Eigen::VectorXcd& v, const std::vector<std::string>& names) {
  json j = json::array();
  for (int i = 0; i < v.size(); ++i)
    j.push_back({{"coordinate", names[i]}, {"re", v[i].real()}, {"im", v[i].imag()}});
  return j;
}

json vec(const Eigen::VectorXd& v) {
  json a = json::array();
  for (int i = 0; i < v.size(); ++i) a.push_back(v[i]);
  return a;
}

// Mean mechanical power and peak torque of each control term along one map evaluation.
json control_figures(ReturnMap& map, const Eigen::VectorXd& x, double dt, double period) {
  std::vector<std::string> cols;
  std::vector<std::vector<double>> rows;
  map.trajectory(x, dt, cols, rows);
  auto col = [&](const std::string& name) -> int {
    auto it = std::find(cols.begin(), cols.end(), name);
    return it == cols.end() ? -1 : int(it - cols.begin());
  };
  json out = json::object();
  if (col("tau_dcp1") < 0 || rows.size() < 2) return out;
  const int iqd = col("qd1"), it = col("t");
  for (int channel = 0; channel <= kTorqueChannels; ++channel) {  // the channels, then their sum
    const std::string term = channel < kTorqueChannels ? torque_channel_prefix(channel) : "tau";
    const int c0 = col(term + "1");
    if (c0 < 0) continue;
    double work = 0.0, abs_work = 0.0, peak = 0.0;
    std::array<double, 3> peak_joint{0, 0, 0};
    auto power = [&](const std::vector<double>& r) {
      double p = 0.0;
      for (int i = 0; i < 3; ++i) p += r[c0 + i] * r[iqd + i];
      return p;
    };
    for (size_t k = 0; k < rows.size(); ++k) {
      for (int i = 0; i < 3; ++i) {
        peak_joint[i] = std::max(peak_joint[i], std::abs(rows[k][c0 + i]));
        peak = std::max(peak, std::abs(rows[k][c0 + i]));
      }
      if (k == 0) continue;
      const double h = rows[k][it] - rows[k - 1][it];
      if (h <= 0) continue;  // event rows repeat a time
      work += 0.5 * h * (power(rows[k]) + power(rows[k - 1]));
      abs_work += 0.5 * h * (std::abs(power(rows[k])) + std::abs(power(rows[k - 1])));
    }
    if (peak == 0.0 && channel == kUserTorque) continue;  // listed only when a user's term acts
    out[term] = {{"mean_power", work / period},
                 {"mean_absolute_power", abs_work / period},
                 {"peak_torque", peak},
                 {"peak_torque_per_joint", peak_joint}};
  }
  return out;
}

// "single shooting" or "multiple shooting (4 segments, one per mode)".
std::string solver_description(const FixedPointResult& r) {
  std::string s = r.method + " shooting";
  if (r.method == "multiple")
    s += " (" + std::to_string(r.segments) + " segments, " +
         (r.segmentation == "step" ? std::string("one per step") : std::string("per mode")) +
         (r.note.empty() ? "" : "; " + r.note) + ")";
  return s;
}

// The cycle solved again from `fp` with the integrator's and the solver's tolerances divided by ten;
// each figure's change is the estimate of its error (StabilityAnalysis::accuracy).
AccuracyEstimate tenfold_tightening(ReturnMap& map, const AnalyzeOptions& opt, const FixedPointResult& fp,
                                    const FloquetResult& exact) {
  AccuracyEstimate e;
  e.requested = true;
  const IntegratorOptions keep = map.integrator();
  IntegratorOptions tight = keep;
  tight.rtol = keep.rtol / 10.0;
  tight.atol = keep.atol / 10.0;
  FixedPointOptions fo = opt.fixed_point;
  fo.method = fp.method;
  if (!fp.segmentation.empty()) fo.segments = fp.segmentation;
  fo.tolerance = opt.fixed_point.tolerance / 10.0;
  e.rtol = tight.rtol;
  e.atol = tight.atol;
  e.fixed_point_tolerance = fo.tolerance;
  map.set_integrator(tight);
  const FixedPointResult r = find_fixed_point(map, fp.x, fo);
  // The solver stops at once when the residual is already below its floor; one Newton step at the tight
  // tolerances, x - (J - I)^{-1} (P(x) - x), moves the point to the tight map's fixed point regardless.
  MapEvaluation at;
  Eigen::VectorXd x = r.x;
  if (r.converged) {
    const MapEvaluation ev = map.evaluate(r.x, true);
    if (ev.ok) {
      const Eigen::MatrixXd A = ev.jacobian - Eigen::MatrixXd::Identity(x.size(), x.size());
      x = r.x - A.colPivHouseholderQr().solve(ev.x_next - r.x);
      at = map.evaluate(x, true);
    }
  }
  map.set_integrator(keep);
  if (!r.converged || !at.ok || at.steps.empty() || at.jacobian.rows() != fp.x.size()) {
    e.note = "the tightened solve did not converge: " + (r.converged ? at.detail : r.reason);
    return e;
  }
  const FloquetResult f = floquet_multipliers(at.jacobian, map.structural_zero_count(at));
  if (f.multipliers.size() != exact.multipliers.size()) {
    e.note = "the tightened solve has another number of non-trivial multipliers";
    return e;
  }
  e.fixed_point_change = (x - fp.x).cwiseAbs();
  e.before_impact_change = (at.steps.back().x_minus - fp.at.steps.back().x_minus).cwiseAbs();
  std::vector<bool> used(f.multipliers.size(), false);
  for (const Multiplier& m : exact.multipliers) {  // nearest unused: a conjugate pair stays paired
    size_t best = 0;
    double d = INFINITY;
    for (size_t j = 0; j < f.multipliers.size(); ++j)
      if (!used[j] && std::abs(f.multipliers[j].value - m.value) < d) d = std::abs(f.multipliers[j].value - m.value), best = j;
    used[best] = true;
    e.multiplier_change.push_back(d);
  }
  e.spectral_radius_change = std::abs(f.spectral_radius - exact.spectral_radius);
  e.computed = true;
  return e;
}

json accuracy_json(const AccuracyEstimate& e) {
  json j = {{"computed", e.computed},
            {"method", "change under a tenfold tightening of the integrator rtol and atol and the fixed-point "
                       "tolerance, the cycle solved again"},
            {"integrator_rtol", e.rtol},
            {"integrator_atol", e.atol},
            {"fixed_point_tolerance", e.fixed_point_tolerance}};
  if (!e.computed) {
    j["note"] = e.note;
    return j;
  }
  j["fixed_point_change"] = vec(e.fixed_point_change);
  j["state_before_impact_change"] = vec(e.before_impact_change);
  j["multiplier_change"] = e.multiplier_change;
  j["spectral_radius_change"] = e.spectral_radius_change;
  return j;
}

}  // namespace

StabilityAnalysis analyze_stability(ReturnMap& map, const AnalyzeOptions& opt) {
  StabilityAnalysis a;
  LimitCycleOptions lo;
  lo.fixed_point = opt.fixed_point;
  lo.simulation_iterations = opt.guess_iterations;
  lo.multiple_shooting_fallback = true;
  const LimitCycle cycle = find_limit_cycle(map, {initial_state_guess(map)}, lo);
  a.fixed_point = cycle.fixed_point;
  a.attempts = json::array();
  for (const CycleAttempt& t : cycle.attempts)
    a.attempts.push_back({{"guess", t.guess},
                          {"method", t.method},
                          {"converged", t.converged},
                          {"residual", t.residual},
                          {"iterations", t.iterations},
                          {"reason", t.reason}});
  a.converged = a.fixed_point.converged;
  if (!a.converged) {
    a.verdict = "no limit cycle found";
    a.explanation = a.fixed_point.reason;
    return a;
  }
  const FixedPointResult& fp = a.fixed_point;
  const int z = map.structural_zero_count(fp.at);
  const std::string zx = map.structural_zero_explanation(fp.at);
  a.exact = floquet_multipliers(fp.at.jacobian, z, zx);
  if (opt.accuracy) a.accuracy = tenfold_tightening(map, opt, fp, a.exact);
  if (opt.finite_differences) {
    const IntegratorOptions keep = map.integrator();
    IntegratorOptions tight = keep;
    tight.rtol = std::min(keep.rtol, opt.fd_rtol);
    tight.atol = std::min(keep.atol, opt.fd_rtol);
    map.set_integrator(tight);
    bool ok = false;
    const Eigen::MatrixXd Jfd = finite_difference_jacobian(map, fp.x, opt.fd_step, &ok);
    map.set_integrator(keep);
    if (ok) {
      a.finite = floquet_multipliers(Jfd, z, zx);
      a.has_finite = true;
      a.exact_vs_finite = multiplier_distance(a.exact.multipliers, a.finite.multipliers);
    }
  }
  const bool stable = a.exact.stable;
  a.verdict = stable ? "stable" : "unstable";
  std::ostringstream why;
  why.precision(6);
  why << "spectral radius " << a.exact.spectral_radius << (stable ? " < 1" : " >= 1") << " over the "
      << a.exact.multipliers.size() << " non-trivial multipliers";
  if (!stable) {
    int outside = 0;
    for (const Multiplier& m : a.exact.multipliers) outside += m.abs() >= 1.0;
    why << "; " << outside << " outside the unit circle: the periodic gait exists but small perturbations grow";
  }
  a.explanation = why.str();
  a.warning = degenerate_cycle_warning(map, fp.at);

  // Figures of the gait.
  json g;
  const MapEvaluation& ev = fp.at;
  const int nsteps = static_cast<int>(ev.steps.size());
  g["map_time"] = ev.time;
  g["step_time_mean"] = ev.time / nsteps;
  g["stride_time"] = 2.0 * ev.time / nsteps;
  g["step_length_mean"] = ev.length / nsteps;
  g["walking_speed"] = ev.length / ev.time;
  json steps = json::array();
  int crossings = 0, events = 0;
  for (const StepSummary& s : ev.steps) {
    steps.push_back({{"side", side_name(s.side)},
                     {"duration", s.duration},
                     {"step_length", s.step_length},
                     {"legs_pass_time", s.legs_pass_time},
                     {"hip_lock_time", s.lock_time},
                     {"ef_denominator_crossings", s.ef_denominator_crossings},
                     {"state_before_impact", vec(s.x_minus)},
                     {"state_after_impact", vec(s.x_plus)},
                     {"impulse", vec(s.impulse)},
                     {"kinetic_energy_loss", s.kinetic_energy_loss}});
    crossings += s.ef_denominator_crossings;
    events += s.events;
  }
  g["steps"] = steps;
  g["events_per_map"] = events;
  g["ef_denominator_crossings"] = crossings;
  g["rhs_evaluations_per_map"] = ev.stats.rhs_evals;
  g["control"] = control_figures(map, fp.x, opt.sample_dt, ev.time);
  a.gait = g;
  return a;
}

json report_json(const ReturnMap& map, const StabilityAnalysis& a) {
  json j;
  j["model"] = map.model_type();
  j["map"] = map.kind();
  j["period"] = map.period();
  j["steps_per_map"] = map.steps_per_evaluation();
  j["coordinates"] = map.coordinate_names();
  j["section"] = "just after heel strike; state (q+, qd+) in the new support leg's joint coordinates";
  j["converged"] = a.converged;
  j["verdict"] = a.verdict;
  if (!a.warning.empty()) j["warning"] = a.warning;
  j["explanation"] = a.explanation;
  j["solver"] = {{"method", a.fixed_point.method},
                 {"segments", a.fixed_point.segments},
                 {"segmentation", a.fixed_point.segmentation.empty() ? json(nullptr) : json(a.fixed_point.segmentation)},
                 {"note", a.fixed_point.note},
                 {"residual", a.fixed_point.residual},
                 {"iterations", a.fixed_point.iterations},
                 {"map_evaluations", a.fixed_point.map_evaluations},
                 {"reason", a.fixed_point.reason},
                 {"attempts", a.attempts},
                 {"integrator_rtol", map.integrator().rtol},
                 {"integrator_atol", map.integrator().atol},
                 {"integrator_method", integrator_method_name(map.integrator().method)}};
  if (!a.converged) {
    j["stable"] = false;
    j["fixed_point"] = nullptr;
    j["multipliers"] = json::array();
    j["trivial_multipliers"] = json::array();
    j["spectral_radius"] = nullptr;
    return j;
  }
  j["fixed_point"] = vec(a.fixed_point.x);
  j["state_after_impact"] = vec(a.fixed_point.x);
  j["state_before_impact"] = vec(a.fixed_point.at.steps.back().x_minus);
  j["stable"] = a.exact.stable;
  j["spectral_radius"] = a.exact.spectral_radius;
  json m = json::array(), t = json::array();
  for (const Multiplier& x : a.exact.multipliers) m.push_back(multiplier_json(x));
  for (const Multiplier& x : a.exact.trivial) t.push_back(multiplier_json(x));
  j["multipliers"] = m;
  j["trivial_multipliers"] = t;
  j["trivial_explanation"] = a.exact.trivial_explanation;
  j["trivial_split_ok"] = a.exact.trivial_split_ok;
  if (!a.exact.multipliers.empty())
    j["dominant_eigenvector"] = vector_named(a.exact.multipliers.front().vector, map.coordinate_names());
  if (a.has_finite) {
    json f = json::array();
    for (const Multiplier& x : a.finite.multipliers) f.push_back(multiplier_json(x));
    j["multipliers_finite_differences"] = f;
    j["exact_vs_finite_difference"] = a.exact_vs_finite;
  }
  if (a.accuracy.requested) j["accuracy"] = accuracy_json(a.accuracy);
  j["gait"] = a.gait;
  j["period_time"] = a.gait["map_time"];
  return j;
}

namespace {
// "step time 0.734346 s, stride time 1.468693 s, step length 0.535445 m, speed 0.729146 m/s" (the
// simplest walker's in sqrt(l/g) and l: report/column_units.hpp)
std::string gait_line(const ReturnMap& map, const json& g) {
  ColumnContext units;
  units.scaled = model_info(map.model_type()).dimensionless;
  const std::string t = *column_unit("time", units), l = *column_unit("step_length", units);
  char buf[256];
  std::snprintf(buf, sizeof buf, "step time %.6f %s, stride time %.6f %s, step length %.6f %s, speed %.6f %s/%s",
                g["step_time_mean"].get<double>(), t.c_str(), g["stride_time"].get<double>(), t.c_str(),
                g["step_length_mean"].get<double>(), l.c_str(), g["walking_speed"].get<double>(), l.c_str(),
                t.find('/') == std::string::npos ? t.c_str() : ("(" + t + ")").c_str());
  return buf;
}
}  // namespace

std::string report_markdown(const ReturnMap& map, const StabilityAnalysis& a) {
  const json j = report_json(map, a);
  std::ostringstream o;
  o.precision(8);
  o << "# Stability report: " << map.model_type() << "\n\n";
  o << "Config: `" << map.config().origin() << "`; map: " << map.kind() << " (period " << map.period() << ", "
    << map.steps_per_evaluation() << " step(s) per map); section: " << j["section"].get<std::string>() << ".\n\n";
  o << "**Verdict: " << a.verdict << "** — " << a.explanation << "\n\n";
  if (!a.warning.empty()) o << "**Warning:** " << a.warning << "\n\n";
  o << "Solver: " << solver_description(a.fixed_point) << ", residual " << a.fixed_point.residual << ", "
    << a.fixed_point.iterations << " iterations (" << a.fixed_point.reason << ").\n\n";
  if (!a.converged) return o.str();
  const auto names = map.coordinate_names();
  const AccuracyEstimate& acc = a.accuracy;
  o << "## Fixed point\n\n| coordinate | after impact | before impact |" << (acc.computed ? " change (after / before) |" : "")
    << "\n|---|---|---|" << (acc.computed ? "---|" : "") << "\n";
  const Eigen::VectorXd& xm = a.fixed_point.at.steps.back().x_minus;
  for (size_t i = 0; i < names.size(); ++i) {
    o << "| " << names[i] << " | " << a.fixed_point.x[i] << " | " << xm[i] << " |";
    if (acc.computed) o << " " << acc.fixed_point_change[i] << " / " << acc.before_impact_change[i] << " |";
    o << "\n";
  }
  const json& g = a.gait;
  o << "\n" << gait_line(map, g) << ".\n\n## Floquet multipliers (exact: sensitivities + saltation)\n\n| re | im | abs | angle |"
    << (acc.computed ? " change |" : "") << "\n|---|---|---|---|" << (acc.computed ? "---|" : "") << "\n";
  for (size_t k = 0; k < a.exact.multipliers.size(); ++k) {
    const Multiplier& m = a.exact.multipliers[k];
    o << "| " << m.value.real() << " | " << m.value.imag() << " | " << m.abs() << " | " << m.angle() << " |";
    if (acc.computed) o << " " << acc.multiplier_change[k] << " |";
    o << "\n";
  }
  if (acc.computed)
    o << "\nChanges: the cycle solved again with the integrator's rtol " << acc.rtol << ", atol " << acc.atol
      << " and the fixed-point tolerance " << acc.fixed_point_tolerance << " (each tenfold tighter).\n";
  o << "\nSpectral radius " << a.exact.spectral_radius << ". Trivial (structural) multipliers, reported apart: ";
  for (const Multiplier& m : a.exact.trivial) o << m.abs() << " ";
  o << "(" << a.exact.trivial_explanation << ").\n\n";
  if (a.has_finite) o << "Finite-difference multipliers agree with the exact ones to " << a.exact_vs_finite << ".\n\n";
  if (j.contains("dominant_eigenvector")) {
    o << "Dominant eigenvector: ";
    for (const auto& e : j["dominant_eigenvector"])
      o << e["coordinate"].get<std::string>() << " " << e["re"].get<double>() << (e["im"].get<double>() >= 0 ? "+" : "")
        << e["im"].get<double>() << "i; ";
    o << "\n\n";
  }
  if (g.contains("control") && !g["control"].empty() && g["control"]["tau"]["peak_torque"].get<double>() > 0.0) {
    o << "## Control terms\n\n| term | mean power [W] | mean |power| [W] | peak torque [N m] |\n|---|---|---|---|\n";
    for (const auto& [k, v] : g["control"].items())
      o << "| " << k << " | " << v["mean_power"].get<double>() << " | " << v["mean_absolute_power"].get<double>() << " | "
        << v["peak_torque"].get<double>() << " |\n";
    o << "\n";
  }
  return o.str();
}

std::string report_text(const ReturnMap& map, const StabilityAnalysis& a) {
  std::ostringstream o;
  char buf[256];
  o << "stridemap analyze: " << map.model_type() << ", " << map.kind() << " map (" << map.steps_per_evaluation()
    << " step(s)), config " << map.config().origin() << "\n";
  o << "verdict: " << a.verdict << " -- " << a.explanation << "\n";
  if (!a.warning.empty()) o << "warning: " << a.warning << "\n";
  o << "solver: " << solver_description(a.fixed_point) << ", residual " << a.fixed_point.residual << ", "
    << a.fixed_point.iterations << " iterations; " << a.fixed_point.reason << "\n";
  if (!a.converged) return o.str();
  const auto names = map.coordinate_names();
  const Eigen::VectorXd& xm = a.fixed_point.at.steps.back().x_minus;
  const AccuracyEstimate& acc = a.accuracy;
  o << "fixed point (after impact | before impact" << (acc.computed ? "; change under tenfold tighter tolerances" : "")
    << "):\n";
  for (size_t i = 0; i < names.size(); ++i) {
    ColumnContext units;
    units.scaled = model_info(map.model_type()).dimensionless;
    std::snprintf(buf, sizeof buf, "  %-20s %+.10f | %+.10f", with_unit(names[i], units).c_str(), a.fixed_point.x[i], xm[i]);
    o << buf;
    if (acc.computed) {
      std::snprintf(buf, sizeof buf, "   %.1e | %.1e", acc.fixed_point_change[i], acc.before_impact_change[i]);
      o << buf;
    }
    o << "\n";
  }
  const json& g = a.gait;
  o << gait_line(map, g) << "\n" << "multipliers (exact)              |lambda|     angle" << (acc.computed ? "      change" : "") << "\n";
  for (size_t k = 0; k < a.exact.multipliers.size(); ++k) {
    const Multiplier& m = a.exact.multipliers[k];
    std::snprintf(buf, sizeof buf, "  %+.10f %+.10fi   %.10f  %+.6f", m.value.real(), m.value.imag(), m.abs(),
                  m.angle());
    o << buf;
    if (acc.computed) {
      std::snprintf(buf, sizeof buf, "   %.1e", acc.multiplier_change[k]);
      o << buf;
    }
    o << "\n";
  }
  o << "trivial multipliers (" << a.exact.trivial_explanation << "):";
  for (const Multiplier& m : a.exact.trivial) {
    std::snprintf(buf, sizeof buf, " %.1e", m.abs());
    o << buf;
  }
  o << "\n";
  if (a.has_finite) {
    std::snprintf(buf, sizeof buf, "finite differences agree to %.2e\n", a.exact_vs_finite);
    o << buf;
  }
  if (acc.computed) {
    std::snprintf(buf, sizeof buf,
                  "accuracy: changes above are from the cycle solved again at rtol %.0e, atol %.0e, fixed-point "
                  "tolerance %.0e; the spectral radius moves %.1e\n",
                  acc.rtol, acc.atol, acc.fixed_point_tolerance, acc.spectral_radius_change);
    o << buf;
  } else if (acc.requested) {
    o << "accuracy: not estimated: " << acc.note << "\n";
  }
  if (g.contains("control") && !g["control"].empty() && g["control"]["tau"]["peak_torque"].get<double>() > 0.0) {
    o << "control term   mean power [W]   peak torque [N m]\n";
    for (const auto& [k, v] : g["control"].items()) {
      std::snprintf(buf, sizeof buf, "  %-10s %14.6f %18.6f\n", k.c_str(), v["mean_power"].get<double>(),
                    v["peak_torque"].get<double>());
      o << buf;
    }
  }
  return o.str();
}

}  // namespace stridemap
