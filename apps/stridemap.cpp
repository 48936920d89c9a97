// stridemap: command-line entry point. Each subcommand has --help; bad input exits with code 2 and a
// message naming the config key or option; numerical failures are reported as labelled outcomes.
#include <glog/logging.h>

#include <iostream>
#include <limits>

#include "cli_common.hpp"

using namespace stridemap;
using namespace stridemap::cli;

int main(int argc, char** argv) {
  // Ceres logs through glog; its messages duplicate our labelled outcomes.
  google::InitGoogleLogging(argv[0]);
  FLAGS_minloglevel = 3;
  CLI::App app{"stridemap: stride-to-stride return maps, limit cycles and stability of walking models"};
  app.require_subcommand(1);

  CommonOptions sim_o, model_o, impact_o;
  long steps = -1;
  std::string out_dir;
  auto* sim = app.add_subcommand("simulate", "simulate steps of a walking model; writes trajectory and step CSVs");
  add_common(sim, sim_o);
  sim->add_option("--steps", steps, "number of steps (default: simulate.steps)");
  sim->add_option("--out", out_dir, "output directory for trajectory.csv, steps.csv, summary.json");

  std::string q, qd, side = "right";
  auto* model = app.add_subcommand("model", "evaluate the model at one state: M, C, g, energies, toe, CoM");
  add_common(model, model_o);
  model->add_option("--q", q, "joint angles, comma separated")->required();
  model->add_option("--qd", qd, "joint rates, comma separated")->required();
  model->add_option("--side", side, "support side (biped3d)")->check(CLI::IsMember({"left", "right"}));

  bool inverse = false;
  auto* impact = app.add_subcommand("impact", "heel-strike impact map (or its inverse) at one state");
  add_common(impact, impact_o);
  impact->add_option("--q", q, "joint angles (pre-impact; with --inverse post-impact)")->required();
  impact->add_option("--qd", qd, "joint rates (pre-impact; with --inverse post-impact)")->required();
  impact->add_option("--side", side, "support side before impact (with --inverse: after)")
      ->check(CLI::IsMember({"left", "right"}));
  impact->add_flag("--inverse", inverse, "pre-impact rates from post-impact ones (the paper's Eq. 25)");

  CommonOptions an_o;
  std::string md_path;
  ShootingChoice shooting;
  auto* analyze = app.add_subcommand("analyze", "limit cycle, Floquet multipliers and stability report");
  add_common(analyze, an_o);
  analyze->add_option("--markdown", md_path, "also write the report as Markdown to this file");
  analyze->add_option("--method", shooting.method, "fixed-point method: single | multiple (shooting)")
      ->check(CLI::IsMember({"single", "multiple"}));
  analyze->add_option("--segments", shooting.segments,
                      "multiple shooting: a segment per continuous mode (the hip lock starts one) or per step")
      ->check(CLI::IsMember({"mode", "step"}));
  analyze->add_option("--slices", shooting.slices, "multiple shooting: time slices per mode (default 1)")
      ->check(CLI::Range(1, 64));

  CommonOptions de_o;
  std::string free_keys, targets;
  bool guess_sim = false;
  auto* design = app.add_subcommand("design", "solve for free parameters so that the limit cycle hits targets");
  add_common(design, de_o);
  design->add_option("--free", free_keys, "comma-separated numeric config keys to solve for")->required();
  design->add_option("--target", targets, "comma-separated FEATURE=VALUE (q2=-0.19,step_time=0.725)")->required();
  design->add_flag("--guess-by-simulation", guess_sim, "start from the state after 20 map iterations");

  CommonOptions od_o;
  OrbitDiagramOptions od;
  std::string od_out;
  bool od_plot = false;
  auto* orbit = app.add_subcommand("orbit-diagram", "brute-force orbit diagram: per-step values past transients");
  add_common(orbit, od_o);
  orbit->add_option("--param", od.key, "numeric config key to sweep")->required();
  orbit->add_option("--from", od.from, "first value")->required();
  orbit->add_option("--to", od.to, "last value")->required();
  orbit->add_option("--n", od.n, "number of values (default 50)");
  orbit->add_option("--transient", od.transient, "map evaluations discarded per value (default 400)");
  orbit->add_option("--record", od.record, "map evaluations recorded per value (default 64)");
  orbit->add_option("--out", od_out, "output directory for orbit.csv, orbit.json");
  orbit->add_flag("--plot", od_plot, "also draw DIR/orbit_diagram.png/.svg (analysis/plot_orbit_diagram.py)");

  CommonOptions sm_o;
  std::string sm_x, sm_y, sm_out;
  int sm_threads = 0;
  bool sm_plot = false, sm_boundaries = false;
  auto* smap = app.add_subcommand("stability-map", "outcome, spectral radius and period on a grid of two parameters");
  add_common(smap, sm_o);
  smap->add_option("--x", sm_x, "KEY:FROM:TO:N")->required();
  smap->add_option("--y", sm_y, "KEY:FROM:TO:N")->required();
  smap->add_option("--threads", sm_threads, "worker threads (default: all cores); results do not depend on it");
  smap->add_option("--out", sm_out, "output directory for stability_map.csv, stability_map.json");
  smap->add_flag("--plot", sm_plot, "also draw DIR/stability_map.png/.svg (analysis/plot_stability_map.py)");
  smap->add_flag("--boundaries", sm_boundaries,
                 "also trace the fold / period-doubling / Neimark-Sacker curves (each row continued in the x key; "
                 "DIR/boundaries.json, boundaries.csv; drawn by --plot)");

  CommonOptions co_o;
  std::string co_key, co_out;
  double co_from = std::numeric_limits<double>::quiet_NaN(), co_to = 0.0, co_step = 0.01;
  long co_max_points = 200;
  bool co_switch = false;
  auto* cont = app.add_subcommand("continue", "branch of limit cycles in one numeric key, bifurcations located");
  add_common(cont, co_o);
  cont->add_option("--param", co_key, "numeric config key to continue in (ground.slope, ...)")->required();
  cont->add_option("--from", co_from, "starting value (default: the config's value)");
  cont->add_option("--to", co_to, "target value: the branch stops exactly there")->required();
  cont->add_option("--max-points", co_max_points, "largest number of points on a branch (default 200)");
  cont->add_option("--out", co_out, "directory for branch.csv, branch.json, bifurcations.json (resumable)");
  cont->add_option("--step", co_step, "first arclength step, the range |to - from| counting 1 (default 0.01; adapts in [1e-6, 10] x)");
  cont->add_flag("--switch-pd", co_switch, "at the first period doubling, also continue the period-2 branch");
  bool co_plot = false;
  cont->add_flag("--plot", co_plot, "also draw DIR/branch.png/.svg and multipliers.png/.svg (analysis/plot_branch.py)");

  CommonOptions rb_o;
  std::string rb_measure, rb_out;
  int rb_threads = 0;
  auto* robust = app.add_subcommand("robustness", "robustness under disturbances: survival, push limits, recovery, "
                                                  "gait sensitivity norm, basin slices, first-passage time");
  add_common(robust, rb_o);
  robust->add_option("--measure", rb_measure, "survival | recovery | push_map | push_limit | gsn | basin | mfpt")
      ->required()
      ->check(CLI::IsMember({"survival", "recovery", "push_map", "push_limit", "gsn", "basin", "mfpt"}));
  robust->add_option("--out", rb_out, "directory for MEASURE.csv, MEASURE.json and the resumable journals");
  robust->add_option("--threads", rb_threads, "worker threads (default: all cores); results do not depend on it")
      ->check(CLI::NonNegativeNumber);
  std::string rb_along;
  std::vector<std::string> rb_compare;
  bool rb_plot = false;
  robust->add_option("--along", rb_along,
                     "KEY=FROM:TO:COUNT: the measure at COUNT values of KEY, on the limit cycle continued along its "
                     "branch (sets robustness.along.*); writes MEASURE_along.csv/json");
  robust->add_option("--compare", rb_compare,
                     "another config (repeatable): the same measure on it with this config's disturbance and "
                     "robustness settings (its own robustness.start), side by side; writes MEASURE_compare.csv/json");
  robust->add_flag("--plot", rb_plot, "also draw the figures of DIR (analysis/plot_robustness.py)");

  bool markdown = false;
  auto* keys = app.add_subcommand("keys", "list every config key with units, default, bounds and meaning");
  keys->add_flag("--markdown", markdown, "print as a Markdown table");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    if (*sim) return run_simulate(sim_o, steps, out_dir);
    if (*robust) return run_robustness(rb_o, rb_measure, rb_out, rb_threads, rb_along, rb_compare, rb_plot);
    if (*orbit) return run_orbit_diagram(od_o, od, od_out, od_plot);
    if (*smap) return run_stability_map(sm_o, sm_x, sm_y, sm_threads, sm_out, sm_plot, sm_boundaries);
    if (*design) return run_design(de_o, free_keys, targets, guess_sim);
    if (*cont) {
      if (co_plot && co_out.empty()) throw ConfigError("--plot: needs --out DIR");
      const int rc = run_continue(co_o, co_key, co_from, co_to, co_max_points, co_out, co_step, co_switch);
      if (rc == 0 && co_plot) plot_with_script("plot_branch.py", co_out);
      return rc;
    }
    if (*analyze) {
      if (analyze->count("--slices") || analyze->count("--segments")) {
        if (shooting.method == "single") throw ConfigError("--segments/--slices: need --method multiple");
        shooting.method = "multiple";
      }
      return run_analyze(an_o, md_path, shooting);
    }
    if (*model) return run_model(model_o, q, qd, side);
    if (*impact) return run_impact(impact_o, q, qd, side, inverse);
    if (*keys) {
      if (markdown) {
        std::cout << parameter_table_markdown();
      } else {
        for (const ParamSpec& p : parameter_table())
          std::cout << p.key << " [" << p.units << "] default " << p.default_text << ": " << p.doc << "\n";
      }
      return 0;
    }
  } catch (const ConfigError& e) {
    std::cerr << "stridemap: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "stridemap: internal error: " << e.what() << "\n";
    return 3;
  }
  return 0;
}
