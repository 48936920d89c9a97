// The compute budget of one process (one command): return-map evaluations and wall time, counted over
// every map (clones on other threads and the maps built per walk alike) and checked once per map
// evaluation, the unit Newton, continuation and every sweep call. When it is reached the evaluation
// throws BudgetExhausted instead of returning, so no result is mislabelled as a fall or a failed
// solve: the command ends with the labelled outcome `budget_exhausted`, and a journalled run keeps the
// items it finished (a rerun with a larger budget resumes: the budget keys are not in fingerprints).
// Integrator steps are bounded per mode by integrator.max_steps.
// Cancellation (Ctrl-C in the Python module) is checked at the same place: once requested, the next
// evaluation on any thread throws Cancelled, which every sweep and solver lets through as it lets
// BudgetExhausted through; walks that evaluate no map check it per step (check_cancellation).
#pragma once

#include <stdexcept>
#include <string>

#include "stridemap/config/keys.hpp"

namespace stridemap {

struct ComputeBudget {
  double wall_time = 3600.0;   // [s] since the process started
  long map_evaluations = 10000000;
};

class BudgetExhausted : public std::exception {  // not a runtime_error: no "no cycle" handler takes it
 public:
  explicit BudgetExhausted(std::string what) : what_(std::move(what)) {}
  const char* what() const noexcept override { return what_.c_str(); }

 private:
  std::string what_;
};

class Cancelled : public std::exception {
 public:
  const char* what() const noexcept override { return "cancelled (interrupted)"; }
};

KeyGroup budget_keys();
ComputeBudget budget_from_config(const Config& config);
// The limits every later evaluation is checked against (make_return_map sets them from its config).
void set_compute_budget(const ComputeBudget& budget);
// Counts one map evaluation; throws BudgetExhausted once either limit is passed. No allocation
// unless it throws.
void charge_map_evaluation();
// Refuses up front (BudgetExhausted) a run that cannot finish: `what` needs `at_least` more evaluations
// than the budget leaves (a sweep of n walks makes at least n), so it ends at once, not after an hour.
void require_map_evaluations(long at_least, const std::string& what);
// Evaluations counted so far in this process.
long map_evaluations_used();
// A long-lived process (the Python module) makes many runs: each starts the budget's count and wall
// clock afresh, and clears a cancellation request.
void restart_compute_budget();
// Asks every evaluation from now on to throw Cancelled (async-signal-safe: one atomic store).
void request_cancellation();
// Throws Cancelled once requested: for loops that make no map evaluation (a walk's steps).
void check_cancellation();

}  // namespace stridemap
