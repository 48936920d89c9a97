// The walk of `stridemap simulate` and its report (report/walk_report.hpp).
#include "stridemap/report/walk_report.hpp"

#include <cmath>
#include <functional>
#include <sstream>

#include "stridemap/returnmap/compute_budget.hpp"
#include "stridemap/robustness/walker.hpp"
#include "stridemap/scenario/system_commands.hpp"

namespace stridemap {

using nlohmann::json;

json disturbance_json(const StepDisturbance& d) {
  json j;
  j["ground_height"] = d.ground_height;
  j["slope_offset"] = d.slope_offset;
  if (d.push) {
    j["push_time"] = d.push_time;
    j["push_impulse"] = {d.push_impulse[0], d.push_impulse[1], d.push_impulse[2]};
  }
  if (d.controller_noise) {
    j["torque_offset"] = {d.torque_offset[0], d.torque_offset[1], d.torque_offset[2]};
    j["q_offset"] = {d.q_offset[0], d.q_offset[1], d.q_offset[2]};
    j["qd_offset"] = {d.qd_offset[0], d.qd_offset[1], d.qd_offset[2]};
  }
  return j;
}

namespace {

// The step disturbances of the config's section (sample 0), or none.
std::unique_ptr<SampleDisturbances> step_disturbances(const Config& config) {
  DisturbanceSpec spec = disturbance_spec(config);
  if (!spec.any()) return nullptr;
  if (spec.push.active() && spec.push.phase > 0.0 && spec.push.nominal_step_time <= 0.0) {
    try {
      resolve_push_time(spec, find_gait_reference(config, config.string("robustness.start") == "cycle"));
    } catch (const std::runtime_error& e) {
      throw ConfigError(std::string("disturbance.push.nominal_step_time: 0 refers the push phase to the reference "
                                    "gait's step time, which cannot be found (") +
                        e.what() + "); set it");
    }
  }
  return std::make_unique<SampleDisturbances>(spec, 0);
}

}  // namespace

ConfigWalk::ConfigWalk(const Config& config, long steps)
    : scenario_(build_scenario(config)),
      steps_(steps > 0 ? steps : scenario_.steps),
      disturbances_(step_disturbances(config)) {}

WalkReport ConfigWalk::run(const std::string& config_label, bool record) {
  const Scenario& sc = scenario_;
  const long steps = steps_;
  const SampleDisturbances* disturbances = disturbances_.get();
  std::vector<StepDisturbance> applied;
  // Called before every step: Ctrl-C in the Python module is checked there (the walk evaluates no
  // map); no disturbance is a null one, as without the callback.
  const std::function<const StepDisturbance*(long)> disturb = [&](long k) -> const StepDisturbance* {
    check_cancellation();
    if (!disturbances_) return nullptr;
    applied.push_back(disturbances_->step(k));
    return &applied.back();
  };
  applied.reserve(static_cast<size_t>(steps));  // pointers into it stay valid
  return scenario_commands(sc).walk(steps, record, config_label, disturbances, applied, disturb);
}

}  // namespace stridemap
