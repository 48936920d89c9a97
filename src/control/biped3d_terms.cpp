// The keys of the paper's parametrised terms (control/biped3d_terms.hpp), each declared next to the
// from_config that reads it: Eqs. (13)-(18), (26)-(27), (28)-(29).
#include "stridemap/control/biped3d_terms.hpp"

#include <algorithm>

namespace stridemap {

KeyGroup EnergyFeedbackTerm::keys() {
  return {
      number_key("control.energy_feedback.zeta", "1/s", 10.0, 0.0, 1e4, "energy feedback gain zeta, Eq. (13)"),
      number_key("control.energy_feedback.mu", "-", -1.0, -100, 100, "torque ratio tau2 = mu tau3, Eq. (16)"),
      number_key("control.energy_feedback.virtual_slope", "rad", 0.02, -0.5, 0.5, "virtual slope phi of Eqs. (10)-(17)"),
      number_key("control.energy_feedback.E0", "J", 0.0, -1e6, 1e6,
                 "desired pitch-plane energy at r_Cx = 0, Eq. (12); potential measured from the stance foot"),
      number_key("control.energy_feedback.eps", "rad/s", 0.01, 1e-9, 10,
                 "regularisation of the Eq. (17) denominator den, acting only where |den| < 3 eps (exactly num/den "
                 "beyond; C^2 blend, docs/conventions.md)"),
  };
}

EnergyFeedbackTerm EnergyFeedbackTerm::from_config(const Config& c) {
  EnergyFeedbackTerm t;
  t.params.zeta = c.number("control.energy_feedback.zeta");
  t.params.mu = c.number("control.energy_feedback.mu");
  t.params.set_virtual_slope(c.number("control.energy_feedback.virtual_slope"));
  t.params.E0 = c.number("control.energy_feedback.E0");
  t.params.eps = c.number("control.energy_feedback.eps");
  return t;
}

KeyGroup SplineRollTerm::keys() {
  return {
      number_key("control.spline_roll.q1_start", "rad", 0.0, -1, 1, "roll reference at t = 0 (Eq. 26, right support)"),
      number_key("control.spline_roll.qd1_start", "rad/s", -0.51, -10, 10, "roll reference rate at t = 0"),
      number_key("control.spline_roll.q1_end", "rad", 0.0, -1, 1, "roll reference at t = t_f"),
      number_key("control.spline_roll.qd1_end", "rad/s", 0.63, -10, 10, "roll reference rate at t = t_f"),
      number_key("control.spline_roll.duration", "s", 0.725, 1e-3, 100, "t_f, the spline's duration"),
      number_key("control.spline_roll.kp_rate", "N m/(rad s)", 1000.0, 0.0, 1e7, "k_p(t) = kp_rate t, Eq. (27)"),
      number_key("control.spline_roll.kd_rate", "N m s/(rad s)", 1000.0, 0.0, 1e7, "k_d(t) = kd_rate t, Eq. (27)"),
  };
}

SplineRollTerm SplineRollTerm::from_config(const Config& c) {
  SplineRollParams sp;
  sp.q1_start = c.number("control.spline_roll.q1_start");
  sp.qd1_start = c.number("control.spline_roll.qd1_start");
  sp.q1_end = c.number("control.spline_roll.q1_end");
  sp.qd1_end = c.number("control.spline_roll.qd1_end");
  sp.duration = c.number("control.spline_roll.duration");
  sp.kp_rate = c.number("control.spline_roll.kp_rate");
  sp.kd_rate = c.number("control.spline_roll.kd_rate");
  SplineRollTerm t;
  t.reference.set(sp);
  return t;
}

KeyGroup EmpiricalRollTerm::keys() {
  return {
      number_key("control.empirical_roll.k", "N m/J", 3000.0, 0.0, 1e8, "gain k of Eq. (29)"),
      number_key("control.empirical_roll.sign", "-", 1.0, -1.0, 1.0, "torque sign for right support (+1 or -1)"),
      without_default(vector_key("control.empirical_roll.coefficients", "J", "Eq. (28), ascending powers", -1e9, 1e9,
                                 "the 7 coefficients of E_{d-f}(r_Cx), constant term first")),
  };
}

EmpiricalRollTerm EmpiricalRollTerm::from_config(const Config& c) {
  EmpiricalRollTerm t;
  t.params.k = c.number("control.empirical_roll.k");
  t.params.sign = c.number("control.empirical_roll.sign");
  if (t.params.sign != 1.0 && t.params.sign != -1.0) throw ConfigError("control.empirical_roll.sign: must be +1 or -1");
  if (auto v = c.optional_vector("control.empirical_roll.coefficients", 7))
    std::copy(v->begin(), v->end(), t.params.coefficients.begin());
  return t;
}

}  // namespace stridemap
