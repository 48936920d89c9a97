// Branch data: test functions, names, JSON (exact round trip) and the summary (see the header).
#include "stridemap/continuation/branch.hpp"

#include "stridemap/config/config.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace stridemap {

using nlohmann::json;

TestFunctions test_functions(const FloquetResult& f) {
  std::complex<double> fold = 1.0, pd = 1.0, ns = 1.0;
  const auto& m = f.multipliers;
  for (size_t i = 0; i < m.size(); ++i) {
    fold *= m[i].value - 1.0;
    pd *= m[i].value + 1.0;
    for (size_t j = i + 1; j < m.size(); ++j) ns *= m[i].value * m[j].value - 1.0;
  }
  // complex multipliers come in conjugate pairs, so the products are real up to rounding
  return TestFunctions{fold.real(), pd.real(), ns.real()};
}

const char* bifurcation_name(BifurcationType t) {
  switch (t) {
    case BifurcationType::kFold: return "fold";
    case BifurcationType::kBranchPoint: return "branch_point";
    case BifurcationType::kPeriodDoubling: return "period_doubling";
    case BifurcationType::kNeimarkSacker: return "neimark_sacker";
    case BifurcationType::kEventSequenceChanged: return "event_sequence_changed";
  }
  return "unknown";
}

const char* branch_end_name(BranchEnd e) {
  switch (e) {
    case BranchEnd::kRunning: return "running";
    case BranchEnd::kReachedTarget: return "reached_target";
    case BranchEnd::kMaxPoints: return "max_points";
    case BranchEnd::kFallBoundary: return "fall_boundary";
    case BranchEnd::kSolverFailed: return "solver_failed";
    case BranchEnd::kParameterBound: return "parameter_bound";
    case BranchEnd::kInterrupted: return "interrupted";
    case BranchEnd::kClosedLoop: return "closed_loop";
    case BranchEnd::kBudgetExhausted: return "budget_exhausted";
  }
  return "unknown";
}

namespace {

// NaN and infinities are not JSON numbers: written as null, read back as NaN.
json num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }
double num(const json& j) { return j.is_null() ? std::numeric_limits<double>::quiet_NaN() : j.get<double>(); }

json vec(const Eigen::VectorXd& v) {
  json a = json::array();
  for (int i = 0; i < v.size(); ++i) a.push_back(num(v[i]));
  return a;
}
Eigen::VectorXd vec(const json& j) {
  Eigen::VectorXd v(j.size());
  for (size_t i = 0; i < j.size(); ++i) v[i] = num(j[i]);
  return v;
}

Multiplier multiplier_from_json(const json& j) {
  Multiplier m;
  m.value = {num(j.at("re")), num(j.at("im"))};
  const Eigen::VectorXd re = vec(j.at("vector_re")), im = vec(j.at("vector_im"));
  m.vector.resize(re.size());
  for (int i = 0; i < re.size(); ++i) m.vector[i] = {re[i], im[i]};
  return m;
}

json floquet_to_json(const FloquetResult& f) {
  json j;
  j["multipliers"] = json::array();
  for (const Multiplier& m : f.multipliers) j["multipliers"].push_back(multiplier_to_json(m));
  j["trivial"] = json::array();
  for (const Multiplier& m : f.trivial) j["trivial"].push_back(multiplier_to_json(m));
  j["expected_trivial"] = f.expected_trivial;
  j["trivial_split_ok"] = f.trivial_split_ok;
  j["trivial_explanation"] = f.trivial_explanation;
  j["spectral_radius"] = num(f.spectral_radius);
  j["stable"] = f.stable;
  return j;
}

FloquetResult floquet_from_json(const json& j) {
  FloquetResult f;
  for (const json& m : j.at("multipliers")) f.multipliers.push_back(multiplier_from_json(m));
  for (const json& m : j.at("trivial")) f.trivial.push_back(multiplier_from_json(m));
  f.expected_trivial = j.at("expected_trivial").get<int>();
  f.trivial_split_ok = j.at("trivial_split_ok").get<bool>();
  f.trivial_explanation = j.at("trivial_explanation").get<std::string>();
  f.spectral_radius = num(j.at("spectral_radius"));
  f.stable = j.at("stable").get<bool>();
  return f;
}

json point_to_json(const BranchPoint& p) {
  json j;
  j["p"] = num(p.p);
  j["x"] = vec(p.x);
  j["tangent"] = vec(p.tangent);
  j["ds_next"] = num(p.ds_next);
  j["newton_iterations"] = p.newton_iterations;
  j["floquet"] = floquet_to_json(p.floquet);
  j["tests"] = {{"fold", num(p.tests.fold)},
                {"period_doubling", num(p.tests.period_doubling)},
                {"neimark_sacker", num(p.tests.neimark_sacker)}};
  j["period"] = num(p.period);
  j["step_length"] = num(p.step_length);
  j["step_lengths"] = p.step_lengths;
  j["events"] = p.events;
  j["label"] = p.label;
  j["dF_dp"] = vec(p.parameter_derivative);
  return j;
}

