// The robustness measures' options (measure_options.hpp): each struct's keys, then its from_config.
#include "measure_options.hpp"

#include "stridemap/config/keys.hpp"
#include "stridemap/robustness/measures.hpp"

namespace stridemap {

KeyGroup shared_measure_keys() {
  return {
        integer_key("robustness.steps", 20, 1, 1e7,
            "steps a walk must complete to survive (survival, recovery, push_map, push_limit, basin)"),
        integer_key("robustness.samples", 1, 1, 1e8, "survival, recovery: number of samples, each with its own random streams"),
        string_key("robustness.start", "cycle", {"cycle", "initial"},
            "walks start on the limit cycle found from initial.q, initial.qd, or at that initial state itself"),
        vector_key("robustness.phases", "-", "[0.1, 0.3, 0.5, 0.7, 0.9]", 0.0, 0.99,
            "push phases (fractions of the nominal step time) of push_limit and push_map"),
        string_list_key("robustness.directions", "[forward, backward, left, right]",
                        {"forward", "backward", "left", "right", "up", "down", "configured"},
                  "push_limit directions; configured: disturbance.push.direction; planar models: no left, right"),
  };
}

KeyGroup push_limit_keys() {
  return {
        number_key("robustness.push_limit.start", "N s", 1.0, 1e-9, 1e5, "push_limit: first push tried, doubled until a fall"),
        number_key("robustness.push_limit.max", "N s", 1000.0, 1e-9, 1e6, "push_limit: largest push tried"),
        number_key("robustness.push_limit.rtol", "-", 0.002, 1e-9, 0.5,
            "push_limit: bisection ends when (fall - survived) <= rtol * fall"),
  };
}

KeyGroup push_map_keys() {
  return {
        vector_key("robustness.push_map.magnitudes", "N s", "[0, 5, 10, 15, 20, 25, 30]", 0.0, 1e6,
            "push_map: push magnitudes (along disturbance.push.direction), one map column each"),
  };
}

KeyGroup recovery_keys() {
  return {
        number_key("robustness.recovery.tolerance", "-", 1e-3, 1e-14, 10.0,
            "recovered: the post-impact state stays within this max-norm distance of the cycle's"),
  };
}

KeyGroup basin_keys() {
  return {
        string_list_key("robustness.basin.axes", "first two coordinates",
                        {"q1", "q2", "q3", "qd1", "qd2", "qd3", "q_stance", "q_hip", "qd_stance", "qd_hip", "theta", "phi",
                   "theta_dot", "phi_dot"},
                  "basin: the two coordinates (of model.type's) perturbed from the cycle's post-impact state"),
        vector_key("robustness.basin.range", "rad, rad/s", "[-0.05, 0.05, -0.2, 0.2]", -100, 100,
            "basin: perturbation ranges lo1, hi1, lo2, hi2 along the two axes"),
        integer_key("robustness.basin.cells", 21, 1, 10000, "basin: grid points per axis"),
  };
}

KeyGroup gsn_keys() {
  return {
        string_key("robustness.gsn.disturbance", "push", {"push", "height"},
            "gait sensitivity norm input: the configured push (direction, phase, step) or a landing height"),
        integer_key("robustness.gsn.steps", 40, 1, 1e5, "gait sensitivity norm: steps summed after the disturbance"),
        number_key("robustness.gsn.epsilon", "N s or m", 1e-4, 1e-12, 1.0,
            "gait sensitivity norm: size of the simulated disturbance that checks the linearisation"),
        number_key("robustness.gsn.fd_step", "-", 1e-6, 1e-12, 1e-2,
            "gait sensitivity norm: central-difference step for indicator gradients and the input vector"),
  };
}

}  // namespace stridemap

namespace stridemap::robustness_detail {

// Keys read only when given (their documented default is text, or the model's own) keep the
// struct's default.
SharedMeasureOptions SharedMeasureOptions::from_config(const Config& config) {
  SharedMeasureOptions o;
  o.steps = config.integer("robustness.steps");
  o.samples = config.integer("robustness.samples");
  o.start_on_cycle = config.string("robustness.start") == "cycle";
  if (config.has("robustness.phases")) o.phases = config.vector("robustness.phases");
  o.directions_given = config.has("robustness.directions");
  if (o.directions_given) o.directions = config.string_list("robustness.directions");
  return o;
}

RecoveryOptions RecoveryOptions::from_config(const Config& config) {
  return {config.number("robustness.recovery.tolerance")};
}

PushLimitOptions PushLimitOptions::from_config(const Config& config) {
  return {config.number("robustness.push_limit.start"), config.number("robustness.push_limit.max"),
          config.number("robustness.push_limit.rtol")};
}

PushMapOptions PushMapOptions::from_config(const Config& config) {
  PushMapOptions o;
  if (config.has("robustness.push_map.magnitudes")) o.magnitudes = config.vector("robustness.push_map.magnitudes");
  return o;
}

BasinOptions BasinOptions::from_config(const Config& config) {
  BasinOptions o;
  o.axes_given = config.has("robustness.basin.axes");
  if (o.axes_given) o.axes = config.string_list("robustness.basin.axes");
  if (config.has("robustness.basin.range")) o.range = config.vector("robustness.basin.range");
  o.cells = config.integer("robustness.basin.cells");
  return o;
}

GsnOptions GsnOptions::from_config(const Config& config) {
  return {config.string("robustness.gsn.disturbance"), config.integer("robustness.gsn.steps"),
          config.number("robustness.gsn.epsilon"), config.number("robustness.gsn.fd_step")};
}

}  // namespace stridemap::robustness_detail
