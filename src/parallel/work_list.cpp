// The work-list runner: std::thread workers over a shared cursor, errors kept by item index.
#include "stridemap/parallel/work_list.hpp"

#include "stridemap/parallel/resource_error.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <climits>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <new>
#include <stdexcept>
#include <string>
#include <system_error>
#include <thread>

namespace stridemap {

int work_list_threads(long items, int threads) {
  long t = threads > 0 ? threads : static_cast<long>(std::thread::hardware_concurrency());
  return static_cast<int>(std::max(1L, std::min(t, items)));
}

namespace {

// What the workers share: the cursor, the count of finished items, the first error by item index.
struct WorkState {
  std::atomic<long> cursor{0};
  std::atomic<bool> stop{false};
  std::mutex mu;
  std::condition_variable changed;
  long finished = 0;
  int running = 0;  // started threads not yet done
  long error_item = LONG_MAX;
  std::exception_ptr error;

  // Called while an exception is being handled; item -1: a worker's setup or the progress callback.
  void fail(long item) {
    std::lock_guard<std::mutex> lock(mu);
    if (item < error_item) {
      error_item = item;
      error = std::current_exception();
    }
    stop = true;
  }
};

void work(WorkState& s, long items, const WorkerFactory& make_worker, int worker) {
  try {
    WorkItem item = make_worker(worker);
    while (!s.stop) {
      const long i = s.cursor++;
      if (i >= items) break;
      try {
        item(i);
      } catch (...) {
        s.fail(i);
        break;
      }
      std::lock_guard<std::mutex> lock(s.mu);
      ++s.finished;
      s.changed.notify_all();
    }
  } catch (...) {
    s.fail(-1);
  }
}

// The calling thread while the workers run: reports progress until every started thread is done.
void report_progress(WorkState& s, long items, const std::function<void(long, long)>& progress) {
  std::unique_lock<std::mutex> lock(s.mu);
  while (s.running > 0) {
    const long seen = s.finished;
    s.changed.wait_for(lock, std::chrono::milliseconds(250), [&] { return s.running == 0 || s.finished != seen; });
    if (s.running == 0 || s.finished == items) continue;  // the final report comes after the join
    const long f = s.finished;
    lock.unlock();
    try {
      progress(f, items);
    } catch (...) {
      s.fail(-1);
    }
    lock.lock();
  }
}

}  // namespace

void run_work_list(long items, const WorkerFactory& make_worker, const WorkListOptions& options) {
  if (items <= 0) return;
  const int threads = work_list_threads(items, options.threads);
  const bool reporting = static_cast<bool>(options.progress);
  WorkState s;
  std::vector<std::thread> pool;
  std::string start_error;
  // reserved up front: a bad_alloc from growing the pool with threads running would end in terminate
  try {
    pool.reserve(size_t(threads));
  } catch (const std::bad_alloc&) {
    throw ResourceError("cannot allocate " + std::to_string(threads) + " worker threads; use fewer (--threads)");
  }
  for (int w = reporting ? 0 : 1; w < threads; ++w) {
    try {
      {
        std::lock_guard<std::mutex> lock(s.mu);
        ++s.running;
      }
      pool.emplace_back([&s, items, &make_worker, w] {
        work(s, items, make_worker, w);
        std::lock_guard<std::mutex> lock(s.mu);
        --s.running;
        s.changed.notify_all();
      });
    } catch (const std::exception& e) {  // system_error (EAGAIN: ulimit -u, -v) or bad_alloc
      std::lock_guard<std::mutex> lock(s.mu);
      --s.running;
      s.stop = true;
      start_error = "cannot start worker thread " + std::to_string(w + 1) + " of " + std::to_string(threads) +
                    " (" + e.what() + "); use fewer (--threads)";
      break;
    }
  }
  if (start_error.empty()) {
    if (reporting)
      report_progress(s, items, options.progress);
    else
      work(s, items, make_worker, 0);
  }
  for (std::thread& t : pool) t.join();
  if (!start_error.empty()) throw ResourceError(start_error);
  if (s.error) std::rethrow_exception(s.error);
  if (reporting) options.progress(items, items);
}

}  // namespace stridemap
