#include "stridemap/returnmap/compute_budget.hpp"

#include <atomic>
#include <chrono>
#include <cstdio>

namespace stridemap {

namespace {

using Clock = std::chrono::steady_clock;
// process start (static initialisation), or the start of the run (restart_compute_budget)
std::atomic<Clock::rep> g_start{Clock::now().time_since_epoch().count()};
std::atomic<bool> g_cancel{false};
std::atomic<long> g_used{0};
std::atomic<long> g_max_evaluations{ComputeBudget{}.map_evaluations};
std::atomic<double> g_wall_time{ComputeBudget{}.wall_time};

std::string number_text(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

}  // namespace

KeyGroup budget_keys() {
  const ComputeBudget d;
  return {
      limits_only(number_key("budget.wall_time", "s", d.wall_time, 1e-3, 1e9,
                 "wall time a command may run (checked per return-map evaluation); reached: it ends with "
                 "outcome budget_exhausted, journalled runs resume on a rerun")),
      limits_only(integer_key("budget.map_evaluations", double(d.map_evaluations), 1, 1e15,
                  "return-map evaluations (over all threads and walks) a command may make; reached: "
                  "outcome budget_exhausted")),
  };
}

ComputeBudget budget_from_config(const Config& config) {
  ComputeBudget b;
  b.wall_time = config.number("budget.wall_time");
  b.map_evaluations = static_cast<long>(config.number("budget.map_evaluations"));
  return b;
}

void set_compute_budget(const ComputeBudget& budget) {
  g_wall_time.store(budget.wall_time, std::memory_order_relaxed);
  g_max_evaluations.store(budget.map_evaluations, std::memory_order_relaxed);
}

void charge_map_evaluation() {
  check_cancellation();
  const long used = g_used.fetch_add(1, std::memory_order_relaxed) + 1;
  const long max_evaluations = g_max_evaluations.load(std::memory_order_relaxed);
  if (used > max_evaluations)
    throw BudgetExhausted("budget_exhausted: " + std::to_string(max_evaluations) +
                          " return-map evaluations made (budget.map_evaluations); raise it with --set "
                          "budget.map_evaluations=N");
  const Clock::time_point start{Clock::duration{g_start.load(std::memory_order_relaxed)}};
  const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
  const double wall_time = g_wall_time.load(std::memory_order_relaxed);
  if (elapsed > wall_time)
    throw BudgetExhausted("budget_exhausted: wall time " + number_text(wall_time) +
                          " s reached (budget.wall_time) after " + std::to_string(used - 1) +
                          " return-map evaluations; raise it with --set budget.wall_time=SECONDS");
}

void require_map_evaluations(long at_least, const std::string& what) {
  const long used = g_used.load(std::memory_order_relaxed);
  const long max_evaluations = g_max_evaluations.load(std::memory_order_relaxed);
  if (at_least > max_evaluations - used)
    throw BudgetExhausted("budget_exhausted: " + what + " need at least " + std::to_string(at_least) +
                          " return-map evaluations, more than the " + std::to_string(max_evaluations - used) +
                          " budget.map_evaluations leaves; nothing was computed: make the run smaller or raise "
                          "it with --set budget.map_evaluations=N");
}

long map_evaluations_used() { return g_used.load(std::memory_order_relaxed); }

void restart_compute_budget() {
  g_used.store(0, std::memory_order_relaxed);
  g_start.store(Clock::now().time_since_epoch().count(), std::memory_order_relaxed);
  g_cancel.store(false, std::memory_order_relaxed);
}

void request_cancellation() { g_cancel.store(true, std::memory_order_relaxed); }

void check_cancellation() {
  if (g_cancel.load(std::memory_order_relaxed)) throw Cancelled();
}

}  // namespace stridemap
