// The table of every configuration key: units, default, bounds and meaning. docs/config.md is
// generated from it (`stridemap keys --markdown`).
#include <algorithm>
#include <sstream>

#include "stridemap/config/config.hpp"

namespace stridemap {

namespace {
ParamSpec num(std::string key, std::string units, double def, double lo, double hi, std::string doc) {
  std::ostringstream d;
  d << def;
  return ParamSpec{std::move(key), ParamType::kNumber, std::move(units), d.str(), lo, hi, {}, std::move(doc)};
}
ParamSpec integer(std::string key, double def, double lo, double hi, std::string doc) {
  std::ostringstream d;
  d << def;
  return ParamSpec{std::move(key), ParamType::kInteger, "-", d.str(), lo, hi, {}, std::move(doc)};
}
ParamSpec str(std::string key, std::string def, std::vector<std::string> choices, std::string doc) {
  return ParamSpec{std::move(key), ParamType::kString, "-", std::move(def), 0, 0, std::move(choices), std::move(doc)};
}
ParamSpec vec(std::string key, std::string units, std::string def, double lo, double hi, std::string doc) {
  ParamSpec p{std::move(key), ParamType::kVector, std::move(units), std::move(def), lo, hi, {}, std::move(doc)};
  return p;
}
}  // namespace

const std::vector<ParamSpec>& parameter_table() {
  static const std::vector<ParamSpec> table = [] {
    std::vector<ParamSpec> t = {
        str("model.type", "biped3d", {"biped3d", "compass_gait", "simplest_walker"},
            "walking model: the paper's 3D biped, the planar compass gait, or Garcia's simplest walker"),
        num("model.m1", "kg", 5.0, 1e-6, 1e4, "biped3d: stance-leg point mass at the leg midpoint (Table I)"),
        num("model.m2", "kg", 10.0, 1e-6, 1e4, "biped3d: pelvis point mass at the pelvis midpoint (Table I)"),
        num("model.m3", "kg", 5.0, 1e-6, 1e4, "biped3d: swing-leg point mass at the leg midpoint (Table I)"),
        num("model.l1", "m", 1.0, 1e-3, 100, "biped3d: stance-leg length (Table I)"),
        num("model.l2", "m", 0.3, 1e-3, 100, "biped3d: pelvis length (Table I)"),
        num("model.l3", "m", 1.0, 1e-3, 100,
            "biped3d: swing-leg length (Table I); heel strike on flat ground needs l3 = l1 for the mirror"),
        num("model.g", "m/s^2", 9.81, 1e-6, 1e3, "gravitational acceleration (biped3d, compass_gait)"),
        num("model.leg_mass", "kg", 5.0, 1e-6, 1e4, "compass_gait: leg point mass m"),
        num("model.hip_mass", "kg", 10.0, 0.0, 1e4, "compass_gait: hip point mass m_h"),
        num("model.a", "m", 0.5, 0.0, 100, "compass_gait: distance from the foot to the leg mass"),
        num("model.b", "m", 0.5, 0.0, 100, "compass_gait: distance from the leg mass to the hip"),
        num("ground.slope", "rad", 0.0, -0.5, 0.5,
            "ground slope, downhill positive; the paper's controlled gaits walk on level ground (0)"),
        ParamSpec{"control.terms", ParamType::kStringList, "-", "[]", 0, 0,
                  {"decoupling", "gravity", "energy_feedback", "hip_lock", "spline_roll", "empirical_roll", "lc"},
                  "biped3d control terms; 'lc' = decoupling + gravity + energy_feedback + hip_lock (Eq. 30)"},
        num("control.energy_feedback.zeta", "1/s", 10.0, 0.0, 1e4, "energy feedback gain zeta, Eq. (13)"),
        num("control.energy_feedback.mu", "-", -1.0, -100, 100, "torque ratio tau2 = mu tau3, Eq. (16)"),
        num("control.energy_feedback.virtual_slope", "rad", 0.02, -0.5, 0.5, "virtual slope phi of Eqs. (10)-(17)"),
        num("control.energy_feedback.E0", "J", 0.0, -1e6, 1e6,
            "desired pitch-plane energy at r_Cx = 0, Eq. (12); potential measured from the stance foot"),
        num("control.energy_feedback.eps", "rad/s", 0.01, 1e-9, 10,
            "regularisation of the Eq. (17) denominator: num/den -> num den/(den^2+eps^2)"),
        num("control.spline_roll.q1_start", "rad", 0.0, -1, 1, "roll reference at t = 0 (Eq. 26, right support)"),
        num("control.spline_roll.qd1_start", "rad/s", -0.51, -10, 10, "roll reference rate at t = 0"),
        num("control.spline_roll.q1_end", "rad", 0.0, -1, 1, "roll reference at t = t_f"),
        num("control.spline_roll.qd1_end", "rad/s", 0.63, -10, 10, "roll reference rate at t = t_f"),
        num("control.spline_roll.duration", "s", 0.725, 1e-3, 100, "t_f, the spline's duration"),
        num("control.spline_roll.kp_rate", "N m/(rad s)", 1000.0, 0.0, 1e7, "k_p(t) = kp_rate t, Eq. (27)"),
        num("control.spline_roll.kd_rate", "N m s/(rad s)", 1000.0, 0.0, 1e7, "k_d(t) = kd_rate t, Eq. (27)"),
        num("control.empirical_roll.k", "N m/J", 3000.0, 0.0, 1e8, "gain k of Eq. (29)"),
        num("control.empirical_roll.sign", "-", 1.0, -1.0, 1.0, "torque sign for right support (+1 or -1)"),
        vec("control.empirical_roll.coefficients", "J", "Eq. (28), ascending powers", -1e9, 1e9,
            "the 7 coefficients of E_{d-f}(r_Cx), constant term first"),
        vec("initial.q", "rad", "model-dependent", -10, 10,
            "initial joint angles just after a heel strike (biped3d: 3, planar: 2 values)"),
        vec("initial.qd", "rad/s", "model-dependent", -1e3, 1e3, "initial joint rates (same length as initial.q)"),
        str("initial.side", "right", {"right", "left"}, "biped3d support side of the first step"),
        integer("simulate.steps", 20, 1, 1e7, "number of steps for `simulate`"),
        num("simulate.sample_dt", "s", 0.005, 1e-6, 10, "trajectory sampling interval (model time units)"),
        str("integrator.method", "adams", {"adams", "bdf", "erk"},
            "CVODES Adams or BDF, or ARKODE explicit Runge-Kutta (Fehlberg 8(7)); Jacobians always use CVODES"),
        num("integrator.rtol", "-", 1e-10, 1e-14, 1e-2, "relative tolerance"),
        num("integrator.atol", "-", 1e-10, 1e-16, 1e-2, "absolute tolerance"),
        integer("integrator.max_steps", 200000, 10, 1e9, "CVODES step limit per mode"),
        num("falls.min_hip_height", "m", 0.5, 0.0, 100, "a hip below this height is a fall (planar: leg lengths)"),
        num("falls.max_roll", "rad", 0.6, 1e-3, 1.6, "biped3d: |q1| beyond this is a sideways fall"),
        num("falls.max_step_time", "s", 3.0, 1e-3, 1e4,
            "no heel strike within this step time is a fall (simplest_walker: dimensionless, default 20)"),
        str("section.map", "auto", {"auto", "step", "stride"},
            "return map: step (step map composed with the mirror) or stride (two steps); auto: step for "
            "planar models, stride for biped3d"),
        integer("section.period", 1, 1, 64, "k of the k-fold map (period-k gaits)"),
    };
    for (ParamSpec& p : t)
      if (p.key == "initial.q" || p.key == "initial.qd" || p.key == "control.empirical_roll.coefficients")
        p.has_default = false;
    return t;
  }();
  return table;
}

const ParamSpec* find_parameter(const std::string& key) {
  for (const ParamSpec& p : parameter_table())
    if (p.key == key) return &p;
  return nullptr;
}

namespace {
size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}
}  // namespace

