// libFuzzer target for the command line's parse step: the input split at newlines is argv, parsed by
// the same CLI::App that `stridemap` builds (apps/commands_*.cpp), with the subcommands' callbacks
// taken out so nothing runs. CLI::ParseError (help included) is the expected way to refuse; any other
// exception, a crash or undefined behaviour is a finding.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <iostream>
#include <string>
#include <vector>

#include "../../apps/cli_common.hpp"

namespace {

// CLI11 2.1 has no "parse only" switch and no getter for a subcommand's callback. A derived class may
// name the protected members as pointers-to-member of CLI::App, which reach any App.
struct CallbackSlots : CLI::App {
  static std::function<void()> CLI::App::*final_slot() { return &CallbackSlots::final_callback_; }
  static std::function<void()> CLI::App::*complete_slot() { return &CallbackSlots::parse_complete_callback_; }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::vector<std::string> args{"stridemap"};
  std::string cur;
  for (size_t i = 0; i < size; ++i) {
    const char ch = static_cast<char>(data[i]);
    if (ch == '\n') {
      args.push_back(cur);
      cur.clear();
    } else {
      cur.push_back(ch);
    }
  }
  if (size) args.push_back(cur);
  if (args.size() > 64) args.resize(64);  // a command line, not a file
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);

  CLI::App app{"stridemap"};
  app.require_subcommand(1);
  int exit_code = 0;
  stridemap::cli::add_simulate_command(app, exit_code);
  stridemap::cli::add_model_commands(app, exit_code);
  stridemap::cli::add_analyze_command(app, exit_code);
  stridemap::cli::add_design_command(app, exit_code);
  stridemap::cli::add_diagram_commands(app, exit_code);
  stridemap::cli::add_continue_command(app, exit_code);
  stridemap::cli::add_robustness_command(app, exit_code);
  stridemap::cli::add_keys_command(app, exit_code);
  stridemap::cli::add_report_command(app, exit_code);
  // The callbacks own the options' storage (apps/: "options kept alive by the callback"), so they are
  // moved aside, not destroyed, until the parse is over.
  std::vector<std::function<void()>> kept;
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) {
    kept.push_back(std::move(sub->*CallbackSlots::final_slot()));
    kept.push_back(std::move(sub->*CallbackSlots::complete_slot()));
    sub->*CallbackSlots::final_slot() = nullptr;
    sub->*CallbackSlots::complete_slot() = nullptr;
  }
  try {
    app.parse(static_cast<int>(args.size()), argv.data());
  } catch (const CLI::ParseError&) {
  }
  (void)exit_code;
  return 0;
}
