// The journal (see the header): read back and cut to its valid prefix on opening, appended per item.
#include "stridemap/parallel/journal.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "stridemap/config/config.hpp"
#include "stridemap/parallel/hash.hpp"
#include "stridemap/parallel/resource_error.hpp"

namespace stridemap {

namespace {

bool write_all(int fd, const std::string& s) {
  size_t off = 0;
  while (off < s.size()) {
    const ssize_t w = ::write(fd, s.data() + off, s.size() - off);
    if (w < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    off += static_cast<size_t>(w);
  }
  return true;
}

std::string read_all(int fd) {
  std::string text;
  char buf[1 << 16];
  for (off_t off = 0;;) {
    const ssize_t r = ::pread(fd, buf, sizeof buf, off);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) break;
    text.append(buf, static_cast<size_t>(r));
    off += r;
  }
  return text;
}

// A line "<index> <checksum> <json>" split into its parts; false if it is not of that form.
bool split_record(const std::string& line, long& index, std::string& checksum, std::string& json) {
  const size_t s1 = line.find(' ');
  if (s1 == 0 || s1 == std::string::npos || s1 > 18) return false;  // 18 digits cannot overflow a long
  index = 0;
  for (size_t k = 0; k < s1; ++k) {
    if (line[k] < '0' || line[k] > '9') return false;
    index = index * 10 + (line[k] - '0');
  }
  if (line.size() < s1 + 18 || line[s1 + 17] != ' ') return false;
  checksum = line.substr(s1 + 1, 16);
  json = line.substr(s1 + 18);
  return true;
}

std::string error_text() { return std::strerror(errno); }

}  // namespace

std::string Journal::header_line(const std::string& fingerprint, long items) {
  return "stridemap-journal 1 " + fnv1a64_hex(fingerprint) + " " + std::to_string(items) + "\n";
}

std::string Journal::record_line(long index, const std::string& json_text) {
  const std::string i = std::to_string(index);
  return i + " " + fnv1a64_hex(i + " " + json_text) + " " + json_text + "\n";
}

Journal::Journal(const std::string& path, const std::string& fingerprint, long items, const JournalOptions& options)
    : path_(path), items_(items), records_(static_cast<size_t>(items)), done_(static_cast<size_t>(items), 0) {
  if (path_.empty()) return;
  make_parent_directories(path_);
  fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw std::runtime_error("cannot open the journal " + path_ + ": " + error_text());
  try {
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0 && errno == EWOULDBLOCK)
      throw ConfigError("--out: another run is writing " + path_ +
                        " (two runs into one --out); wait for it to finish, or choose another --out");
    const std::string header = header_line(fingerprint, items);
    const long valid = read_back(header, options);
    if (valid < 0) {
      if (::ftruncate(fd_, 0) != 0 || ::lseek(fd_, 0, SEEK_SET) != 0 || !write_all(fd_, header))
        throw ResourceError("cannot write the journal " + path_ + ": " + error_text());
      ::fsync(fd_);
    } else if (::ftruncate(fd_, valid) != 0 || ::lseek(fd_, valid, SEEK_SET) != valid) {
      throw ResourceError("cannot truncate the journal " + path_ + ": " + error_text());
    }
  } catch (...) {
    ::close(fd_);
    fd_ = -1;
    throw;
  }
  last_sync_ = std::chrono::steady_clock::now();
}

// Reads the finished records; returns the byte length of the valid prefix (-1: no usable header).
long Journal::read_back(const std::string& header, const JournalOptions& options) {
  const std::string text = read_all(fd_);
  const size_t header_end = text.find('\n');
  if (header_end == std::string::npos) return -1;  // empty, or a torn header: start again
  if (text.compare(0, header_end + 1, header) != 0)
    throw ConfigError("--out: " + path_ + " holds the results of a different command (other config or options); "
                      "remove it, or choose another --out, to start again");
  size_t pos = header_end + 1;
  long expected = 0;  // in_order: the next index
  while (pos < text.size()) {
    const size_t end = text.find('\n', pos);
    if (end == std::string::npos) break;  // torn last line
    long index = -1;
    std::string checksum, json_text;
    if (!split_record(text.substr(pos, end - pos), index, checksum, json_text)) break;
    if (index >= items_ || done_[index] || (options.in_order && index != expected)) break;
    if (checksum != fnv1a64_hex(std::to_string(index) + " " + json_text)) break;
    nlohmann::json record = nlohmann::json::parse(json_text, nullptr, false);
    if (record.is_discarded()) break;
    if (options.accept) {
      bool usable = false;
      try {
        usable = options.accept(index, record);
      } catch (const std::exception&) {
        usable = false;
      }
      if (!usable) break;
    }
    records_[index] = std::move(record);
    done_[index] = 1;
    ++resumed_;
    ++expected;
    pos = end + 1;
  }
  return static_cast<long>(pos);
}

void Journal::append(long index, const std::string& json_text) {
  if (path_.empty()) return;
  const std::string line = record_line(index, json_text);
  std::lock_guard<std::mutex> lock(mu_);
  if (fd_ < 0 || !write_all(fd_, line)) {
    const long kept = resumed_ + appended_;
    throw ResourceError("cannot write the journal " + path_ + ": " + error_text() + "; the " + std::to_string(kept) +
                        " of " + std::to_string(items_) + " items finished are kept in it and a rerun resumes from them");
  }
  ++appended_;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_sync_ > std::chrono::seconds(1)) {
    ::fsync(fd_);
    last_sync_ = now;
  }
}

void Journal::close() {
  std::lock_guard<std::mutex> lock(mu_);
  if (fd_ < 0) return;
  ::fsync(fd_);
  ::close(fd_);
  fd_ = -1;
}

void Journal::remove() {
  close();
  if (!path_.empty()) ::unlink(path_.c_str());
}

Journal::~Journal() { close(); }

std::string rank_journal_path(const std::string& path, int rank, int ranks) {
  if (path.empty() || ranks == 1) return path;
  return path + ".rank" + std::to_string(rank) + "of" + std::to_string(ranks);
}

void make_parent_directories(const std::string& path) {
  for (size_t p = path.find('/', 1); p != std::string::npos; p = path.find('/', p + 1)) {
    const std::string dir = path.substr(0, p);
    if (::mkdir(dir.c_str(), 0755) != 0 && errno != EEXIST)
      throw std::runtime_error("cannot create the directory " + dir);
  }
}

}  // namespace stridemap
