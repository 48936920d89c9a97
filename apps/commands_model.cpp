// `stridemap model` and `stridemap impact`, plus the command-line helpers shared by all commands.
#include <sys/stat.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>

#include "cli_common.hpp"
#include "stridemap/model/biped3d_impact.hpp"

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

int run_model(const CommonOptions& o, const std::string& qs, const std::string& qds, const std::string& side_s) {
  const Scenario sc = build_scenario(load_config(o));
  json j;
  j["model"] = sc.model_type;
  if (const auto* b = std::get_if<Biped3dSystem>(&sc.system)) {
    const auto qv = state_values("--q", "initial.q", qs, 3), qdv = state_values("--qd", "initial.qd", qds, 3);
    const Eigen::Vector3d q(qv[0], qv[1], qv[2]), qd(qdv[0], qdv[1], qdv[2]);
    const int s = side_of(side_s);
    const Biped3d& m = b->model();
    j["side"] = side_name(s);
    j["M"] = to_json(m.mass_matrix(q, s));
    j["C"] = to_json(m.coriolis(q, qd, s));
    j["g"] = vec_json(m.gravity(q, s));
    j["kinetic_energy"] = m.kinetic_energy(q, qd, s);
    j["potential_energy"] = m.potential_energy(q, s);
    j["pitch_energy"] = m.pitch_energy(q, qd, s);
    j["toe_height"] = m.toe_height(q, s);
    j["toe_forward"] = m.toe_forward(q, s);
    j["com"] = vec_json(m.com(q, s));
    j["com_velocity"] = vec_json(m.com_velocity(q, qd, s));
    j["angular_momentum_about_stance_foot"] = vec_json(m.angular_momentum(q, qd, s, Eigen::Vector3d::Zero()));
    j["eq8_constants"] = {{"alpha", m.alpha()}, {"beta", m.beta()}, {"gamma", m.gamma()}};
  } else if (const auto* c = std::get_if<CompassGaitSystem>(&sc.system)) {
    const auto qv = state_values("--q", "initial.q", qs, 2), qdv = state_values("--qd", "initial.qd", qds, 2);
    const Eigen::Vector2d q(qv[0], qv[1]), qd(qdv[0], qdv[1]);
    const CompassGait& m = c->model();
    j["M"] = to_json(m.mass_matrix(q));
    j["C"] = to_json(m.coriolis(q, qd));
    j["g"] = vec_json(m.gravity(q));
    j["kinetic_energy"] = m.kinetic_energy(q, qd);
    j["potential_energy"] = m.potential_energy(q);
    j["toe_height"] = m.toe_height(q);
    j["toe_forward"] = m.toe_forward(q);
    j["com"] = vec_json(m.com(q));
    j["angular_momentum_about_stance_foot"] = m.angular_momentum(q, qd, Eigen::Vector2d::Zero());
  } else {
    const auto& w = std::get<SimplestWalkerSystem>(sc.system).model();
    const auto qv = state_values("--q", "initial.q", qs, 2), qdv = state_values("--qd", "initial.qd", qds, 2);
    const Eigen::Vector2d q(qv[0], qv[1]), qd(qdv[0], qdv[1]);
    // The m/M -> 0 limit has no mass matrix: the equations are given directly as accelerations.
    j["M"] = nullptr;
    j["C"] = nullptr;
    j["g"] = nullptr;
    j["note"] = "simplest_walker is the massless-leg limit: no M, C, g; see qdd and energy";
    j["qdd"] = vec_json(w.acceleration<double>(q, qd));
    j["kinetic_energy"] = 0.5 * qd[0] * qd[0];
    j["potential_energy"] = std::cos(q[0] - w.slope());
    j["toe_height"] = w.toe_height(q);
    j["toe_forward"] = w.toe_forward(q);
    j["com"] = {-std::sin(q[0]), std::cos(q[0])};
  }
  print(j, o.json);
  return 0;
}

