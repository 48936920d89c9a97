// Walkers registered at run time: a user's own walker, compiled in the user's program against the
// installed library (examples/own_walker, docs/own_walker.md), added to the model registry before any
// config is read (register_walker<System>(), include/stridemap/cli.hpp). The shipped walkers are the
// compile-time list of scenario/models.hpp; a runtime one is reached through the factories below,
// which the user's program instantiates for its own system type (returnmap/concrete_map.hpp,
// robustness/concrete_walker.hpp), so the library never needs to know the type. One virtual call per
// map evaluation or step, none per right-hand side: the simulator is the same template.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include "stridemap/scenario/scenario.hpp"

namespace stridemap {

class ReturnMap;
class DisturbedWalker;
struct SystemCommands;

// The C entry point of a walker library (a shared library built against stridemap that registers its
// walkers; STRIDEMAP_WALKER_LIBRARY, stridemap/register_walker.hpp), which the Python module's
// load_walker calls (python/walkers.cpp).
inline constexpr const char* kWalkerLibraryEntryPoint = "stridemap_register_walkers";

struct RuntimeModel {
  ModelInfo info;  // its traits and keys, as for a compile-time one (model_info_of below)
  std::function<std::unique_ptr<ReturnMap>(const Config&)> make_return_map;
  std::function<std::unique_ptr<DisturbedWalker>(const Config&)> make_walker;
  // the system's build(): the initial state and mode (and the model's config checks)
  std::function<void(const Config&, const FallLimits&, SystemSetup&)> build;
  // simulate, model, impact and report on its system (scenario/system_commands.hpp)
  std::function<SystemCommands(const Scenario&)> commands;
};

// Adds a model (std::logic_error for a name already registered, or once the registry has been read:
// register before anything reads a config).
void register_runtime_model(RuntimeModel model);
// The names of the models registered so far (without reading the registry, which fixes it).
std::vector<std::string> runtime_model_names();
// The runtime model of model.type `type`, or nullptr (a compile-time one, or none).
const RuntimeModel* runtime_model(const std::string& type);
// falls.* of a config (the scenario's FallLimits).
FallLimits fall_limits_from_config(const Config& c);

// The registry's entry of a system, from its traits (hybrid/walker_traits.hpp).
template <class S>
ModelInfo model_info_of() {
  ModelInfo m;
  m.name = S::name();
  m.summary = S::summary();
  m.has_support_side = S::has_support_side;
  m.has_controller = S::has_controller;
  m.has_push_model = S::has_push_model;
  m.dimensionless = S::dimensionless;
  m.nq = S::nq;
  m.parameters = S::parameter_keys();
  m.leg_length = &S::leg_length;
  return m;
}

template <class S, class V>
struct is_alternative_of : std::false_type {};
template <class S, class... T>
struct is_alternative_of<S, std::variant<T...>> : std::disjunction<std::is_same<S, T>...> {};

// The system a scenario runs: a compile-time model's is in the scenario; a runtime one's is built
// from the scenario's config here (build_scenario checked it).
template <class System>
System scenario_system(const Scenario& sc) {
  if constexpr (is_alternative_of<System, AnySystem>::value) {
    return std::get<System>(sc.system);
  } else {
    SystemSetup setup;
    return System::build(sc.config, fall_limits_from_config(sc.config), setup);
  }
}

}  // namespace stridemap
