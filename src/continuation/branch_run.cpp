// The run of `stridemap continue` (continuation/branch_run.hpp).
#include "stridemap/continuation/branch_run.hpp"

#include <cmath>
#include <cstdio>

#include "stridemap/continuation/branch_switching.hpp"
#include "stridemap/continuation/normal_forms.hpp"
#include "stridemap/fixedpoint/limit_cycle.hpp"
#include "stridemap/returnmap/compute_budget.hpp"

namespace stridemap {

namespace {

std::string g12(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.12g", v);
  return buf;
}

// A stored branch that stopped short is extended; one that reached its end is kept.
bool resumable(const Branch& b, long max_points) {
  return b.end == BranchEnd::kInterrupted || b.end == BranchEnd::kRunning || b.end == BranchEnd::kBudgetExhausted ||
         (b.end == BranchEnd::kMaxPoints && static_cast<long>(b.points.size()) < max_points);
}

using nlohmann::json;

// The compact JSON of a branch: per point the figures of branch.csv.
json branch_report_json(const Branch& b) {
  json j;
  j["parameter"] = b.parameter;
  j["period"] = b.iterates;
  j["coordinates"] = b.coordinates;
  j["end"] = branch_end_name(b.end);
  j["end_outcome"] = b.end_outcome;
  j["end_detail"] = b.end_detail;
  j["corrections"] = b.corrections;
  j["map_evaluations"] = b.map_evaluations;
  j["parameter_derivatives"] = b.parameter_derivatives;
  j["bifurcations"] = json::array();
  for (const Bifurcation& f : b.bifurcations) j["bifurcations"].push_back(bifurcation_to_json(f));
  j["points"] = json::array();
  for (const BranchPoint& p : b.points) {
    json q;
    q["param"] = p.p;
    q["x"] = std::vector<double>(p.x.data(), p.x.data() + p.x.size());
    q["period"] = std::isfinite(p.period) ? json(p.period) : json(nullptr);
    q["step_length"] = std::isfinite(p.step_length) ? json(p.step_length) : json(nullptr);
    q["step_lengths"] = p.step_lengths;
    q["spectral_radius"] = p.floquet.spectral_radius;
    q["stable"] = p.floquet.stable;
    q["events"] = p.events;
    q["label"] = p.label;
    json m = json::array();
    for (const Multiplier& z : p.floquet.multipliers) m.push_back({z.value.real(), z.value.imag()});
    q["multipliers"] = m;
    j["points"].push_back(q);
  }
  return j;
}

// The normal-form coefficient at every located fold, period doubling and Neimark-Sacker point (stored
// ones keep theirs).
void add_normal_forms(ParametricMap& F, Branch& b) {
  for (Bifurcation& f : b.bifurcations) {
    if (f.normal_form.ok || !f.located || f.x.size() == 0) continue;
    NormalFormType type;
    if (f.type == BifurcationType::kFold) {
      type = NormalFormType::kFold;
    } else if (f.type == BifurcationType::kPeriodDoubling) {
      type = NormalFormType::kPeriodDoubling;
    } else if (f.type == BifurcationType::kNeimarkSacker) {
      type = NormalFormType::kNeimarkSacker;
    } else {
      continue;
    }
    try {  // a spent compute budget leaves the branch as it is (resumable); the coefficient is not computed
      f.normal_form = normal_form(F, f.x, f.p, type);
    } catch (const BudgetExhausted& e) {
      f.normal_form.detail = std::string("not computed: ") + e.what();
      return;
    }
  }
}

}  // namespace

BranchRun::BranchRun(Config c, const BranchRunOptions& opt) : config_(std::move(c)), opt_(opt) {
  const std::string& key = opt.key;
  try {
    check_continuation_key(key);
  } catch (const ConfigError& e) {
    throw ConfigError(std::string("--param: ") + e.what());
  }
  const ParamSpec* spec = find_parameter(key);
  auto in_range = [&](const std::string& option, double v) {
    if (!std::isfinite(v) || v < spec->min || v > spec->max)
      throw ConfigError(option + ": " + key + " = " + g12(v) + " is outside its range [" + g12(spec->min) + ", " +
                        g12(spec->max) + "]");
  };
  if (!std::isnan(opt.from)) {
    in_range("--from", opt.from);
    config_.set_value(key, opt.from);
  }
  in_range("--to", opt.to);
  p0_ = config_.number(key);
  if (opt.to == p0_)
    throw ConfigError("--to: equals the starting value " + key + " = " + g12(p0_) + "; nothing to continue");
  if (!(opt.step > 0.0) || !std::isfinite(opt.step)) throw ConfigError("--step: must be a positive number");
  if (opt.max_points < 2) throw ConfigError("--max-points: must be at least 2");

  map_ = make_return_map(config_);
  family_ = std::make_unique<ReturnMapFamily>(*map_, key);
  ContinuationOptions& o = continuation_;
  o.target = opt.to;
  o.parameter_scale = std::abs(opt.to - p0_);  // the whole range counts 1 in the arclength
  o.ds = opt.step;
  o.ds_max = 10.0 * opt.step;
  o.ds_min = 1e-6 * opt.step;
  o.p_min = spec->min;
  o.p_max = spec->max;
  o.max_points = static_cast<int>(std::min<long>(opt.max_points, 1000000));
}

bool BranchRun::find_start(std::string* reason) {
  LimitCycleOptions lo;
  lo.simulation_iterations = 20;
  const FixedPointResult r = find_limit_cycle(*map_, {initial_state_guess(*map_)}, lo).fixed_point;
  if (!r.converged) {
    if (reason) *reason = r.reason;
    return false;
  }
  x0_ = r.x;
  ParametricEvaluation ev = family_->evaluate_x(x0_, p0_, false);
  if (ev.ok) family_->add_parameter_derivative(x0_, p0_, ev);
  if (ev.ok && ev.F_p.cwiseAbs().maxCoeff() == 0.0)
    throw ConfigError("--param " + opt_.key + ": does not affect the " + map_->model_type() +
                      " model (the return map does not change with it)");
  return true;
}

BranchRunResult BranchRun::run(const Branch* stored1, const Branch* stored2,
                               const std::function<bool(const std::string&, const Branch&)>& on_point) {
  BranchRunResult out;
  std::string phase = "branch";
  ContinuationOptions opt = continuation_;
  if (on_point) opt.on_point = [&](const Branch& b) { return on_point(phase, b); };
  if (stored1) {
    out.resumed = resumable(*stored1, opt_.max_points);
    out.branch = out.resumed ? extend_branch(*family_, *stored1, opt) : *stored1;
  } else {
    if (x0_.size() == 0) throw std::logic_error("BranchRun::run: no starting cycle (find_start first)");
    out.branch = isol_to_branch(*family_, x0_, p0_, opt);
  }
  const Bifurcation* pd = nullptr;
  for (const Bifurcation& f : out.branch.bifurcations)
    if (f.type == BifurcationType::kPeriodDoubling) {
      pd = &f;
      break;
    }
  out.period_doubling = pd != nullptr;
  if (opt_.switch_pd && pd && out.branch.end != BranchEnd::kInterrupted &&
      out.branch.end != BranchEnd::kBudgetExhausted) {
    const std::unique_ptr<ParametricMap> doubled = family_->doubled();
    phase = "branch_period2";
    ContinuationOptions opt2 = opt;
    opt2.ds = 0.5 * opt_.step;  // the period-2 branch leaves the switch point along the eigenvector
    if (stored2) {
      const bool again = resumable(*stored2, opt_.max_points);
      out.resumed = out.resumed || again;
      out.period2 = again ? extend_branch(*doubled, *stored2, opt2) : *stored2;
      out.has_period2 = true;
    } else {
      try {  // a budget spent before the period-2 branch has a point: nothing of it to keep
        out.period2 = pd_to_doubled_branch(*doubled, *pd, opt2);
        out.has_period2 = true;
      } catch (const BudgetExhausted& e) {
        out.budget_exhausted = e.what();
      }
    }
  }
  // a branch stopped by the budget or the caller stays as it is, to be resumed
  auto finished = [](const Branch& b) { return b.end != BranchEnd::kBudgetExhausted && b.end != BranchEnd::kInterrupted; };
  if (finished(out.branch)) add_normal_forms(*family_, out.branch);
  if (out.has_period2 && finished(out.period2)) add_normal_forms(*family_->doubled(), out.period2);
  for (const Branch* b : {&out.branch, out.has_period2 ? &out.period2 : nullptr})
    if (b && b->end == BranchEnd::kBudgetExhausted) out.budget_exhausted = b->end_detail;
  return out;
}

std::string BranchRunResult::period2_check() const {
  if (!has_period2 || period2.points.size() < 3) return "";
  for (const Bifurcation& f : branch.bifurcations) {
    if (f.type != BifurcationType::kPeriodDoubling) continue;
    if (!f.normal_form.ok || f.normal_form.criticality == "degenerate") return "";
    const bool super = f.normal_form.criticality == "supercritical";
    const bool stable = period2.points[2].floquet.stable;  // points 0, 1: at and next to the switch point
    return std::string("flip ") + (super ? "supercritical" : "subcritical") + ", period-2 branch " +
           (stable ? "stable" : "unstable") + " past the switch: " +
           (super == stable ? "consistent" : "INCONSISTENT (check the normal form's accuracy)");
  }
  return "";
}

nlohmann::json branch_run_json(const BranchRun& run, const BranchRunResult& r, const std::string& config_label,
                               double seconds) {
  json j;
  j["config"] = config_label;
  j["model"] = run.map().model_type();
  j["map"] = run.map().kind();
  j["parameter"] = run.options().key;
  j["from"] = run.start_value();
  j["to"] = run.options().to;
  j["resumed"] = r.resumed;
  j["seconds"] = seconds;
  j["branch"] = branch_report_json(r.branch);
  j["period2"] = r.has_period2 ? branch_report_json(r.period2) : json(nullptr);
  if (!r.period2_check().empty()) j["period2_check"] = r.period2_check();
  if (run.options().switch_pd && !r.period_doubling)
    j["period2_note"] = "no period doubling on the branch (yet): nothing to switch to";
  return j;
}

}  // namespace stridemap
