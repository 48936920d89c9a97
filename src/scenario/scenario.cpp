// Config -> Scenario (see the header). Default initial states are documented in docs/config.md.
#include "stridemap/scenario/scenario.hpp"

#include "stridemap/scenario/integrator_options.hpp"
#include "stridemap/scenario/model_options.hpp"
#include "stridemap/scenario/runtime_models.hpp"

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

FallLimits fall_limits_from_config(const Config& c) {
  FallLimits falls;
  falls.min_hip_height = c.number("falls.min_hip_height");
  falls.max_roll = c.number("falls.max_roll");
  falls.max_step_time = c.number("falls.max_step_time");
  return falls;
}

Scenario build_scenario(const Config& c) {
  Scenario s;
  s.config = c;
  const ModelOptions model = ModelOptions::from_config(c);
  s.model_type = model.type;
  const ModelInfo& info = model_info(model.type);
  const FallLimits falls = fall_limits_from_config(c);
  s.integrator = integrator_options_from_config(c);
  s.steps = c.integer("simulate.steps");
  s.sample_dt = c.number("simulate.sample_dt");
  s.period = static_cast<int>(c.integer("section.period"));
  const std::string map = c.string("section.map");
  s.map = map == "auto" ? (info.has_support_side ? "stride" : "step") : map;

  if (!info.has_controller) {
    const std::string controlled = model_names_where(&ModelInfo::has_controller);
    if (!c.string_list("control.terms").empty())
      throw ConfigError("control.terms: the control terms act on " + controlled + " only (model.type is " +
                        s.model_type + ")");
    for (const std::string& key : c.keys())
      if (key.rfind("control.", 0) == 0)
        throw ConfigError(key + ": the controller acts on " + controlled + " only (model.type is " + s.model_type + ")");
    if (c.controller())
      throw ConfigError("controller: a controller function acts on " + controlled + " only (model.type is " +
                        s.model_type + ")");
    for (const char* key : {"disturbance.plant.mass_scale", "disturbance.plant.length_scale", "disturbance.torque.limit",
                            "disturbance.torque.noise_sd", "disturbance.sensor.q_sd", "disturbance.sensor.qd_sd"})
      if (c.has(key))
        throw ConfigError(std::string(key) + ": acts on " + controlled + "'s controller only (model.type is " +
                          s.model_type + ")");
  }
  SystemSetup setup;
  if (const RuntimeModel* m = runtime_model(model.type)) {
    m->build(c, falls, setup);  // its system is built where its type is known (runtime_models.hpp)
  } else {
    with_model(model.type, [&](auto tag) {
      using System = typename decltype(tag)::type;
      s.system = System::build(c, falls, setup);
    });
  }
  s.x0 = setup.x0;
  s.mode0 = setup.mode0;
  s.control_description = setup.control_description;
  if (c.has("initial.side") && !info.has_support_side)
    throw ConfigError("initial.side: only " + model_names_where(&ModelInfo::has_support_side) + " has a support side");
  return s;
}

}  // namespace stridemap
