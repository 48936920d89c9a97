// `stridemap simulate`: walk a model for N steps from its configured initial state; report each step
// and the outcome (walked N steps, or fell at step k with the reason); optional CSV/JSON output.
#include <cstdio>
#include <iostream>
#include <sstream>

#include "cli_common.hpp"
#include "stridemap/hybrid/walk.hpp"

namespace stridemap::cli {

namespace {

template <int N>
json step_json(const StepResult<N>& s, long index) {
  json j;
  j["step"] = index;
  j["outcome"] = outcome_name(s.outcome);
  if (!s.detail.empty()) j["detail"] = s.detail;
  j["side"] = side_name(s.mode_start.side);
  j["duration"] = s.duration;
  j["step_length"] = s.step_length;
  j["lock_time"] = s.lock_time;
  j["legs_pass_time"] = s.arm_time;
  j["ef_denominator_crossings"] = s.counter_crossings;
  j["x_start"] = vec_json(s.x_start);
  j["x_minus"] = vec_json(s.x_minus);
  if (s.outcome == Outcome::kWalking) {
    j["x_plus"] = vec_json(s.x_plus);
    j["impulse"] = vec_json(s.impulse);
    j["kinetic_energy_loss"] = s.kinetic_energy_loss;
  }
  j["rhs_evaluations"] = s.stats.rhs_evals;
  return j;
}

std::string csv(const TrajectoryRecorder& rec) {
  std::ostringstream o;
  o.precision(12);
  for (size_t i = 0; i < rec.columns.size(); ++i) o << (i ? "," : "") << rec.columns[i];
  o << "\n";
  for (const auto& row : rec.rows) {
    for (size_t i = 0; i < row.size(); ++i) o << (i ? "," : "") << row[i];
    o << "\n";
  }
  return o.str();
}

}  // namespace

int run_simulate(const CommonOptions& o, long steps_opt, const std::string& out_dir) {
  const Scenario sc = build_scenario(load_config(o));
  const long steps = steps_opt > 0 ? steps_opt : sc.steps;
  if (steps_opt == 0) throw ConfigError("--steps: must be at least 1");
  json report;
  std::string traj_csv, steps_csv;
  std::visit(
      [&](const auto& system) {
        using System = std::decay_t<decltype(system)>;
        constexpr int N = System::N;
        HybridSimulator<System> sim(system, sc.integrator);
        TrajectoryRecorder rec;
        rec.dt = sc.sample_dt;
        const typename System::State x0 = sc.x0;
        const WalkResult<N> w = walk(sim, x0, sc.mode0, steps, out_dir.empty() ? nullptr : &rec);
        report["model"] = sc.model_type;
        report["control"] = sc.control_description;
        report["config"] = o.config_path;
        report["coordinates"] = System::coordinate_names();
        report["steps_requested"] = steps;
        report["steps_completed"] = w.steps_completed;
        report["outcome"] = outcome_name(w.outcome);
        if (!w.detail.empty()) report["detail"] = w.detail;
        json sj = json::array();
        std::ostringstream sc_csv;
        sc_csv.precision(12);
        sc_csv << "step,side,outcome,duration,step_length,lock_time,ef_denominator_crossings";
        for (const auto& c : System::coordinate_names()) sc_csv << "," << c << "_plus";
        sc_csv << "\n";
        long total_rhs = 0;
        for (size_t k = 0; k < w.steps.size(); ++k) {
          const auto& s = w.steps[k];
          sj.push_back(step_json(s, long(k)));
          total_rhs += s.stats.rhs_evals;
          sc_csv << k << "," << side_name(s.mode_start.side) << "," << outcome_name(s.outcome) << "," << s.duration
                 << "," << s.step_length << "," << s.lock_time << "," << s.counter_crossings;
          for (int i = 0; i < N; ++i) sc_csv << "," << (s.outcome == Outcome::kWalking ? s.x_plus[i] : NAN);
          sc_csv << "\n";
        }
        report["steps"] = sj;
        report["rhs_evaluations"] = total_rhs;
        // settling: change of the post-impact state between the last two same-side steps
        if (w.steps_completed >= 3) {
          const auto& a = w.steps[w.steps_completed - 1].x_plus;
          const auto& b = w.steps[w.steps_completed - 3].x_plus;
          report["last_stride_change"] = (a - b).norm();
        }
        traj_csv = csv(rec);
        steps_csv = sc_csv.str();
      },
      sc.system);

  if (!out_dir.empty()) {
    ensure_directory(out_dir);
    write_file_atomic(out_dir + "/trajectory.csv", traj_csv);
    write_file_atomic(out_dir + "/steps.csv", steps_csv);
    write_file_atomic(out_dir + "/summary.json", report.dump(2) + "\n");
  }
  if (o.json) {
    std::cout << report.dump(2) << "\n";
  } else {
    std::cout << "stridemap simulate: " << sc.model_type << " (" << sc.control_description << "), "
              << report["steps_completed"] << "/" << steps << " steps\n";
    std::printf("%5s %6s %10s %10s %10s  %s\n", "step", "side", "time[s]", "length", "lock[s]", "post-impact state");
    for (const auto& s : report["steps"]) {
      std::printf("%5ld %6s %10.6f %10.6f %10.4f ", s["step"].get<long>(), s["side"].get<std::string>().c_str(),
                  s["duration"].get<double>(), s["step_length"].get<double>(), s["lock_time"].get<double>());
      if (s.contains("x_plus"))
        for (const auto& v : s["x_plus"]) std::printf(" %+.6f", v.get<double>());
      std::printf("\n");
    }
    if (report["outcome"] == "walking") {
      std::cout << "outcome: walked " << steps << " steps";
      if (report.contains("last_stride_change"))
        std::cout << " (change of the post-impact state over the last stride: "
                  << report["last_stride_change"].get<double>() << ")";
      std::cout << "\n";
    } else {
      std::cout << "outcome: fell at step " << report["steps_completed"] << ": " << report["outcome"].get<std::string>()
                << " (" << report.value("detail", "") << ")\n";
    }
  }
  return 0;
}

}  // namespace stridemap::cli
