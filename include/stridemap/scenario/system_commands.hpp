// What `simulate`, `model`, `impact` and `report` run on a scenario's system, as values that do not
// name its type: the walk (report/walk_report.hpp), the system's describe and impact_report
// (hybrid/walker_traits.hpp) and the points its drawing uses. system_commands<System>() is the one
// template that makes them; the library instantiates it for the shipped walkers (scenario_commands,
// src/scenario/system_commands.cpp) and a walker registered at run time instantiates it in the user's
// program (register_walker, stridemap/register_walker.hpp), so these commands work for any walker.
// Not on the hot path: one std::function call per command, the walk's simulator is the template.
#pragma once

#include <Eigen/Dense>
#include <cmath>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "stridemap/control/controller.hpp"  // acting_terms_by_channel
#include "stridemap/hybrid/walk.hpp"
#include "stridemap/report/eigen_json.hpp"
#include "stridemap/report/walk_report.hpp"
#include "stridemap/scenario/runtime_models.hpp"

namespace stridemap {

// One step of a walk as summary.json's "steps" entry (report/walk_report.hpp).
template <int N>
nlohmann::json step_json(const StepResult<N>& s, long index) {
  nlohmann::json j;
  j["step"] = index;
  j["outcome"] = outcome_name(s.outcome);
  if (!s.detail.empty()) j["detail"] = s.detail;
  j["side"] = side_name(s.mode_start.side);
  j["duration"] = s.duration;
  j["step_length"] = s.step_length;
  j["lock_time"] = s.lock_time;
  j["legs_pass_time"] = s.arm_time;
  j["ef_denominator_crossings"] = s.counter_crossings;
  j["x_start"] = vector_json(s.x_start);
  j["x_minus"] = vector_json(s.x_minus);
  if (s.outcome == Outcome::kWalking) {
    j["x_plus"] = vector_json(s.x_plus);
    j["impulse"] = vector_json(s.impulse);
    j["kinetic_energy_loss"] = s.kinetic_energy_loss;
  }
  j["rhs_evaluations"] = s.stats.rhs_evals;
  return j;
}

// A step's disturbance in summary.json (src/report/walk_report.cpp).
nlohmann::json disturbance_json(const StepDisturbance& d);

// The walk of `stridemap simulate` on `system` (ConfigWalk::run): `disturb(k)` gives step k's
// disturbance (or nullptr) and records it in `applied`; `disturbances` is the config's section or null.
template <class System>
WalkReport walk_report_of(const System& system, const Scenario& sc, long steps, bool record,
                          const std::string& config_label, const SampleDisturbances* disturbances,
                          const std::vector<StepDisturbance>& applied,
                          const std::function<const StepDisturbance*(long)>& disturb) {
  constexpr int N = System::N;
  WalkReport out;
  nlohmann::json& report = out.summary;
  HybridSimulator<System> sim(system, sc.integrator);
  TrajectoryRecorder rec;
  rec.dt = sc.sample_dt;
  const typename System::State x0 = sc.x0;
  const WalkResult<N> w = walk(sim, x0, sc.mode0, steps, record ? &rec : nullptr, disturb);
  report["model"] = sc.model_type;
  report["control"] = sc.control_description;
  report["config"] = config_label;
  report["coordinates"] = System::coordinate_names();
  report["steps_requested"] = steps;
  report["steps_completed"] = w.steps_completed;
  report["outcome"] = outcome_name(w.outcome);
  if (!w.detail.empty()) report["detail"] = w.detail;
  nlohmann::json sj = nlohmann::json::array();
  std::ostringstream sc_csv;
  sc_csv.precision(12);
  sc_csv << "step,side,outcome,duration,step_length,lock_time,ef_denominator_crossings";
  for (const auto& c : System::coordinate_names()) sc_csv << "," << c << "_plus";
  if (disturbances) sc_csv << ",ground_height,slope_offset,push_applied";
  sc_csv << "\n";
  long total_rhs = 0;
  for (size_t k = 0; k < w.steps.size(); ++k) {
    const auto& s = w.steps[k];
    sj.push_back(step_json(s, long(k)));
    if (disturbances) {
      sj.back()["disturbance"] = disturbance_json(applied[k]);
      sj.back()["push_applied"] = s.push_applied;
    }
    total_rhs += s.stats.rhs_evals;
    sc_csv << k << "," << side_name(s.mode_start.side) << "," << outcome_name(s.outcome) << "," << s.duration << ","
           << s.step_length << "," << s.lock_time << "," << s.counter_crossings;
    for (int i = 0; i < N; ++i) sc_csv << "," << (s.outcome == Outcome::kWalking ? s.x_plus[i] : NAN);
    if (disturbances)
      sc_csv << "," << applied[k].ground_height << "," << applied[k].slope_offset << "," << (s.push_applied ? 1 : 0);
    sc_csv << "\n";
  }
  report["steps"] = sj;
  if (disturbances) {
    const DisturbanceSpec& d = disturbances->spec();
    report["disturbed"] = {{"sample", 0}, {"seed", d.seed}};
    if (d.push.active()) report["disturbed"]["push_time"] = d.push.time();
  }
  report["rhs_evaluations"] = total_rhs;
  // settling: change of the post-impact state between the last two same-side steps
  if (w.steps_completed >= 3) {
    const auto& a = w.steps[w.steps_completed - 1].x_plus;
    const auto& b = w.steps[w.steps_completed - 3].x_plus;
    report["last_stride_change"] = (a - b).norm();
  }
  out.columns = std::move(rec.columns);
  out.rows = std::move(rec.rows);
  out.steps_csv = sc_csv.str();
  return out;
}

// The commands of one scenario's system (its type captured inside).
struct SystemCommands {
  bool spatial = false;  // positions in 3D (a walker with a support side to either hand)
  std::function<WalkReport(long steps, bool record, const std::string& config_label, const SampleDisturbances*,
                           const std::vector<StepDisturbance>& applied,
                           const std::function<const StepDisturbance*(long)>& disturb)>
      walk;
  std::function<void(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, int side, nlohmann::json&)> describe;
  std::function<void(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, int side, bool inverse, nlohmann::json&)>
      impact_report;
  std::function<DrawnBodies(const Eigen::VectorXd& q, int side)> drawn_bodies;
  // the recorded torque channels that carry a term of the controller, each named by its terms
  // ({"column": "tau_user", "terms": ["pd"]}; `stridemap report`'s torque panels)
  nlohmann::json torque_channels = nlohmann::json::array();
};

template <class System>
SystemCommands system_commands(const Scenario& sc) {
  const auto system = std::make_shared<const System>(scenario_system<System>(sc));
  SystemCommands c;
  c.spatial = System::has_support_side;
  c.walk = [system, &sc](long steps, bool record, const std::string& label, const SampleDisturbances* disturbances,
                         const std::vector<StepDisturbance>& applied,
                         const std::function<const StepDisturbance*(long)>& disturb) {
    return walk_report_of(*system, sc, steps, record, label, disturbances, applied, disturb);
  };
  c.describe = [system](const Eigen::VectorXd& q, const Eigen::VectorXd& qd, int side, nlohmann::json& j) {
    system->describe(q, qd, side, j);
  };
  c.impact_report = [system](const Eigen::VectorXd& q, const Eigen::VectorXd& qd, int side, bool inverse,
                             nlohmann::json& j) { system->impact_report(q, qd, side, inverse, j); };
  c.drawn_bodies = [system](const Eigen::VectorXd& q, int side) { return system->drawn_bodies(q, side); };
  if constexpr (System::has_controller) {
    const auto names = acting_terms_by_channel(system->control());
    for (int channel = 0; channel < kTorqueChannels; ++channel)
      if (!names[channel].empty())
        c.torque_channels.push_back({{"column", torque_channel_prefix(channel)}, {"terms", names[channel]}});
  }
  return c;
}

// The commands of the scenario's system, shipped or registered at run time. `sc` must outlive them.
SystemCommands scenario_commands(const Scenario& sc);

}  // namespace stridemap