BranchPoint point_from_json(const json& j) {
  BranchPoint p;
  p.p = num(j.at("p"));
  p.x = vec(j.at("x"));
  p.tangent = vec(j.at("tangent"));
  p.ds_next = num(j.at("ds_next"));
  p.newton_iterations = j.at("newton_iterations").get<int>();
  p.floquet = floquet_from_json(j.at("floquet"));
  const json& t = j.at("tests");
  p.tests = {num(t.at("fold")), num(t.at("period_doubling")), num(t.at("neimark_sacker"))};
  p.period = num(j.at("period"));
  p.step_length = num(j.at("step_length"));
  if (j.contains("step_lengths")) p.step_lengths = j.at("step_lengths").get<std::vector<double>>();  // older journals: none
  p.events = j.at("events").get<std::string>();
  p.label = j.at("label").get<std::string>();
  if (j.contains("dF_dp")) p.parameter_derivative = vec(j.at("dF_dp"));  // older journals: none
  return p;
}

BifurcationType bifurcation_type(const std::string& s) {
  for (BifurcationType t : {BifurcationType::kFold, BifurcationType::kBranchPoint, BifurcationType::kPeriodDoubling,
                            BifurcationType::kNeimarkSacker, BifurcationType::kEventSequenceChanged})
    if (s == bifurcation_name(t)) return t;
  throw std::runtime_error("unknown bifurcation type '" + s + "'");
}

BranchEnd branch_end(const std::string& s) {
  for (BranchEnd e : {BranchEnd::kRunning, BranchEnd::kReachedTarget, BranchEnd::kMaxPoints, BranchEnd::kFallBoundary,
                      BranchEnd::kSolverFailed, BranchEnd::kParameterBound, BranchEnd::kInterrupted, BranchEnd::kClosedLoop, BranchEnd::kBudgetExhausted})
    if (s == branch_end_name(e)) return e;
  throw std::runtime_error("unknown branch end '" + s + "'");
}


}  // namespace

Bifurcation bifurcation_from_json(const json& j) {
  Bifurcation b;
  b.type = bifurcation_type(j.at("type").get<std::string>());
  b.after_point = j.at("after_point").get<int>();
  b.p = num(j.at("p"));
  b.x = vec(j.at("x"));
  if (j.contains("step_length")) b.step_length = num(j.at("step_length"));  // older journals: none
  if (j.contains("step_lengths")) b.step_lengths = j.at("step_lengths").get<std::vector<double>>();
  b.floquet = floquet_from_json(j.at("floquet"));
  if (j.contains("floquet_after")) b.floquet_after = floquet_from_json(j.at("floquet_after"));
  b.critical = multiplier_from_json(j.at("critical"));
  b.accuracy = num(j.at("accuracy"));
  b.corrections = j.at("corrections").get<int>();
  b.located = j.at("located").get<bool>();
  b.detail = j.at("detail").get<std::string>();
  if (j.contains("normal_form")) b.normal_form = normal_form_from_json(j.at("normal_form"));
  return b;
}

json multiplier_to_json(const Multiplier& m) {
  Eigen::VectorXd re(m.vector.size()), im(m.vector.size());
  for (int i = 0; i < m.vector.size(); ++i) {
    re[i] = m.vector[i].real();
    im[i] = m.vector[i].imag();
  }
  return {{"re", num(m.value.real())}, {"im", num(m.value.imag())}, {"abs", num(m.abs())},
          {"vector_re", vec(re)},      {"vector_im", vec(im)}};
}

json bifurcation_to_json(const Bifurcation& b) {
  json j;
  j["type"] = bifurcation_name(b.type);
  j["after_point"] = b.after_point;
  j["p"] = num(b.p);
  j["x"] = vec(b.x);
  j["step_length"] = num(b.step_length);
  j["step_lengths"] = b.step_lengths;
  j["floquet"] = floquet_to_json(b.floquet);
  if (b.type == BifurcationType::kEventSequenceChanged) j["floquet_after"] = floquet_to_json(b.floquet_after);
  j["critical"] = multiplier_to_json(b.critical);
  j["accuracy"] = num(b.accuracy);
  j["corrections"] = b.corrections;
  j["located"] = b.located;
  j["detail"] = b.detail;
  j["normal_form"] = normal_form_to_json(b.normal_form);
  return j;
}

