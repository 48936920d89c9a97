// The journalled run: the items left after reading the journal back, on a work list, appended as they finish.
#include "stridemap/parallel/journalled_run.hpp"

#include <chrono>
#include <cstdio>

#include "stridemap/parallel/journal.hpp"
#include "stridemap/parallel/work_list.hpp"

namespace stridemap {

namespace {

// The progress line on stderr, at most every 250 ms.
std::function<void(long, long)> progress_line(const JournalledOptions& o, long resumed, long todo,
                                              std::chrono::steady_clock::time_point t0) {
  auto last_print = std::chrono::steady_clock::now() - std::chrono::seconds(10);
  return [&o, resumed, todo, t0, last_print](long finished, long limit) mutable {
    const auto now = std::chrono::steady_clock::now();
    if (now - last_print < std::chrono::milliseconds(250) && finished < limit) return;
    last_print = now;
    const double elapsed = std::chrono::duration<double>(now - t0).count();
    std::fprintf(stderr, "\r%s: %ld/%ld samples (%ld resumed), %.1f s", o.label.c_str(), resumed + finished,
                 resumed + todo, resumed, elapsed);
    if (finished > 0) std::fprintf(stderr, ", about %.0f s left   ", elapsed / double(finished) * double(limit - finished));
    std::fflush(stderr);
  };
}

}  // namespace

JournalledResult run_journalled(long items, const ItemTaskFactory& make_task, const JournalledOptions& o) {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  if (o.before_compute) o.before_compute(items);  // before the journal holds a record slot per item
  Journal journal(rank_journal_path(o.journal, o.rank, o.ranks), o.fingerprint, items);
  JournalledResult res;
  res.records = std::move(journal.records());
  res.resumed = journal.resumed();

  std::vector<long> todo;  // this rank's items not read back, in index order
  for (long i = 0; i < items; ++i)
    if (!journal.done()[i] && i % o.ranks == o.rank) todo.push_back(i);
  const long n_todo = static_cast<long>(todo.size());
  const long limit = o.stop_after >= 0 && o.stop_after < n_todo ? o.stop_after : n_todo;

  WorkListOptions wl;
  wl.threads = o.threads;
  if (o.progress) wl.progress = progress_line(o, res.resumed, n_todo, t0);
  try {
    run_work_list(
        limit,
        [&](int) -> WorkItem {
          ItemTask task = make_task();
          return [&, task](long c) {
            const long i = todo[c];
            nlohmann::json r = task(i);
            const std::string text = r.dump();
            journal.append(i, text);
            res.records[i] = nlohmann::json::parse(text);  // exactly as a resumed run reads it back
          };
        },
        wl);
  } catch (...) {
    if (o.progress) std::fprintf(stderr, "\n");
    throw;
  }
  if (o.progress) std::fprintf(stderr, "\n");
  journal.close();
  res.computed = limit;
  if (o.merge) o.merge(res.records);
  res.complete = true;
  for (long i = 0; i < items; ++i)
    if (res.records[i].is_null()) res.complete = false;
  res.seconds = std::chrono::duration<double>(clock::now() - t0).count();
  return res;
}

}  // namespace stridemap
