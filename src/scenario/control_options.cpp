// The controller's keys and build_biped3d_control (scenario/control_options.hpp): the paper's terms,
// Eqs. (7), (9), (13)-(21), (26)-(30).
#include "stridemap/scenario/control_options.hpp"

#include <algorithm>
#include <utility>

namespace stridemap {

KeyGroup control_keys() {
  return {
        string_list_key("control.terms", "[]",
                        {"decoupling", "gravity", "energy_feedback", "hip_lock", "spline_roll", "empirical_roll", "lc"},
                  "biped3d control terms; 'lc' = decoupling + gravity + energy_feedback + hip_lock (Eq. 30)"),
        number_key("control.energy_feedback.zeta", "1/s", 10.0, 0.0, 1e4, "energy feedback gain zeta, Eq. (13)"),
        number_key("control.energy_feedback.mu", "-", -1.0, -100, 100, "torque ratio tau2 = mu tau3, Eq. (16)"),
        number_key("control.energy_feedback.virtual_slope", "rad", 0.02, -0.5, 0.5, "virtual slope phi of Eqs. (10)-(17)"),
        number_key("control.energy_feedback.E0", "J", 0.0, -1e6, 1e6,
            "desired pitch-plane energy at r_Cx = 0, Eq. (12); potential measured from the stance foot"),
        number_key("control.energy_feedback.eps", "rad/s", 0.01, 1e-9, 10,
            "regularisation of the Eq. (17) denominator den, acting only where |den| < 3 eps (exactly num/den beyond; C^2 blend, docs/conventions.md)"),
        number_key("control.spline_roll.q1_start", "rad", 0.0, -1, 1, "roll reference at t = 0 (Eq. 26, right support)"),
        number_key("control.spline_roll.qd1_start", "rad/s", -0.51, -10, 10, "roll reference rate at t = 0"),
        number_key("control.spline_roll.q1_end", "rad", 0.0, -1, 1, "roll reference at t = t_f"),
        number_key("control.spline_roll.qd1_end", "rad/s", 0.63, -10, 10, "roll reference rate at t = t_f"),
        number_key("control.spline_roll.duration", "s", 0.725, 1e-3, 100, "t_f, the spline's duration"),
        number_key("control.spline_roll.kp_rate", "N m/(rad s)", 1000.0, 0.0, 1e7, "k_p(t) = kp_rate t, Eq. (27)"),
        number_key("control.spline_roll.kd_rate", "N m s/(rad s)", 1000.0, 0.0, 1e7, "k_d(t) = kd_rate t, Eq. (27)"),
        number_key("control.empirical_roll.k", "N m/J", 3000.0, 0.0, 1e8, "gain k of Eq. (29)"),
        number_key("control.empirical_roll.sign", "-", 1.0, -1.0, 1.0, "torque sign for right support (+1 or -1)"),
        without_default(vector_key("control.empirical_roll.coefficients", "J", "Eq. (28), ascending powers", -1e9, 1e9,
            "the 7 coefficients of E_{d-f}(r_Cx), constant term first")),
  };
}

namespace {
bool contains(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}
}  // namespace

Biped3dControl build_biped3d_control(const Config& c) {
  Biped3dControl ctl;
  const std::vector<std::string> terms = c.string_list("control.terms");
  const bool lc = contains(terms, "lc");
  ctl.decoupling = lc || contains(terms, "decoupling");
  ctl.gravity = lc || contains(terms, "gravity");
  ctl.energy_feedback = lc || contains(terms, "energy_feedback");
  ctl.hip_lock = lc || contains(terms, "hip_lock");
  ctl.spline_roll = contains(terms, "spline_roll");
  ctl.empirical_roll = contains(terms, "empirical_roll");
  ctl.ef.zeta = c.number("control.energy_feedback.zeta");
  ctl.ef.mu = c.number("control.energy_feedback.mu");
  ctl.ef.virtual_slope = c.number("control.energy_feedback.virtual_slope");
  ctl.ef.E0 = c.number("control.energy_feedback.E0");
  ctl.ef.eps = c.number("control.energy_feedback.eps");
  SplineRollParams sp;
  sp.q1_start = c.number("control.spline_roll.q1_start");
  sp.qd1_start = c.number("control.spline_roll.qd1_start");
  sp.q1_end = c.number("control.spline_roll.q1_end");
  sp.qd1_end = c.number("control.spline_roll.qd1_end");
  sp.duration = c.number("control.spline_roll.duration");
  sp.kp_rate = c.number("control.spline_roll.kp_rate");
  sp.kd_rate = c.number("control.spline_roll.kd_rate");
  ctl.spline.set(sp);
  ctl.emp.k = c.number("control.empirical_roll.k");
  ctl.emp.sign = c.number("control.empirical_roll.sign");
  if (ctl.emp.sign != 1.0 && ctl.emp.sign != -1.0)
    throw ConfigError("control.empirical_roll.sign: must be +1 or -1");
  if (auto v = c.optional_vector("control.empirical_roll.coefficients", 7))
    std::copy(v->begin(), v->end(), ctl.emp.coefficients.begin());
  if (ctl.spline_roll && ctl.empirical_roll)
    throw ConfigError("control.terms: choose one roll law, spline_roll or empirical_roll, not both");
  return ctl;
}

std::string control_description(const Biped3dControl& ctl) {
  std::string d;
  for (auto [on, name] : {std::pair{ctl.decoupling, "decoupling"}, {ctl.gravity, "gravity"},
                          {ctl.energy_feedback, "energy_feedback"}, {ctl.hip_lock, "hip_lock"},
                          {ctl.spline_roll, "spline_roll"}, {ctl.empirical_roll, "empirical_roll"}})
    if (on) d += (d.empty() ? "" : " + ") + std::string(name);
  return d.empty() ? "passive" : d;
}

}  // namespace stridemap
