// `stridemap keys`: every config key with its units, default, bounds and meaning (docs/config.md is
// its --markdown output).
#include <iostream>

#include "cli_common.hpp"

namespace stridemap::cli {

void add_keys_command(CLI::App& app, int& exit_code) {
  auto markdown = std::make_shared<bool>(false);
  auto* sub = app.add_subcommand("keys", "list every config key with units, default, bounds and meaning");
  sub->add_flag("--markdown", *markdown, "print as a Markdown table");
  sub->callback([markdown, &exit_code] {
    if (*markdown) {
      std::cout << parameter_table_markdown();
    } else {
      for (const ParamSpec& p : parameter_table())
        std::cout << p.key << " [" << p.units << "] default " << p.default_text << ": " << p.doc << "\n";
    }
    exit_code = 0;
  });
}

}  // namespace stridemap::cli