int run_impact(const CommonOptions& o, const std::string& qs, const std::string& qds, const std::string& side_s,
               bool inverse) {
  const Scenario sc = build_scenario(load_config(o));
  json j;
  j["model"] = sc.model_type;
  j["direction"] = inverse ? "inverse (post-impact -> pre-impact)" : "forward (pre-impact -> post-impact)";
  if (const auto* b = std::get_if<Biped3dSystem>(&sc.system)) {
    const auto qv = state_values("--q", "initial.q", qs, 3), qdv = state_values("--qd", "initial.qd", qds, 3);
    Eigen::Vector3d q(qv[0], qv[1], qv[2]), qd(qdv[0], qdv[1], qdv[2]);
    int s = side_of(side_s);
    const Biped3d& m = b->model();
    if (inverse) {  // input is post-impact on side s; find the pre-impact state on side -s
      Eigen::Vector3d qm;
      const Eigen::Vector3d qdm = biped3d_inverse_impact(m, q, qd, s, &qm);
      j["q_plus"] = vec_json(q);
      j["qd_plus"] = vec_json(qd);
      q = qm;
      qd = qdm;
      s = -s;
    }
    const auto r = biped3d_impact<double>(m, q, qd, s);
    j["q_minus"] = vec_json(q);
    j["qd_minus"] = vec_json(qd);
    j["side_minus"] = side_name(s);
    j["side_plus"] = side_name(r.side_plus);
    if (!inverse) {
      j["q_plus"] = vec_json(r.q_plus);
      j["qd_plus"] = vec_json(r.qd_plus);
    }
    j["q"] = inverse ? j["q_minus"] : j["q_plus"];
    j["qd"] = inverse ? j["qd_minus"] : j["qd_plus"];
    j["impulse"] = vec_json(r.impulse);
    j["trailing_foot_velocity"] = vec_json(r.trailing_foot_velocity);
    j["toe_height_before"] = m.toe_height(q, s);
    const double ke_m = m.kinetic_energy(q, qd, s);
    const double ke_p = m.kinetic_energy(Eigen::Vector3d(r.q_plus), Eigen::Vector3d(r.qd_plus), r.side_plus);
    j["kinetic_energy_before"] = ke_m;
    j["kinetic_energy_after"] = ke_p;
    const Biped3dSystem::State x = (Biped3dSystem::State() << q, qd).finished();
    const auto out = b->impact(x, Mode{s, true, false});
    j["valid"] = out.valid;
    if (!out.valid) j["invalid_reason"] = out.invalid_reason;
  } else if (const auto* c = std::get_if<CompassGaitSystem>(&sc.system)) {
    const auto qv = state_values("--q", "initial.q", qs, 2), qdv = state_values("--qd", "initial.qd", qds, 2);
    Eigen::Vector2d q(qv[0], qv[1]), qd(qdv[0], qdv[1]);
    const CompassGait& m = c->model();
    if (inverse) {
      const Eigen::Vector2d qm(q[0] + q[1], -q[1]);
      Eigen::Matrix2d A;
      for (int k = 0; k < 2; ++k) A.col(k) = m.impact(qm, Eigen::Vector2d::Unit(k)).qd_plus;
      j["q_plus"] = vec_json(q);
      j["qd_plus"] = vec_json(qd);
      qd = A.partialPivLu().solve(qd);
      q = qm;
    }
    const CompassImpactResult r = m.impact(q, qd);
    j["q_minus"] = vec_json(q);
    j["qd_minus"] = vec_json(qd);
    if (!inverse) {
      j["q_plus"] = vec_json(r.q_plus);
      j["qd_plus"] = vec_json(r.qd_plus);
    }
    j["q"] = inverse ? j["q_minus"] : j["q_plus"];
    j["qd"] = inverse ? j["qd_minus"] : j["qd_plus"];
    j["impulse"] = vec_json(r.impulse);
    j["trailing_foot_velocity"] = vec_json(r.trailing_foot_velocity);
    j["kinetic_energy_before"] = m.kinetic_energy<double>(q, qd);
    j["kinetic_energy_after"] = m.kinetic_energy<double>(r.q_plus, r.qd_plus);
    const auto out = c->impact((CompassGaitSystem::State() << q, qd).finished(), Mode{});
    j["valid"] = out.valid;
    if (!out.valid) j["invalid_reason"] = out.invalid_reason;
  } else {
    const auto& w = std::get<SimplestWalkerSystem>(sc.system);
    const auto qv = state_values("--q", "initial.q", qs, 2), qdv = state_values("--qd", "initial.qd", qds, 2);
    SimplestWalkerSystem::State x;
    x << qv[0], qv[1], qdv[0], qdv[1];
    if (inverse) {
      // theta+ = -theta-, theta'+ = cos(2 theta-) theta'-
      const double th = -x[0];
      const double c2 = std::cos(2.0 * th);
      j["q_plus"] = {x[0], x[1]};
      j["qd_plus"] = {x[2], x[3]};
      x << th, 2.0 * th, x[2] / c2, 0.0;
      x[3] = std::numeric_limits<double>::quiet_NaN();  // phi' before impact does not enter the map
    }
    SimplestWalkerSystem::State xp;
    w.model().impact<double>(x, xp);
    j["q_minus"] = {x[0], x[1]};
    j["qd_minus"] = {x[2], std::isfinite(x[3]) ? json(x[3]) : json(nullptr)};
    if (!inverse) {
      j["q_plus"] = {xp[0], xp[1]};
      j["qd_plus"] = {xp[2], xp[3]};
    }
    j["q"] = inverse ? j["q_minus"] : j["q_plus"];
    j["qd"] = inverse ? j["qd_minus"] : j["qd_plus"];
    const auto out = w.impact(x, Mode{});
    j["impulse"] = vec_json(out.impulse);
    j["valid"] = out.valid;
    if (!out.valid) j["invalid_reason"] = out.invalid_reason;
  }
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
