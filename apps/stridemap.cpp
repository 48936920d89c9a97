// stridemap: command-line entry point. Each subcommand has --help; bad input exits with code 2 and a
// message naming the config key or option; numerical failures are reported as labelled outcomes.
#include <glog/logging.h>

#include <iostream>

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
  std::string md_path, method;
  auto* analyze = app.add_subcommand("analyze", "limit cycle, Floquet multipliers and stability report");
  add_common(analyze, an_o);
  analyze->add_option("--markdown", md_path, "also write the report as Markdown to this file");
  analyze->add_option("--method", method, "fixed-point method: single | multiple (shooting)")
      ->check(CLI::IsMember({"single", "multiple"}));

  CommonOptions de_o;
  std::string free_keys, targets;
  bool guess_sim = false;
  auto* design = app.add_subcommand("design", "solve for free parameters so that the limit cycle hits targets");
  add_common(design, de_o);
  design->add_option("--free", free_keys, "comma-separated numeric config keys to solve for")->required();
  design->add_option("--target", targets, "comma-separated FEATURE=VALUE (q2=-0.19,step_time=0.725)")->required();
  design->add_flag("--guess-by-simulation", guess_sim, "start from the state after 20 map iterations");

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
    if (*design) return run_design(de_o, free_keys, targets, guess_sim);
    if (*analyze) return run_analyze(an_o, md_path, method);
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
