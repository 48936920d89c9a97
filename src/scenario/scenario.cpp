// Config -> Scenario (see the header). Default initial states are documented in docs/config.md.
#include "stridemap/scenario/scenario.hpp"

#include "stridemap/scenario/integrator_options.hpp"
#include "stridemap/scenario/model_options.hpp"

namespace stridemap {

KeyGroup scenario_keys() {
  return {
        without_default(vector_key("initial.q", "rad", "model-dependent", -10, 10,
            "initial joint angles just after a heel strike (biped3d: 3, planar: 2 values)")),
        without_default(vector_key("initial.qd", "rad/s", "model-dependent", -1e3, 1e3, "initial joint rates (same length as initial.q)")),
        string_key("initial.side", "right", {"right", "left"}, "biped3d support side of the first step"),
        integer_key("simulate.steps", 20, 1, 1e7, "number of steps for `simulate`"),
        number_key("simulate.sample_dt", "s", 0.005, 1e-6, 10, "trajectory sampling interval (model time units)"),
        number_key("falls.min_hip_height", "m", 0.5, 0.0, 100, "a hip below this height is a fall (planar: leg lengths)"),
        number_key("falls.max_roll", "rad", 0.6, 1e-3, 1.6, "biped3d: |q1| beyond this is a sideways fall"),
        number_key("falls.max_step_time", "s", 3.0, 1e-3, 1e4,
            "no heel strike within this step time is a fall (simplest_walker: dimensionless, default 20)"),
        string_key("section.map", "auto", {"auto", "step", "stride"},
            "return map: step (step map composed with the mirror) or stride (two steps); auto: step for "
            "planar models, stride for biped3d"),
        integer_key("section.period", 1, 1, 64, "k of the k-fold map (period-k gaits)"),
        vector_key("disturbance.plant.mass_scale", "-", "[1, 1, 1]", 0.01, 100,
            "biped3d model mismatch: plant masses m1, m2, m3 as multiples of model.m*; the controller keeps model.m*"),
        vector_key("disturbance.plant.length_scale", "-", "[1, 1, 1]", 0.01, 100,
            "biped3d model mismatch: plant lengths l1, l2, l3 as multiples of model.l* (l1 and l3 alike)"),
        vector_key("disturbance.torque.limit", "N m", "none", 0.0, 1e7,
            "biped3d actuator saturation: |tau| limits of ankle roll, ankle pitch, hip (a locked hip is not limited)"),
  };
}

std::vector<KeyGroup> scenario_key_groups() {
  return {model_keys(), control_keys(), integrator_keys(), scenario_keys()};
}

Scenario build_scenario(const Config& c) {
  Scenario s;
  s.config = c;
  const ModelOptions model = ModelOptions::from_config(c);
  s.model_type = model.type;
  FallLimits falls;
  falls.min_hip_height = c.number("falls.min_hip_height");
  falls.max_roll = c.number("falls.max_roll");
  falls.max_step_time = c.number("falls.max_step_time");
  const double slope = model.slope;
  s.integrator = integrator_options_from_config(c);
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
    const Biped3dParams& p = model.biped3d;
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
    s.control_description = control_description(ctl);
  } else {
    if (!c.string_list("control.terms").empty())
      throw ConfigError("control.terms: the control terms act on biped3d only (model.type is " + s.model_type + ")");
    for (const std::string& key : c.keys())
      if (key.rfind("control.", 0) == 0)
        throw ConfigError(key + ": the controller acts on biped3d only (model.type is " + s.model_type + ")");
    for (const char* key : {"disturbance.plant.mass_scale", "disturbance.plant.length_scale", "disturbance.torque.limit",
                            "disturbance.torque.noise_sd", "disturbance.sensor.q_sd", "disturbance.sensor.qd_sd"})
      if (c.has(key))
        throw ConfigError(std::string(key) + ": acts on biped3d's controller only (model.type is " + s.model_type + ")");
    if (s.model_type == "compass_gait") {
      s.system = CompassGaitSystem(CompassGait(model.compass_gait, slope), falls);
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
