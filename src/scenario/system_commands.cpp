// scenario_commands (scenario/system_commands.hpp): the shipped walkers' commands instantiated here,
// a runtime walker's from its registration.
#include "stridemap/scenario/system_commands.hpp"

#include <variant>

namespace stridemap {

SystemCommands scenario_commands(const Scenario& sc) {
  if (const RuntimeModel* m = runtime_model(sc.model_type)) return m->commands(sc);
  return std::visit(
      [&](const auto& system) {
        using System = std::decay_t<decltype(system)>;
        return system_commands<System>(sc);
      },
      sc.system);
}

}  // namespace stridemap
