// Measures along a continued branch of limit cycles, and side by side on several configs
// (robustness/along.hpp).
#include "stridemap/robustness/along.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>

#include "stridemap/scenario/scenario.hpp"
#include "stridemap/continuation/continuation.hpp"
#include "stridemap/robustness/disturbance.hpp"
#include "stridemap/robustness/measure.hpp"
#include "stridemap/robustness/walker.hpp"

namespace stridemap {

KeyGroup along_keys() {
  return {
        string_key("robustness.along.key", "", {},
            "continue the limit cycle in this numeric key and run the measure at robustness.along.count values "
            "from robustness.along.from to robustness.along.to (empty: the measure at the config alone)"),
        without_default(ParamSpec{"robustness.along.from", ParamType::kNumber, "units of the key", "the key's config value", -1e300,
                  1e300, {}, "first value of robustness.along.key (within the key's bounds)"}),
        without_default(ParamSpec{"robustness.along.to", ParamType::kNumber, "units of the key", "none (required)", -1e300, 1e300, {},
                  "last value of robustness.along.key (within the key's bounds)"}),
        integer_key("robustness.along.count", 5, 1, 10000,
            "number of equally spaced values of robustness.along.key, both ends included"),
  };
}

using nlohmann::json;

namespace {

std::string g12(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.12g", v);
  return b;
}

json number_or_null(double v) { return std::isfinite(v) ? json(v) : json(); }

// The columns of a table: fixed ones first, then every headline figure in first-seen order (also
// listed in the summary).
void set_columns(MeasureTable& t, std::vector<std::string> fixed, const std::vector<std::vector<std::string>>& figures) {
  std::vector<std::string> names;
  for (const auto& list : figures)
    for (const std::string& n : list)
      if (std::find(names.begin(), names.end(), n) == names.end()) names.push_back(n);
  t.summary["figures"] = names;
  fixed.insert(fixed.end(), names.begin(), names.end());
  t.columns = fixed;
}

// The reference gait's figures in a row.
void add_reference(json& row, const json& reference) {
  row["reference"] = reference["on_cycle"].get<bool>() ? "cycle" : "initial";
  row["step_time"] = reference["step_time"];
  if (reference.contains("spectral_radius")) {
    row["spectral_radius"] = reference["spectral_radius"];
    row["stable"] = reference["spectral_radius"].get<double>() < 1.0;
    row["fixed_point_residual"] = reference["fixed_point_residual"];
  }
}

// Runs the measure for one row; a NoCycleError or a failed measure becomes the row's status.
std::vector<std::string> measure_into_row(const std::string& measure, const Config& config, const SweepOptions& sweep,
                                          const GaitReference* ref, json& row, MeasureTable& t) {
  std::vector<std::string> names;
  try {
    const MeasureResult m = run_measure(measure, config, sweep, ref);
    if (t.record_columns.empty()) t.record_columns = m.csv_columns;
    t.complete = t.complete && m.complete;
    t.computed += m.computed;
    t.resumed += m.resumed;
    if (!row.contains("status")) row["status"] = "ok";
    if (m.summary.contains("reference")) add_reference(row, m.summary["reference"]);
    for (auto& [name, value] : headline_figures(m)) {
      row[name] = value;
      names.push_back(name);
    }
    row["summary"] = m.summary;
    row["records"] = m.records;
  } catch (const ConfigError&) {
    throw;
  } catch (const NoCycleError& e) {
    row["status"] = "no_cycle";
    row["detail"] = e.what();
  } catch (const std::runtime_error& e) {
    row["status"] = "measure_failed";
    row["detail"] = e.what();
  }
  return names;
}

SweepOptions row_options(const SweepOptions& base, const std::string& suffix, const std::string& label) {
  SweepOptions o = base;
  if (!base.journal.empty()) o.journal = base.journal + "." + suffix;
  o.label = label;
  return o;
}

}  // namespace

double AlongSpec::value(long i) const {
  if (count <= 1 || i == 0) return from;
  if (i == count - 1) return to;
  return from + (to - from) * double(i) / double(count - 1);
}

AlongSpec along_spec(const Config& config) {
  AlongSpec a;
  a.key = config.string("robustness.along.key");
  if (a.key.empty()) return a;
  try {
    check_continuation_key(a.key);
  } catch (const ConfigError& e) {
    throw ConfigError(std::string("robustness.along.key: ") + e.what());
  }
  const ParamSpec* spec = find_parameter(a.key);
  a.count = config.integer("robustness.along.count");
  if (!config.has("robustness.along.to")) throw ConfigError("robustness.along.to: required with robustness.along.key");
  a.to = config.number("robustness.along.to");
  a.from = config.has("robustness.along.from") ? config.number("robustness.along.from") : config.number(a.key);
  for (const auto& [name, v] : {std::pair<const char*, double>{"robustness.along.from", a.from},
                                std::pair<const char*, double>{"robustness.along.to", a.to}})
    if (v < spec->min || v > spec->max)
      throw ConfigError(std::string(name) + ": " + a.key + " = " + g12(v) + " is outside its range [" +
                        g12(spec->min) + ", " + g12(spec->max) + "]");
  if (a.count > 1 && a.from == a.to)
    throw ConfigError("robustness.along.to: equals robustness.along.from (" + g12(a.from) + ") with robustness.along.count = " +
                      std::to_string(a.count) + "; nothing to continue");
  return a;
}

std::vector<std::pair<std::string, json>> headline_figures(const MeasureResult& r) {
  return find_measure(r.measure).headline(r);
}

MeasureTable run_along(const std::string& measure, const Config& config, const SweepOptions& base) {
  const AlongSpec a = along_spec(config);
  if (!a.active()) throw ConfigError("robustness.along.key: not set");
  // every value's config is checked before anything is computed
  std::vector<Config> configs;
  for (long i = 0; i < a.count; ++i) {
    Config c = config;
    c.set_value(a.key, a.value(i));
    build_scenario(c);
    disturbance_spec(c);
    configs.push_back(std::move(c));
  }
  const bool on_cycle = config.string("robustness.start") == "cycle";
  const ParamSpec* spec = find_parameter(a.key);

  ReturnMapFamily family(make_return_map(configs[0]), a.key);
  ContinuationOptions opt;
  const double span = a.count > 1 ? std::abs(a.to - a.from) : 1.0;
  const double spacing = a.count > 1 ? 1.0 / double(a.count - 1) : 1.0;  // between values, scaled arclength
  opt.parameter_scale = span;
  opt.ds = 0.5 * spacing;
  opt.ds_max = spacing;
  opt.ds_min = 1e-6 * spacing;
  opt.p_min = spec->min;
  opt.p_max = spec->max;
  opt.direction = a.to >= a.from ? 1 : -1;

  MeasureTable t;
  t.measure = measure;
  std::vector<std::vector<std::string>> figure_names;
  json bifurcations = json::array();
  Branch branch;
  bool on_branch = false;
  for (long i = 0; i < a.count; ++i) {
    const double p = a.value(i);
    json row;
    row["index"] = i;
    row["param"] = p;
    std::optional<GaitReference> found;  // the cycle found from the initial state, as the plain measure finds it
    Eigen::VectorXd x;                    // the cycle at p (empty: none)
    double rho = std::numeric_limits<double>::quiet_NaN();
    std::string why;                      // why there is none
    if (on_branch) {  // follow the branch from the previous value to this one
      const double previous = a.value(i - 1);
      const double sense = p > previous ? 1.0 : -1.0;
      opt.target = p;
      opt.max_points = static_cast<int>(branch.points.size()) + 60;
      // a branch that turns back behind the previous value has passed a fold: it will not reach p
      opt.on_point = [previous, sense](const Branch& b) { return (b.points.back().p - previous) * sense > -1e-15; };
      const size_t bif_before = branch.bifurcations.size();
      branch = extend_branch(family, std::move(branch), opt);
      for (size_t k = bif_before; k < branch.bifurcations.size(); ++k) {
        const Bifurcation& f = branch.bifurcations[k];
        bifurcations.push_back({{"type", bifurcation_name(f.type)}, {"param", f.p}, {"detail", f.detail},
                                {"between", {i - 1, i}}});
      }
      if (branch.end == BranchEnd::kReachedTarget && branch.points.back().p == p) {
        x = branch.points.back().x;
        rho = branch.points.back().floquet.spectral_radius;
        row["cycle"] = "continued";
      } else {
        on_branch = false;
        why = branch.end == BranchEnd::kInterrupted
                  ? "the branch turns back before " + a.key + " = " + g12(p) + " (a fold)"
                  : std::string("the branch ends before ") + a.key + " = " + g12(p) + ": " +
                        branch_end_name(branch.end) + (branch.end_detail.empty() ? "" : " (" + branch.end_detail + ")");
        row["branch_lost"] = why;
      }
    }
    if (!on_branch) {  // from the config's initial state
      try {
        found = find_gait_reference(configs[i], true);
        x = found->x;
        rho = found->spectral_radius;
        row["cycle"] = i == 0 ? "from initial state" : "restarted from initial state";
        ContinuationOptions first = opt;
        first.target = p;
        first.on_point = {};
        branch = isol_to_branch(family, x, p, first);
        on_branch = branch.end == BranchEnd::kReachedTarget;
      } catch (const std::runtime_error& e) {  // no cycle, or its walk falls
        x.resize(0);
        row["cycle"] = "none";
        why = why.empty() ? std::string(e.what()) : why + "; from the initial state: " + e.what();
      }
    }
    row["cycle_spectral_radius"] = number_or_null(rho);
    if (!why.empty()) row["cycle_detail"] = why;
    std::optional<GaitReference> ref;
    if (on_cycle && x.size() == 0) {
      row["status"] = "no_cycle";
      row["detail"] = why;
    } else if (on_cycle) {
      try {
        ref = found ? *found : gait_reference_on_cycle(configs[i], x);
      } catch (const std::runtime_error& e) {
        row["status"] = "measure_failed";
        row["detail"] = e.what();
      }
    }
    if (!row.contains("status")) {
      char label[160];
      std::snprintf(label, sizeof label, "%s = %.6g (%ld/%ld)", a.key.c_str(), p, i + 1, a.count);
      const SweepOptions sweep = row_options(base, "along" + std::to_string(i), label);
      figure_names.push_back(measure_into_row(measure, configs[i], sweep, ref ? &*ref : nullptr, row, t));
    }
    t.rows.push_back(row);
  }
  set_columns(t, {"index", "param", "status", "cycle", "cycle_spectral_radius", "reference", "spectral_radius",
                  "stable", "step_time"},
              figure_names);
  t.summary["key"] = a.key;
  t.summary["from"] = a.from;
  t.summary["to"] = a.to;
  t.summary["count"] = a.count;
  t.summary["start"] = config.string("robustness.start");
  t.summary["bifurcations"] = bifurcations;
  return t;
}

Config with_sections_of(const Config& target, const Config& source) {
  auto shared = [](const std::string& k) {
    return (k.rfind("disturbance.", 0) == 0 || k.rfind("robustness.", 0) == 0) && k != "robustness.start";
  };
  Config c = target;
  for (const std::string& k : target.keys())
    if (shared(k)) c.erase(k);
  for (const std::string& k : source.keys())
    if (shared(k)) c.set_value(k, source.value(k));
  return c;
}

MeasureTable run_compare(const std::string& measure, const std::vector<std::pair<std::string, Config>>& inputs,
                         const SweepOptions& base) {
  if (inputs.empty()) throw ConfigError("--compare: no config");
  if (along_spec(inputs[0].second).active())
    throw ConfigError("robustness.along.key: a side-by-side comparison (--compare) takes no branch; run them apart");
  std::vector<Config> configs;
  for (size_t j = 0; j < inputs.size(); ++j) {
    Config c = j == 0 ? inputs[0].second : with_sections_of(inputs[j].second, inputs[0].second);
    try {
      build_scenario(c);
      disturbance_spec(c);
    } catch (const ConfigError& e) {
      throw ConfigError(j == 0 ? std::string(e.what())
                               : std::string(e.what()) + " (the disturbances of " + inputs[0].first + " applied to " +
                                     inputs[j].first + ")");
    }
    configs.push_back(std::move(c));
  }
  MeasureTable t;
  t.measure = measure;
  std::vector<std::vector<std::string>> figure_names;
  for (size_t j = 0; j < configs.size(); ++j) {
    json row;
    row["index"] = j;
    row["config"] = inputs[j].first;
    const Scenario sc = build_scenario(configs[j]);
    row["model"] = sc.model_type;
    row["control"] = sc.control_description;
    row["start"] = configs[j].string("robustness.start");
    const SweepOptions sweep = row_options(base, "compare" + std::to_string(j), inputs[j].first);
    try {
      figure_names.push_back(measure_into_row(measure, configs[j], sweep, nullptr, row, t));
    } catch (const ConfigError& e) {
      throw ConfigError(j == 0 ? std::string(e.what())
                               : std::string(e.what()) + " (the settings of " + inputs[0].first + " applied to " +
                                     inputs[j].first + ")");
    }
    t.rows.push_back(row);
  }
  set_columns(t, {"index", "config", "model", "control", "status", "reference", "spectral_radius", "stable",
                  "step_time"},
              figure_names);
  t.summary["configs"] = json::array();
  for (const auto& in : inputs) t.summary["configs"].push_back(in.first);
  t.summary["disturbances_from"] = inputs[0].first;
  return t;
}

std::string table_csv(const MeasureTable& t) {
  MeasureResult r;
  r.records = t.rows;
  r.csv_columns = t.columns;
  return measure_csv(r);
}

std::string compare_records_csv(const MeasureTable& t) {
  MeasureResult r;
  r.csv_columns = {"config"};
  r.csv_columns.insert(r.csv_columns.end(), t.record_columns.begin(), t.record_columns.end());
  for (const json& row : t.rows) {
    if (!row.contains("records")) continue;
    for (const json& rec : row["records"]) {
      if (rec.is_null()) continue;
      json x = rec;
      x["config"] = row["config"];
      r.records.push_back(x);
    }
  }
  return measure_csv(r);
}

}  // namespace stridemap
