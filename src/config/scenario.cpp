// Config -> Scenario (see the header). Default initial states are documented in docs/config.md.
#include "stridemap/config/scenario.hpp"

#include <algorithm>
#include <cmath>

namespace stridemap {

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

Scenario build_scenario(const Config& c) {
  Scenario s;
  s.config = c;
  s.model_type = c.string("model.type");
  FallLimits falls;
  falls.min_hip_height = c.number("falls.min_hip_height");
  falls.max_roll = c.number("falls.max_roll");
  falls.max_step_time = c.number("falls.max_step_time");
  const double slope = c.number("ground.slope");
  const std::string method = c.string("integrator.method");
  s.integrator.method = method == "bdf"            ? IntegratorMethod::kBDF
                        : method == "erk"          ? IntegratorMethod::kERK
                        : method == "adams"        ? IntegratorMethod::kAdams
                                                   : IntegratorMethod::kAdamsInline;
  s.integrator.rtol = c.number("integrator.rtol");
  s.integrator.atol = c.number("integrator.atol");
  s.integrator.max_steps = c.integer("integrator.max_steps");
  s.steps = c.integer("simulate.steps");
  s.sample_dt = c.number("simulate.sample_dt");
  s.period = static_cast<int>(c.integer("section.period"));
  const std::string map = c.string("section.map");
  s.map = map == "auto" ? (s.model_type == "biped3d" ? "stride" : "step") : map;

  auto initial = [&](size_t nq, const std::vector<double>& q_def, const std::vector<double>& qd_def) {
    const std::vector<double> q = c.optional_vector("initial.q", nq).value_or(q_def);
    const std::vector<double> qd = c.optional_vector("initial.qd", nq).value_or(qd_def);
    s.x0.resize(2 * nq);
    for (size_t i = 0; i < nq; ++i) {
      s.x0[i] = q[i];
      s.x0[nq + i] = qd[i];
    }
  };

  if (s.model_type == "biped3d") {
    Biped3dParams p;
    p.m1 = c.number("model.m1");
    p.m2 = c.number("model.m2");
    p.m3 = c.number("model.m3");
    p.l1 = c.number("model.l1");
    p.l2 = c.number("model.l2");
    p.l3 = c.number("model.l3");
    p.g = c.number("model.g");
    if (std::abs(p.l1 - p.l3) > 1e-12)
      throw ConfigError("model.l3: must equal model.l1 (" + std::to_string(p.l1) +
                        "): with unequal legs the relabelled walker does not stand on flat ground after heel strike");
    const Biped3dControl ctl = build_biped3d_control(c);
    // Model mismatch (disturbance.plant.*): the plant is scaled, the controller keeps the model.* values.
    Biped3dParams plant = p;
    const std::vector<double> ms = c.optional_vector("disturbance.plant.mass_scale", 3).value_or(std::vector<double>{1, 1, 1});
    const std::vector<double> ls = c.optional_vector("disturbance.plant.length_scale", 3).value_or(std::vector<double>{1, 1, 1});
    if (ls[0] != ls[2])
      throw ConfigError("disturbance.plant.length_scale: l1 and l3 must be scaled alike (heel strike on flat ground)");
    plant.m1 *= ms[0];
    plant.m2 *= ms[1];
    plant.m3 *= ms[2];
    plant.l1 *= ls[0];
    plant.l2 *= ls[1];
    plant.l3 *= ls[2];
    Biped3dSystem sys(Biped3d(plant, slope), ctl, falls);
    const bool mismatch = ms != std::vector<double>{1, 1, 1} || ls != std::vector<double>{1, 1, 1};
    if (mismatch) sys.set_controller_model(Biped3d(p, slope));
    if (auto lim = c.optional_vector("disturbance.torque.limit", 3)) sys.set_torque_limits(Eigen::Vector3d((*lim)[0], (*lim)[1], (*lim)[2]));
    s.system = sys;
    initial(3, {0.0, -0.19, 0.38}, {-0.51, 0.86, -0.4});
    s.mode0.side = c.string("initial.side") == "left" ? -1 : 1;
    std::string d;
    for (auto [on, name] : {std::pair{ctl.decoupling, "decoupling"}, {ctl.gravity, "gravity"},
                            {ctl.energy_feedback, "energy_feedback"}, {ctl.hip_lock, "hip_lock"},
                            {ctl.spline_roll, "spline_roll"}, {ctl.empirical_roll, "empirical_roll"}})
      if (on) d += (d.empty() ? "" : " + ") + std::string(name);
    s.control_description = d.empty() ? "passive" : d;
  } else {
    if (!c.string_list("control.terms").empty())
      throw ConfigError("control.terms: the control terms act on biped3d only (model.type is " + s.model_type + ")");
    for (const char* key : {"disturbance.plant.mass_scale", "disturbance.plant.length_scale", "disturbance.torque.limit",
                            "disturbance.torque.noise_sd", "disturbance.sensor.q_sd", "disturbance.sensor.qd_sd"})
      if (c.has(key))
        throw ConfigError(std::string(key) + ": acts on biped3d's controller only (model.type is " + s.model_type + ")");
    if (s.model_type == "compass_gait") {
      CompassGaitParams p;
      p.m = c.number("model.leg_mass");
      p.mh = c.number("model.hip_mass");
      p.a = c.number("model.a");
      p.b = c.number("model.b");
      p.g = c.number("model.g");
      if (p.a + p.b <= 0.0) throw ConfigError("model.a: leg length a + b must be positive");
      s.system = CompassGaitSystem(CompassGait(p, slope), falls);
      initial(2, {-0.2, 0.4}, {1.0, -0.5});
    } else {
      if (!c.has("falls.max_step_time")) falls.max_step_time = 20.0;
      if (!c.has("falls.min_hip_height")) falls.min_hip_height = 0.5;
      s.system = SimplestWalkerSystem(SimplestWalker(slope), falls);
      initial(2, {0.2003, 0.4006}, {-0.1998, -0.0158});
    }
    s.control_description = "passive";
  }
  if (c.has("initial.side") && s.model_type != "biped3d")
    throw ConfigError("initial.side: only biped3d has a support side");
  return s;
}

}  // namespace stridemap
