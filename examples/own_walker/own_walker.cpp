// A walker of one's own, built against the installed stridemap (docs/own_walker.md): the rod-legged
// compass gait of rod_leg_walker.hpp, registered, and stridemap::run_cli gives it the command line
// (analyze, design, continue, robustness, simulate, model, impact, report, ...):
//
//     ./own_walker analyze own_walker.yaml
//     ./own_walker continue own_walker.yaml --param ground.slope --to 0.08
#include "rod_leg_walker.hpp"

int main(int argc, char** argv) {
  stridemap::register_walker<stridemap::DerivedSystem<own_walker::RodLegWalker>>();
  return stridemap::run_cli(argc, argv);
}