std::string nearest_parameter(const std::string& key) {
  std::string best;
  size_t best_d = SIZE_MAX;
  for (const ParamSpec& p : parameter_table()) {
    // compare with the whole key and with its last component, so 'slop' finds ground.slope
    const std::string last = p.key.substr(p.key.rfind('.') + 1);
    const size_t d = std::min(edit_distance(key, p.key), edit_distance(key, last) + 1);
    if (d < best_d) {
      best_d = d;
      best = p.key;
    }
  }
  return best;
}

std::string parameter_table_markdown() {
  std::ostringstream o;
  o << "| key | units | default | bounds / choices | meaning |\n|---|---|---|---|---|\n";
  for (const ParamSpec& p : parameter_table()) {
    std::string bounds;
    if (!p.choices.empty()) {
      for (size_t i = 0; i < p.choices.size(); ++i) bounds += (i ? ", " : "") + p.choices[i];
    } else if (p.type == ParamType::kNumber || p.type == ParamType::kInteger || p.type == ParamType::kVector) {
      std::ostringstream b;
      b << "[" << p.min << ", " << p.max << "]";
      bounds = b.str();
    }
    o << "| `" << p.key << "` | " << p.units << " | " << p.default_text << " | " << bounds << " | " << p.doc
      << " |\n";
  }
  return o.str();
}

}  // namespace stridemap
