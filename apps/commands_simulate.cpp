// `stridemap simulate`: walk a model for N steps from its configured initial state; report each step
// and the outcome (walked N steps, or fell at step k with the reason); optional CSV/JSON output.
// The config's `disturbance` section is applied step by step as the robustness measures apply it
// (robustness/disturbance.hpp: the per-step disturbances of sample 0; a push phase refers to the
// reference gait's step time, resolved as `stridemap robustness` resolves it). Without a disturbance
// the walk and every output are those of an undisturbed simulation, bit for bit.
#include <cstdio>
#include <functional>
#include <iostream>
#include <memory>
#include <sstream>

#include "cli_common.hpp"
#include "stridemap/hybrid/walk.hpp"
#include "stridemap/robustness/disturbance.hpp"
#include "stridemap/robustness/walker.hpp"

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

std::string csv(const TrajectoryRecorder& rec) { return samples_csv(rec.columns, rec.rows); }

}  // namespace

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

int run_simulate(const CommonOptions& o, long steps_opt, const std::string& out_dir) {
  const Config config = load_config(o);
  const Scenario sc = build_scenario(config);
  const long steps = steps_opt > 0 ? steps_opt : sc.steps;
  if (steps_opt == 0) throw ConfigError("--steps: must be at least 1");
  const std::unique_ptr<SampleDisturbances> disturbances = step_disturbances(config);
  prepare_output(out_dir);  // an unwritable folder found before the walk, not after it
  std::vector<StepDisturbance> applied;
  std::function<const StepDisturbance*(long)> disturb;
  if (disturbances)
    disturb = [&](long k) {
      applied.push_back(disturbances->step(k));
      return &applied.back();
    };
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
        applied.reserve(static_cast<size_t>(steps));  // pointers into it stay valid
        const WalkResult<N> w = walk(sim, x0, sc.mode0, steps, out_dir.empty() ? nullptr : &rec, disturb);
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
          sc_csv << k << "," << side_name(s.mode_start.side) << "," << outcome_name(s.outcome) << "," << s.duration
                 << "," << s.step_length << "," << s.lock_time << "," << s.counter_crossings;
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
        traj_csv = csv(rec);
        steps_csv = sc_csv.str();
      },
      sc.system);

  if (!out_dir.empty()) {
    ensure_directory(out_dir);
    write_file_atomic(out_dir + "/trajectory.csv", stamp_csv(traj_csv));
    write_file_atomic(out_dir + "/steps.csv", stamp_csv(steps_csv));
    write_file_atomic(out_dir + "/summary.json", stamp_json(report).dump(2) + "\n");
  }
  if (o.json) {
    std::cout << report.dump(2) << "\n";
  } else {
    std::cout << "stridemap simulate: " << sc.model_type << " (" << sc.control_description << "), "
              << report["steps_completed"] << "/" << steps << " steps\n";
    if (report.contains("disturbed")) {
      std::cout << "disturbed by the config's disturbance section (sample 0, seed " << report["disturbed"]["seed"] << ")";
      if (report["disturbed"].contains("push_time"))
        std::printf(", push at t = %.6f s of step %ld", report["disturbed"]["push_time"].get<double>(),
                    disturbances->spec().push.step);
      std::cout << "\n";
    }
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

void add_simulate_command(CLI::App& app, int& exit_code) {
  struct Args {
    CommonOptions common;
    long steps = -1;
    std::string out_dir;
    bool plot = false;
  };
  auto a = std::make_shared<Args>();
  auto* sub = app.add_subcommand("simulate", "simulate steps of a walking model; writes trajectory and step CSVs");
  add_common(sub, a->common);
  // the bounds of simulate.steps; -1 (not given) means the config's count
  sub->add_option("--steps", a->steps, "number of steps (default: simulate.steps)")->check(CLI::Range(1L, 10000000L));
  sub->add_option("--out", a->out_dir, "output directory for trajectory.csv, steps.csv, summary.json");
  sub->add_flag("--plot", a->plot, "also draw phase portraits and torques of DIR (analysis/plot_phase.py)");
  sub->callback([a, &exit_code] {
    if (a->plot && a->out_dir.empty()) throw ConfigError("--plot: needs --out DIR");
    exit_code = run_simulate(a->common, a->steps, a->out_dir);
    if (a->plot) plot_with_script("plot_phase.py", a->out_dir, a->common.json);
  });
}

}  // namespace stridemap::cli
