// Robustness sweeps: n independent samples (a push, a grid cell, a Monte Carlo walk) run as a journalled
// run of the parallel module (parallel/journalled_run.hpp: work list, journal, MPI rank striping), each
// computed by a task that owns its own simulator (TaskFactory is called once per thread: ReturnMap and
// HybridSimulator are not thread-safe).
//
// Determinism: a sample's result may depend on its index only (robustness/disturbance.hpp seeds its
// random streams from it, parallel/seeds.hpp); results are stored by index, so the output is the same
// for any number of threads and MPI ranks.
//
// Journal (parallel/journal.hpp): one line per finished sample,
//     <index> <fnv1a64 of "<index> <json>", hex> <json>\n
// after a header naming the command (a hash of its fingerprint) and the number of samples. On a restart
// the valid prefix is read back and its samples skipped; a torn or corrupt line and all after it are
// computed again. A journal written by a different command is refused (ConfigError), never mixed in.
// Each MPI rank journals to its own file, "<journal>.rank<r>of<n>".
#pragma once

#include "stridemap/parallel/hash.hpp"
#include "stridemap/parallel/journalled_run.hpp"
#include "stridemap/returnmap/compute_budget.hpp"

namespace stridemap {

using SweepOptions = JournalledOptions;
using SweepResult = JournalledResult;
using SampleTask = ItemTask;
using TaskFactory = ItemTaskFactory;

// A sample makes at least one return-map evaluation: a sweep with more samples left than the compute
// budget allows is refused before it starts (returnmap/compute_budget.hpp).
inline SweepResult run_sweep(long samples, const TaskFactory& make_task, const SweepOptions& options) {
  SweepOptions o = options;
  o.before_compute = [label = options.label](long n) {
    require_map_evaluations(n, std::to_string(n) + " samples" + (label.empty() ? "" : " of " + label));
  };
  return run_journalled(samples, make_task, o);
}

}  // namespace stridemap
