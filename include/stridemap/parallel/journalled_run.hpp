// A journalled run: n independent items (a push, a Monte Carlo walk, a grid point) computed on a work
// list (work_list.hpp), each finished item's JSON record appended to a journal (journal.hpp) at once, so
// a run killed and started again computes only what is missing and ends with the records of an
// uninterrupted run. Each thread calls the task factory once (a task owns its own simulator).
//
// Determinism: an item's record may depend on its index only (seeds.hpp); records are stored by index,
// so they are the same for any number of threads and of MPI ranks (rank r computes the items i with
// i % ranks == r and journals them to its own file, rank_journal_path). Records are kept exactly as a
// resumed run reads them back (the JSON of a double round-trips).
#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace stridemap {

struct JournalledOptions {
  int threads = 0;           // 0: std::thread::hardware_concurrency()
  std::string journal;       // results file; empty: results in memory only
  std::string fingerprint;   // what the command computes (config, measure, options)
  bool progress = false;     // a progress line with the time left on stderr
  std::string label;         // shown in the progress line
  long stop_after = -1;      // testing: stop after this many newly computed items, as a kill would
  int rank = 0, ranks = 1;   // MPI: this process computes the items i with i % ranks == rank
  // Several processes (MPI): called on every rank after its items are done, with the records (null
  // where another rank computed them); must leave every rank with all records. The library knows no
  // MPI; the command line supplies an allgather (apps/commands_robustness.cpp).
  std::function<void(std::vector<nlohmann::json>& records)> merge;
  // Called with the number of items before the journal is opened or any item started: a check that
  // may refuse the run (a compute budget it cannot fit).
  std::function<void(long items_to_compute)> before_compute;
};

struct JournalledResult {
  std::vector<nlohmann::json> records;  // by item index; null where not computed (stop_after, other ranks)
  long computed = 0;                    // items computed by this run
  long resumed = 0;                     // items read back from the journal
  bool complete = false;                // every item has a record
  double seconds = 0.0;
};

using ItemTask = std::function<nlohmann::json(long item)>;
using ItemTaskFactory = std::function<ItemTask()>;

JournalledResult run_journalled(long items, const ItemTaskFactory& make_task, const JournalledOptions& options);

}  // namespace stridemap
