// The parallel module: the stable hash, per-item seeds, the work list (results independent of the
// thread count, exceptions propagated), the journal (resume; torn, corrupt, duplicated, out-of-range and
// out-of-turn lines recomputed; another command refused; a second writer refused).
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "stridemap/config/config.hpp"
#include "stridemap/parallel/hash.hpp"
#include "stridemap/parallel/journal.hpp"
#include "stridemap/parallel/journalled_run.hpp"
#include "stridemap/parallel/seeds.hpp"
#include "stridemap/parallel/work_list.hpp"

using namespace stridemap;

namespace {

std::string temp_dir(const std::string& name) {
  const std::string d = ::testing::TempDir() + "stridemap_par_" + name + "_" + std::to_string(::getpid());
  std::system(("rm -rf '" + d + "' && mkdir -p '" + d + "'").c_str());
  return d;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void write_text(const std::string& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

// An item's record: a function of its index only, with a double that needs all 17 digits.
nlohmann::json record_of(long i) { return {{"i", i}, {"v", double(stream_seed(7, i, 0) >> 11) * 0x1.0p-53}}; }

JournalledOptions journalled(const std::string& journal, int threads) {
  JournalledOptions o;
  o.threads = threads;
  o.journal = journal;
  o.fingerprint = "test-command";
  return o;
}

JournalledResult run(long items, const JournalledOptions& o, std::atomic<long>* calls = nullptr) {
  return run_journalled(
      items,
      [calls]() -> ItemTask {
        return [calls](long i) {
          if (calls) ++*calls;
          return record_of(i);
        };
      },
      o);
}

std::string dump(const std::vector<nlohmann::json>& records) {
  std::string s;
  for (const auto& r : records) s += r.dump() + "\n";
  return s;
}

}  // namespace

TEST(ParallelHash, Fnv1a64IsTheStandardFunction) {
  EXPECT_EQ(fnv1a64(""), 0xcbf29ce484222325ULL);
  EXPECT_EQ(fnv1a64("a"), 0xaf63dc4c8601ec8cULL);  // the published FNV-1a 64 test vector
  EXPECT_EQ(fnv1a64_hex("a"), "af63dc4c8601ec8c");
  EXPECT_EQ(hex64(1), "0000000000000001");
}

TEST(ParallelSeeds, StreamSeedsAreFixedAndDistinct) {
  EXPECT_EQ(splitmix64(0), 0xe220a8397b1dcdafULL);  // the reference splitmix64's first output from state 0
  std::set<std::uint64_t> seeds;
  for (std::uint64_t i = 0; i < 50; ++i)
    for (std::uint64_t s = 0; s < 3; ++s) seeds.insert(stream_seed(1, i, s));
  EXPECT_EQ(seeds.size(), 150u);
}

TEST(WorkList, ResultsDoNotDependOnTheThreadCount) {
  auto make = [](int) { return [](long i) { return record_of(i).dump(); }; };
  const auto one = parallel_map<std::string>(200, make, {1, {}});
  for (int t : {2, 3, 8}) EXPECT_EQ(parallel_map<std::string>(200, make, {t, {}}), one) << t << " threads";
  // with progress the calling thread only reports; the last report is (items, items)
  long last_finished = -1, last_items = -1;
  const std::thread::id caller = std::this_thread::get_id();
  bool reported_elsewhere = false;
  WorkListOptions o;
  o.threads = 2;
  o.progress = [&](long f, long n) {
    last_finished = f;
    last_items = n;
    if (std::this_thread::get_id() != caller) reported_elsewhere = true;
  };
  EXPECT_EQ(parallel_map<std::string>(200, make, o), one);
  EXPECT_EQ(last_finished, 200);
  EXPECT_EQ(last_items, 200);
  EXPECT_FALSE(reported_elsewhere);
}

TEST(WorkList, ThreadsAreCappedAtTheNumberOfItems) {
  EXPECT_EQ(work_list_threads(3, 8), 3);
  EXPECT_EQ(work_list_threads(100, 2), 2);
  EXPECT_GE(work_list_threads(100, 0), 1);
  EXPECT_EQ(work_list_threads(0, 4), 1);
  std::atomic<int> workers{0}, max_worker{-1};
  run_work_list(3, [&](int w) -> WorkItem {
    ++workers;
    for (int m = max_worker; w > m && !max_worker.compare_exchange_weak(m, w);) {}
    return [](long) {};
  }, {8, {}});
  EXPECT_LE(workers.load(), 3);
  EXPECT_LE(max_worker.load(), 2);
  bool called = false;
  run_work_list(0, [&](int) -> WorkItem { called = true; return [](long) {}; }, {4, {}});
  EXPECT_FALSE(called);
}

TEST(WorkList, TheLowestFailingItemsExceptionIsRethrownAfterJoining) {
  for (int t : {1, 2, 4}) {
    std::atomic<long> after{0};
    try {
      run_work_list(100, [&](int) -> WorkItem {
        return [&](long i) {
          if (i == 61 || i == 17) throw std::runtime_error("item " + std::to_string(i));
          if (i > 70) ++after;
        };
      }, {t, {}});
      ADD_FAILURE() << "no exception with " << t << " threads";
    } catch (const std::runtime_error& e) {
      EXPECT_STREQ(e.what(), "item 17") << t << " threads";
    }
  }
  // a worker's setup failing
  EXPECT_THROW(run_work_list(10, [](int w) -> WorkItem {
    if (w == 1) throw std::logic_error("setup");
    return [](long) {};
  }, {2, {}}), std::logic_error);
}

TEST(Journal, KillAndResumeEndsWithTheUninterruptedRecords) {
  const JournalledResult full = run(40, journalled("", 2));
  ASSERT_TRUE(full.complete);
  const std::string dir = temp_dir("resume");
  JournalledOptions o = journalled(dir + "/sub/run.journal", 2);  // parent directories created
  o.stop_after = 15;
  const JournalledResult part = run(40, o);
  EXPECT_FALSE(part.complete);
  EXPECT_EQ(part.computed, 15);
  o.stop_after = -1;
  o.threads = 3;
  std::atomic<long> calls{0};
  const JournalledResult done = run(40, o, &calls);
  EXPECT_TRUE(done.complete);
  EXPECT_EQ(done.resumed, 15);
  EXPECT_EQ(done.computed, 25);
  EXPECT_EQ(calls.load(), 25);
  EXPECT_EQ(dump(done.records), dump(full.records));
  const JournalledResult again = run(40, o, &calls);
  EXPECT_EQ(again.computed, 0);
  EXPECT_EQ(dump(again.records), dump(full.records));
}

TEST(Journal, BadLinesEndTheValidPrefixAndAreRecomputed) {
  const JournalledResult full = run(10, journalled("", 1));
  const std::string dir = temp_dir("bad");
  const std::string path = dir + "/j";
  const std::string header = Journal::header_line("test-command", 10);
  auto line = [](long i) { return Journal::record_line(i, record_of(i).dump()); };
  const std::string good = line(0) + line(1) + line(2);
  const std::string corrupt = [&] {
    std::string l = line(3);
    l[l.size() - 3] ^= 1;  // a flipped bit in the JSON: the checksum fails
    return l;
  }();
  const std::string bad_lines[] = {
      corrupt,
      line(3).substr(0, 20),                                 // torn (no newline)
      line(1),                                               // duplicated index
      Journal::record_line(10, record_of(10).dump()),        // index out of range
      Journal::record_line(-3, record_of(3).dump()),         // negative index
      "x3 " + line(3).substr(2),                             // not a number
      "3 0123 {}\n",                                         // short checksum
      "99999999999999999999999 0123456789abcdef {}\n",       // index beyond a long
      "3 " + fnv1a64_hex("3 {") + " {\n",                    // checksum right, JSON not
  };
  for (const std::string& bad : bad_lines) {
    write_text(path, header + good + bad + line(4));
    std::atomic<long> calls{0};
    const JournalledResult r = run(10, journalled(path, 2), &calls);
    EXPECT_EQ(r.resumed, 3) << bad;
    EXPECT_EQ(calls.load(), 7) << bad;
    EXPECT_EQ(dump(r.records), dump(full.records)) << bad;
    // the bad line and what followed it were cut, the rest appended: a rerun reads all back
    const JournalledResult again = run(10, journalled(path, 1));
    EXPECT_EQ(again.resumed, 10) << bad;
    EXPECT_EQ(read_text(path).compare(0, header.size() + good.size(), header + good), 0) << bad;
  }
}

TEST(Journal, AnotherCommandIsRefusedATornHeaderStartsAgain) {
  const std::string dir = temp_dir("header");
  const std::string path = dir + "/j";
  run(5, journalled(path, 1));
  JournalledOptions other = journalled(path, 1);
  other.fingerprint = "another-command";
  EXPECT_THROW(run(5, other), ConfigError);
  EXPECT_THROW(run(6, journalled(path, 1)), ConfigError);  // another item count
  write_text(path, "{\"fingerprint\":\"x\"}\n");           // a journal of another format
  EXPECT_THROW(run(5, journalled(path, 1)), ConfigError);
  write_text(path, "stridemap-jour");  // torn header
  std::atomic<long> calls{0};
  EXPECT_TRUE(run(5, journalled(path, 1), &calls).complete);
  EXPECT_EQ(calls.load(), 5);
  EXPECT_EQ(run(5, journalled(path, 1)).resumed, 5);
}

TEST(Journal, InOrderJournalsKeepALeadingRunAndAcceptCanRefuseARecord) {
  const std::string dir = temp_dir("order");
  const std::string path = dir + "/j";
  auto line = [](long i) { return Journal::record_line(i, record_of(i).dump()); };
  write_text(path, Journal::header_line("rows", 6) + line(0) + line(1) + line(3) + line(2));
  JournalOptions in_order;
  in_order.in_order = true;
  {
    Journal j(path, "rows", 6, in_order);
    EXPECT_EQ(j.resumed(), 2);  // the gap at 2 ends the prefix
    j.append(2, record_of(2).dump());
  }
  JournalOptions picky = in_order;
  picky.accept = [](long i, const nlohmann::json& r) { return r.at("missing_key").get<long>() == i; };  // throws
  {
    Journal j(path, "rows", 6, picky);
    EXPECT_EQ(j.resumed(), 0);
  }
  Journal j(path, "rows", 6, in_order);
  EXPECT_EQ(j.resumed(), 0);  // the refused records were cut off
}

TEST(Journal, ASecondWriterIsRefused) {
  const std::string dir = temp_dir("lock");
  Journal first(dir + "/j", "cmd", 3);
  EXPECT_THROW(Journal(dir + "/j", "cmd", 3), ConfigError);
  first.close();
  Journal second(dir + "/j", "cmd", 3);
  EXPECT_EQ(second.resumed(), 0);
}

TEST(Journal, AFailingItemKeepsTheJournalledOnes) {
  const std::string dir = temp_dir("fail");
  JournalledOptions o = journalled(dir + "/j", 1);
  auto failing = []() -> ItemTask {
    return [](long i) -> nlohmann::json {
      if (i == 4) throw std::runtime_error("four");
      return record_of(i);
    };
  };
  EXPECT_THROW(run_journalled(8, failing, o), std::runtime_error);
  const JournalledResult r = run(8, o);
  EXPECT_EQ(r.resumed, 4);
  EXPECT_EQ(r.computed, 4);
}

TEST(Journal, RanksJournalToTheirOwnFiles) {
  EXPECT_EQ(rank_journal_path("a/j", 0, 1), "a/j");
  EXPECT_EQ(rank_journal_path("a/j", 1, 3), "a/j.rank1of3");
  const std::string dir = temp_dir("ranks");
  JournalledOptions o = journalled(dir + "/j", 2);
  o.rank = 1;
  o.ranks = 2;
  const JournalledResult r = run(7, o);
  EXPECT_FALSE(r.complete);  // no merge: the other rank's records are missing
  EXPECT_EQ(r.computed, 3);
  for (long i = 0; i < 7; ++i) EXPECT_EQ(r.records[i].is_null(), i % 2 == 0);
  EXPECT_TRUE(std::ifstream(dir + "/j.rank1of2").good());
}
