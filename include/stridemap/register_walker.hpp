// A user's own walker registered at run time: a program built against the installed library
// (find_package(stridemap), target stridemap::cli) registers its walker and gets every subcommand of
// the command line for it (stridemap/cli.hpp; docs/own_walker.md, examples/own_walker):
//
//     int main(int argc, char** argv) {
//       stridemap::register_walker<stridemap::DerivedSystem<MyWalkerDescription>>();
//       return stridemap::run_cli(argc, argv);
//     }
//
// register_walker<System>() instantiates the return map and the disturbed walker for System in the
// user's program (returnmap/concrete_map.hpp, robustness/concrete_walker.hpp) and adds them to the
// model registry at run time (scenario/runtime_models.hpp): model.type, the model.* keys in
// `stridemap keys` and every command (analyze, design, continue, curve, orbit-diagram, stability-map,
// robustness, simulate, model, impact, report: scenario/system_commands.hpp) then take it.
#pragma once

#include <memory>

#include "stridemap/cli.hpp"
#include "stridemap/returnmap/concrete_map.hpp"
#include "stridemap/robustness/concrete_walker.hpp"
#include "stridemap/scenario/runtime_models.hpp"
#include "stridemap/scenario/system_commands.hpp"

namespace stridemap {

// Adds System (a hybrid system: DerivedSystem<Description>, hybrid/derived_system.hpp, or a
// hand-written one with the same interface) to the registry; call before run_cli.
template <class System>
void register_walker() {
  RuntimeModel m;
  m.info = model_info_of<System>();
  m.make_return_map = [](const Config& c) -> std::unique_ptr<ReturnMap> {
    return std::make_unique<detail::ConcreteMap<System>>(c);
  };
  m.make_walker = [](const Config& c) -> std::unique_ptr<DisturbedWalker> {
    return std::make_unique<detail::ConcreteWalker<System>>(build_scenario(c));
  };
  m.build = [](const Config& c, const FallLimits& falls, SystemSetup& setup) { (void)System::build(c, falls, setup); };
  m.commands = [](const Scenario& sc) { return system_commands<System>(sc); };
  register_runtime_model(std::move(m));
}

}  // namespace stridemap

// A walker library: a shared library (add_library(NAME MODULE ...), linked to stridemap::stridemap)
// whose walkers the Python module loads, stridemap.load_walker("path/libNAME.so") (docs/python.md):
//
//     STRIDEMAP_WALKER_LIBRARY { stridemap::register_walker<stridemap::DerivedSystem<MyWalker>>(); }
//
// defines the entry point (kWalkerLibraryEntryPoint, scenario/runtime_models.hpp) load_walker calls.
#define STRIDEMAP_WALKER_LIBRARY \
  extern "C" __attribute__((visibility("default"))) void stridemap_register_walkers()
