// One way to find a limit cycle of a return map: guesses tried in order, each solved by
// find_fixed_point, until one converges; then, as options ask, a guess by simulation from the config's
// initial state (the map iterated a few times, which walks onto a stable cycle's basin) and a last try
// of the initial state with multiple shooting (for maps of several steps, where one shot accumulates
// too much growth). Every attempt is recorded, so a failure says what was tried.
#pragma once

#include <Eigen/Dense>
#include <string>
#include <utility>
#include <vector>

#include "stridemap/fixedpoint/fixed_point.hpp"
#include "stridemap/returnmap/return_map.hpp"

namespace stridemap {

// A starting state for the solver, with how it was made (the report's attempt list shows it).
struct CycleGuess {
  std::string label;
  Eigen::VectorXd x;
};

// The config's own initial state (initial.q, initial.qd): "config initial state".
CycleGuess initial_state_guess(const ReturnMap& map);

struct LimitCycleOptions {
  FixedPointOptions fixed_point;
  // > 0: when no guess converges, the map iterated this many times from the initial state is one more
  // guess (skipped when the walk falls).
  int simulation_iterations = 0;
  // When still nothing converged, the map spans several steps and the method is single shooting: the
  // initial state once more, with multiple shooting.
  bool multiple_shooting_fallback = false;
};

struct CycleAttempt {
  std::string guess;   // CycleGuess::label
  std::string method;  // single | multiple
  bool converged = false;
  double residual = 0.0;
  int iterations = 0;
  std::string reason;
};

struct LimitCycle {
  FixedPointResult fixed_point;  // the converged attempt, or else the last one made
  std::vector<CycleAttempt> attempts;
  bool found() const { return fixed_point.converged; }
};

LimitCycle find_limit_cycle(ReturnMap& map, const std::vector<CycleGuess>& guesses, const LimitCycleOptions& options = {});

}  // namespace stridemap
