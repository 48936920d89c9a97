// A journal: the results of a resumable run written as they are computed, one line per finished item,
// read back by a rerun of the same command so that it computes only what is missing.
//
// Format (text):
//     stridemap-journal 1 <fnv1a64 hex of the fingerprint> <number of items>\n
//     <index> <fnv1a64 hex of "<index> <json>"> <json>\n          one per finished item
// Each line is appended with a single write(2) and the file fsync(2)ed at least every second and on
// close. On opening, the valid prefix is read back: it ends at the first line that is torn (a run killed
// mid-write), malformed, fails its checksum, has an index outside 0..items-1 or already seen (two runs
// writing into one journal), is out of turn (in_order journals), or is refused by `accept`; that line
// and all after it are cut off and their items computed again. A journal whose header names another
// command or item count is refused (ConfigError), never mixed in; a torn header starts it afresh. An
// exclusive lock (flock) makes a second run on the same journal a clear error instead of interleaved
// lines.
#pragma once

#include <chrono>
#include <functional>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace stridemap {

struct JournalOptions {
  // Items depend on the ones before them (a row warm-started from the row below): lines must hold the
  // indices 0, 1, 2, ... in turn, so the items read back are always a leading run.
  bool in_order = false;
  // Called for each record read back (index, parsed JSON): false, or an exception, ends the valid prefix
  // there (a record the caller cannot use is computed again). Callers decode the record here.
  std::function<bool(long index, const nlohmann::json& record)> accept;
};

class Journal {
 public:
  // An empty path: no journal (nothing read back, appends ignored). Creates the parent directories.
  Journal(const std::string& path, const std::string& fingerprint, long items, const JournalOptions& options = {});
  ~Journal();
  Journal(const Journal&) = delete;
  Journal& operator=(const Journal&) = delete;

  // Read back on opening: records by index (null where none), done flags, their count.
  const std::vector<nlohmann::json>& records() const { return records_; }
  std::vector<nlohmann::json>& records() { return records_; }
  const std::vector<char>& done() const { return done_; }
  long resumed() const { return resumed_; }

  // Appends the record of item `index` (its JSON text, one line). Thread-safe.
  void append(long index, const std::string& json_text);
  void close();   // fsync and close; appends after it throw
  void remove();  // close and delete the file (the run's outputs are written)

  static std::string header_line(const std::string& fingerprint, long items);
  static std::string record_line(long index, const std::string& json_text);

 private:
  long read_back(const std::string& header, const JournalOptions& options);
  std::string path_;
  long items_ = 0;
  int fd_ = -1;
  std::mutex mu_;
  std::vector<nlohmann::json> records_;
  std::vector<char> done_;
  long resumed_ = 0;
  long appended_ = 0;  // records written by append (under mu_)
  std::chrono::steady_clock::time_point last_sync_;
};

// The journal of rank `rank` of `ranks` processes (MPI): each writes its own file, "<path>.rank<r>of<n>".
std::string rank_journal_path(const std::string& path, int rank, int ranks);

// Creates the directories on the way to `path` (its last component is a file).
void make_parent_directories(const std::string& path);

}  // namespace stridemap
