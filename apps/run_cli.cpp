// stridemap::run_cli (include/stridemap/cli.hpp): the command line's entry point, the stridemap
// program's main (apps/main.cpp) and a user's own (examples/own_walker). Each subcommand registers
// itself (apps/commands_*.cpp) and has --help; bad input exits with code 2 and a message naming the
// config key or option; numerical failures are reported as labelled outcomes; a spent compute budget
// (budget.*) exits with code 4 and the outcome budget_exhausted; refused threads, memory or disk exit
// with code 5 (resources); anything else is an internal error, exit code 3 (cli_output.cpp,
// report_failure).
#include <glog/logging.h>

#include <cstring>
#include <iostream>

#include "cli_common.hpp"
#include "stridemap/cli.hpp"
#include "version.hpp"  // generated: STRIDEMAP_VERSION, as in every output file's provenance

namespace stridemap {

int run_cli_installed(int argc, char** argv, const char* installed_datadir) {
  using namespace stridemap::cli;
  // `--version` alone needs neither glog nor the subcommands' option tables, which are most of the
  // work of a start (issue 18 part 3); the output is CLI11's own for the flag below.
  if (argc == 2 && std::strcmp(argv[1], "--version") == 0) {
    std::cout << STRIDEMAP_VERSION << '\n';
    return 0;
  }
  if (installed_datadir) set_installed_analysis_dir(std::string(installed_datadir) + "/stridemap/analysis");
  // Ceres logs through glog; its messages duplicate our labelled outcomes.
  if (!google::IsGoogleLoggingInitialized()) google::InitGoogleLogging(argv[0]);
  FLAGS_minloglevel = 3;
  CLI::App app{"stridemap: stride-to-stride return maps, limit cycles and stability of walking models"};
  app.set_version_flag("--version", STRIDEMAP_VERSION, "print the version (git describe against v* tags, else "
                                                       "the project version and the commit) and exit");
  app.require_subcommand(1);
  int exit_code = 0;  // set by the subcommand's callback, which runs inside parse
  add_simulate_command(app, exit_code);
  add_model_commands(app, exit_code);
  add_analyze_command(app, exit_code);
  add_design_command(app, exit_code);
  add_diagram_commands(app, exit_code);
  add_continue_command(app, exit_code);
  add_curve_command(app, exit_code);
  add_robustness_command(app, exit_code);
  add_keys_command(app, exit_code);
  add_report_command(app, exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  } catch (...) {
    return report_failure(std::current_exception());
  }
  return exit_code;
}

}  // namespace stridemap
