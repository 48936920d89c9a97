// A work list: items 0..n-1 computed on T std::threads (T capped at n), each thread (worker) taking the
// next item not yet taken. Callers store an item's result at its index, so the output is the same for
// any T and any order in which the workers finish.
//
// Failures: an exception thrown by an item (or by a worker's setup) stops the workers from taking more
// items; after all are joined the exception of the lowest item index is rethrown (the same one whatever
// T: every item below it was taken before it and has finished). A thread that cannot be started is a
// ResourceError (resource_error.hpp), not std::terminate.
#pragma once

#include <functional>
#include <vector>

namespace stridemap {

struct WorkListOptions {
  int threads = 0;  // 0: std::thread::hardware_concurrency()
  // Progress: called on the calling thread (which then computes no item itself) with the number of
  // finished items, whenever it changes and at least every 250 ms, and once with (items, items) when all
  // succeeded. Without it the calling thread is worker 0.
  std::function<void(long finished, long items)> progress;
};

using WorkItem = std::function<void(long item)>;
// Called once per worker, on that worker's thread, before its first item: what is not thread-safe (a
// ReturnMap, a simulator) belongs to one worker.
using WorkerFactory = std::function<WorkItem(int worker)>;

// The number of workers a run over `items` items uses: threads (0: the hardware's), at most items, at least 1.
int work_list_threads(long items, int threads);

void run_work_list(long items, const WorkerFactory& make_worker, const WorkListOptions& options = {});

// The results of compute(i) for i in 0..items-1, by index; make_worker(worker) returns `compute`.
template <class Result, class Factory>
std::vector<Result> parallel_map(long items, const Factory& make_worker, const WorkListOptions& options = {}) {
  std::vector<Result> results(static_cast<size_t>(items > 0 ? items : 0));
  run_work_list(
      items,
      [&](int worker) -> WorkItem {
        auto compute = make_worker(worker);
        return [&results, compute](long i) mutable { results[static_cast<size_t>(i)] = compute(i); };
      },
      options);
  return results;
}

}  // namespace stridemap