json branch_to_json(const Branch& b) {
  json j;
  j["parameter"] = b.parameter;
  j["coordinates"] = b.coordinates;
  j["iterates"] = b.iterates;
  j["end"] = branch_end_name(b.end);
  j["end_outcome"] = b.end_outcome;
  j["end_detail"] = b.end_detail;
  j["corrections"] = b.corrections;
  j["map_evaluations"] = b.map_evaluations;
  j["parameter_derivatives"] = b.parameter_derivatives;
  j["points"] = json::array();
  for (const BranchPoint& p : b.points) j["points"].push_back(point_to_json(p));
  j["bifurcations"] = json::array();
  for (const Bifurcation& f : b.bifurcations) j["bifurcations"].push_back(bifurcation_to_json(f));
  return j;
}

Branch branch_from_json(const json& j) {
  Branch b;
  b.parameter = j.at("parameter").get<std::string>();
  b.coordinates = j.at("coordinates").get<std::vector<std::string>>();
  b.iterates = j.at("iterates").get<int>();
  b.end = branch_end(j.at("end").get<std::string>());
  b.end_outcome = j.at("end_outcome").get<std::string>();
  b.end_detail = j.at("end_detail").get<std::string>();
  b.corrections = j.at("corrections").get<long>();
  b.map_evaluations = j.at("map_evaluations").get<long>();
  if (j.contains("parameter_derivatives")) b.parameter_derivatives = j.at("parameter_derivatives").get<long>();
  for (const json& p : j.at("points")) b.points.push_back(point_from_json(p));
  for (const json& f : j.at("bifurcations")) b.bifurcations.push_back(bifurcation_from_json(f));
  return b;
}

std::string branch_summary(const Branch& b) {
  std::ostringstream o;
  char buf[256];
  // the parameter's unit from the key registry ("" for a key without one, or a test map's name)
  const ParamSpec* spec = find_parameter(b.parameter);
  const std::string unit = spec && !spec->units.empty() && spec->units != "-" ? spec->units : "";
  const std::string name_unit = unit.empty() ? b.parameter : b.parameter + " [" + unit + "]";
  o << "branch of period-" << b.iterates << " points in " << name_unit << ": " << b.points.size() << " points";
  if (!b.points.empty()) {
    std::snprintf(buf, sizeof buf, " from %.10g to %.10g", b.points.front().p, b.points.back().p);
    o << buf;
  }
  o << "\n";
  // stable and unstable stretches, in branch order
  size_t i = 0;
  if (!b.points.empty() && b.points.front().label == "pd_switch") {
    std::snprintf(buf, sizeof buf, "  switch   point 0, %s = %.10g: the period-doubling point (multiplier +1 of F o F)\n",
                  b.parameter.c_str(), b.points.front().p);
    o << buf;
    i = 1;
  }
  while (i < b.points.size()) {
    size_t k = i;
    while (k + 1 < b.points.size() && b.points[k + 1].floquet.stable == b.points[i].floquet.stable) ++k;
    std::snprintf(buf, sizeof buf, "  %-8s points %zu-%zu, %s from %.10g to %.10g\n",
                  b.points[i].floquet.stable ? "stable" : "unstable", i, k, name_unit.c_str(), b.points[i].p,
                  b.points[k].p);
    o << buf;
    i = k + 1;
  }
  if (b.bifurcations.empty()) o << "  no bifurcations detected\n";
  for (const Bifurcation& f : b.bifurcations) {
    std::snprintf(buf, sizeof buf, "  %-22s %s = %.12g%s (+- %.1e)", bifurcation_name(f.type), b.parameter.c_str(), f.p,
                  unit.empty() ? "" : (" " + unit).c_str(), f.accuracy);
    o << buf;
    if (f.type == BifurcationType::kEventSequenceChanged) {
      std::snprintf(buf, sizeof buf, "  spectral radius %.6f -> %.6f", f.floquet.spectral_radius,
                    f.floquet_after.spectral_radius);
    } else {
      std::snprintf(buf, sizeof buf, "  multiplier %.6f%+.6fi  |%.6f|", f.critical.value.real(),
                    f.critical.value.imag(), f.critical.abs());
    }
    o << buf;
    if (!f.detail.empty()) o << "  " << f.detail;
    if (!f.located) o << "  (not fully located)";
    if (f.normal_form.ok) o << "\n    normal form: " << normal_form_summary(f.normal_form);
    o << "\n";
  }
  o << "  end: " << branch_end_name(b.end);
  if (!b.end_outcome.empty()) o << " (" << b.end_outcome << ")";
  if (!b.end_detail.empty()) o << ": " << b.end_detail;
  o << "\n";
  return o.str();
}

}  // namespace stridemap
