// `stridemap model` and `stridemap impact`, plus the command-line helpers shared by all commands.
#include <sys/stat.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>

#include "cli_common.hpp"
#include "stridemap/scenario/models.hpp"
#include "stridemap/scenario/system_commands.hpp"

namespace stridemap::cli {

void add_common(CLI::App* sub, CommonOptions& o) {
  sub->add_option("config", o.config_path, "YAML config file (see data/)")->required();
  sub->add_option("--set", o.sets, "override a config key: --set KEY=VALUE (repeatable)");
  sub->add_flag("--json", o.json, "machine-readable JSON on stdout");
}

Config load_config(const CommonOptions& o) {
  Config c = Config::from_file(o.config_path);
  register_input(o.config_path);
  for (const std::string& s : o.sets) c.set(s);
  static bool first = true;  // --compare loads more configs; the command's own decides the units
  if (first) try {
      scaled_units() = model_info(c.string("model.type")).dimensionless;
    } catch (const ConfigError&) {  // an unknown model: the command's own check names it
    }
  first = false;
  record_provenance(o);
  return c;
}

json to_json(const Eigen::MatrixXd& m) {
  json rows = json::array();
  for (int i = 0; i < m.rows(); ++i) {
    json r = json::array();
    for (int j = 0; j < m.cols(); ++j) r.push_back(m(i, j));
    rows.push_back(r);
  }
  return rows;
}

json vec_json(const Eigen::VectorXd& v) {
  json a = json::array();
  for (int i = 0; i < v.size(); ++i) a.push_back(v[i]);
  return a;
}

std::vector<double> parse_vector(const std::string& option, const std::string& text, size_t n, double lo, double hi) {
  std::vector<double> v;
  if (!text.empty() && text.back() == ',') throw ConfigError(option + ": '" + text + "' ends with a comma");
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    try {
      size_t pos = 0;
      const double x = std::stod(item, &pos);
      while (pos < item.size() && std::isspace(static_cast<unsigned char>(item[pos]))) ++pos;
      if (pos != item.size() || !std::isfinite(x)) throw std::invalid_argument(item);
      v.push_back(x);
    } catch (const std::exception&) {
      throw ConfigError(option + ": '" + item + "' is not a finite number");
    }
    if (v.back() < lo || v.back() > hi) {
      std::ostringstream m;
      m << option << ": " << item << " is outside [" << lo << ", " << hi << "]";
      throw ConfigError(m.str());
    }
  }
  if (v.size() != n)
    throw ConfigError(option + ": expected " + std::to_string(n) + " comma-separated values, got " +
                      std::to_string(v.size()));
  return v;
}

namespace {

int side_of(const std::string& s) { return s == "left" ? -1 : 1; }

// --q/--qd within the bounds of initial.q/initial.qd: a state the config could not hold is refused
// (1e308 gave null matrices with exit 0).
std::vector<double> state_values(const std::string& option, const std::string& key, const std::string& text, size_t n) {
  const ParamSpec* spec = find_parameter(key);
  return parse_vector(option, text, n, spec ? spec->min : -1e300, spec ? spec->max : 1e300);
}

void print(const json& j, bool as_json) {
  if (as_json) {
    std::cout << j.dump(2) << "\n";
    return;
  }
  for (const auto& [k, v] : j.items()) std::cout << k << ": " << v.dump() << "\n";
}

}  // namespace

// The scenario's system evaluates itself (hybrid/walker_traits.hpp: describe, impact_report), shipped
// or registered at run time (scenario/system_commands.hpp).
namespace {
Eigen::VectorXd state_of(const std::string& option, const std::string& key, const std::string& text, int nq) {
  const std::vector<double> v = state_values(option, key, text, static_cast<size_t>(nq));
  return Eigen::Map<const Eigen::VectorXd>(v.data(), nq);
}
}  // namespace

int run_model(const CommonOptions& o, const std::string& qs, const std::string& qds, const std::string& side_s) {
  const Scenario sc = build_scenario(load_config(o));
  const int nq = model_info(sc.model_type).nq;
  const Eigen::VectorXd q = state_of("--q", "initial.q", qs, nq), qd = state_of("--qd", "initial.qd", qds, nq);
  json j;
  j["model"] = sc.model_type;
  scenario_commands(sc).describe(q, qd, side_of(side_s), j);
  print(j, o.json);
  return 0;
}

int run_impact(const CommonOptions& o, const std::string& qs, const std::string& qds, const std::string& side_s,
               bool inverse) {
  const Scenario sc = build_scenario(load_config(o));
  const int nq = model_info(sc.model_type).nq;
  const Eigen::VectorXd q = state_of("--q", "initial.q", qs, nq), qd = state_of("--qd", "initial.qd", qds, nq);
  json j;
  j["model"] = sc.model_type;
  j["direction"] = inverse ? "inverse (post-impact -> pre-impact)" : "forward (pre-impact -> post-impact)";
  scenario_commands(sc).impact_report(q, qd, side_of(side_s), inverse, j);
  print(j, o.json);
  return 0;
}

void add_model_commands(CLI::App& app, int& exit_code) {
  struct Args {
    CommonOptions common;
    std::string q, qd, side = "right";
    bool inverse = false;
  };
  auto m = std::make_shared<Args>();
  auto* model = app.add_subcommand("model", "evaluate the model at one state: M, C, g, energies, toe, CoM");
  add_common(model, m->common);
  model->add_option("--q", m->q, "joint angles, comma separated")->required();
  model->add_option("--qd", m->qd, "joint rates, comma separated")->required();
  model->add_option("--side", m->side, "support side (biped3d)")->check(CLI::IsMember({"left", "right"}));
  model->callback([m, &exit_code] { exit_code = run_model(m->common, m->q, m->qd, m->side); });

  auto i = std::make_shared<Args>();
  auto* impact = app.add_subcommand("impact", "heel-strike impact map (or its inverse) at one state");
  add_common(impact, i->common);
  impact->add_option("--q", i->q, "joint angles (pre-impact; with --inverse post-impact)")->required();
  impact->add_option("--qd", i->qd, "joint rates (pre-impact; with --inverse post-impact)")->required();
  impact->add_option("--side", i->side, "support side before impact (with --inverse: after)")
      ->check(CLI::IsMember({"left", "right"}));
  impact->add_flag("--inverse", i->inverse, "pre-impact rates from post-impact ones (the paper's Eq. 25)");
  impact->callback([i, &exit_code] { exit_code = run_impact(i->common, i->q, i->qd, i->side, i->inverse); });
}

}  // namespace stridemap::cli
