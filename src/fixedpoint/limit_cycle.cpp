// The one fallback sequence for finding a limit cycle (see the header).
#include "stridemap/fixedpoint/limit_cycle.hpp"

namespace stridemap {

CycleGuess initial_state_guess(const ReturnMap& map) { return {"config initial state", map.initial_state()}; }

LimitCycle find_limit_cycle(ReturnMap& map, const std::vector<CycleGuess>& guesses, const LimitCycleOptions& options) {
  LimitCycle c;
  auto attempt = [&](const CycleGuess& g, const std::string& method) {
    FixedPointOptions fo = options.fixed_point;
    fo.method = method;
    c.fixed_point = find_fixed_point(map, g.x, fo);
    const FixedPointResult& r = c.fixed_point;
    c.attempts.push_back({g.label, method, r.converged, r.residual, r.iterations, r.reason});
    return r.converged;
  };
  const std::string& method = options.fixed_point.method;
  for (const CycleGuess& g : guesses)
    if (attempt(g, method)) return c;
  if (options.simulation_iterations > 0) {
    bool ok = false;
    const int n = options.simulation_iterations;
    const Eigen::VectorXd x = guess_by_iteration(map, map.initial_state(), n, &ok);
    if (ok && attempt({"simulation, " + std::to_string(n) + " map iterations", x}, method)) return c;
  }
  if (options.multiple_shooting_fallback && map.steps_per_evaluation() > 1 && method != "multiple")
    attempt(initial_state_guess(map), "multiple");
  return c;
}

}  // namespace stridemap
