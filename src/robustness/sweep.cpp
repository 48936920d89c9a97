// The sweep runner: std::thread workers, a journal appended per finished sample, progress on a terminal.
#include "stridemap/robustness/sweep.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cerrno>
#include <condition_variable>
#include <cstdio>
#include <exception>
#include <fstream>
#include <mutex>
#include <sstream>
#include <thread>

#include "stridemap/config/config.hpp"

namespace stridemap {

std::uint64_t fnv1a64(const std::string& s) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : s) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  return h;
}

namespace {

std::string hex64(std::uint64_t v) {
  char b[17];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(v));
  return b;
}

std::string header_line(const SweepOptions& o, long samples) {
  return "stridemap-journal 1 " + hex64(fnv1a64(o.fingerprint)) + " " + std::to_string(samples) + "\n";
}

std::string record_line(long index, const std::string& json) {
  const std::string body = std::to_string(index) + " " + json;
  return std::to_string(index) + " " + hex64(fnv1a64(body)) + " " + json + "\n";
}

// Reads the journal's finished records into `records`; returns the byte length of the valid prefix.
long read_journal(const std::string& path, const SweepOptions& o, long samples, std::vector<nlohmann::json>& records,
                  std::vector<char>& done, long& resumed) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return -1;  // no journal yet
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  if (text.empty()) return -1;
  const std::string header = header_line(o, samples);
  const size_t hend = text.find('\n');
  if (hend == std::string::npos) return -1;  // torn header: start again
  if (text.compare(0, hend + 1, header) != 0)
    throw ConfigError("--out: " + path + " holds the results of a different command (other config, measure or "
                      "options); remove it, or choose another --out, to start again");
  size_t pos = hend + 1;
  while (pos < text.size()) {
    const size_t end = text.find('\n', pos);
    if (end == std::string::npos) break;  // torn last line
    const std::string line = text.substr(pos, end - pos);
    const size_t s1 = line.find(' '), s2 = s1 == std::string::npos ? s1 : line.find(' ', s1 + 1);
    if (s2 == std::string::npos) break;
    long index = -1;
    try {
      index = std::stol(line.substr(0, s1));
    } catch (const std::exception&) {
      break;
    }
    const std::string json = line.substr(s2 + 1);
    if (index < 0 || index >= samples) break;
    if (line.substr(s1 + 1, s2 - s1 - 1) != hex64(fnv1a64(std::to_string(index) + " " + json))) break;
    nlohmann::json r;
    try {
      r = nlohmann::json::parse(json);
    } catch (const std::exception&) {
      break;
    }
    if (!done[index]) {
      done[index] = 1;
      records[index] = std::move(r);
      ++resumed;
    }
    pos = end + 1;
  }
  return static_cast<long>(pos);
}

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

void make_parent_directories(const std::string& path) {
  for (size_t p = path.find('/', 1); p != std::string::npos; p = path.find('/', p + 1)) {
    const std::string dir = path.substr(0, p);
    if (::mkdir(dir.c_str(), 0755) != 0 && errno != EEXIST)
      throw std::runtime_error("cannot create the directory " + dir);
  }
}

}  // namespace

SweepResult run_sweep(long samples, const TaskFactory& make_task, const SweepOptions& o) {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  SweepResult res;
  res.records.assign(static_cast<size_t>(samples), nlohmann::json());
  std::vector<char> done(static_cast<size_t>(samples), 0);

  int fd = -1;
  const std::string journal =
      o.journal.empty() || o.ranks == 1 ? o.journal
                                        : o.journal + ".rank" + std::to_string(o.rank) + "of" + std::to_string(o.ranks);
  if (!journal.empty()) {
    make_parent_directories(journal);
    const long valid = read_journal(journal, o, samples, res.records, done, res.resumed);
    fd = ::open(journal.c_str(), O_WRONLY | O_CREAT, 0644);
    if (fd < 0) throw std::runtime_error("cannot open the journal " + journal);
    if (valid < 0) {
      if (::ftruncate(fd, 0) != 0) throw std::runtime_error("cannot truncate " + journal);
      ::lseek(fd, 0, SEEK_SET);
      if (!write_all(fd, header_line(o, samples))) throw std::runtime_error("cannot write the journal " + journal);
      ::fsync(fd);
    } else {
      if (::ftruncate(fd, valid) != 0) throw std::runtime_error("cannot truncate " + journal);
      ::lseek(fd, valid, SEEK_SET);
    }
  }

  std::vector<long> todo;
  for (long i = 0; i < samples; ++i)
    if (!done[i] && i % o.ranks == o.rank) todo.push_back(i);
  const long n_todo = static_cast<long>(todo.size());
  long limit = n_todo;
  if (o.stop_after >= 0 && o.stop_after < limit) limit = o.stop_after;

  int threads = o.threads > 0 ? o.threads : static_cast<int>(std::thread::hardware_concurrency());
  if (threads < 1) threads = 1;
  if (threads > limit) threads = static_cast<int>(std::max<long>(limit, 1));

  std::atomic<long> cursor{0};
  std::atomic<long> finished{0};
  std::atomic<bool> abort{false};
  std::mutex mu;
  std::condition_variable cv;
  std::exception_ptr error;
  auto last_sync = clock::now();
  int running = limit > 0 ? threads : 0;

  auto worker = [&]() {
    try {
      SampleTask task = make_task();
      while (!abort) {
        const long c = cursor++;
        if (c >= limit) break;
        const long i = todo[c];
        nlohmann::json r = task(i);
        std::string text = r.dump();
        r = nlohmann::json::parse(text);  // keep the record exactly as a resumed run reads it back
        std::lock_guard<std::mutex> lock(mu);
        if (fd >= 0) {
          if (!write_all(fd, record_line(i, text))) {
            if (!error) error = std::make_exception_ptr(std::runtime_error("cannot write the journal " + journal));
            abort = true;
            break;
          }
          if (clock::now() - last_sync > std::chrono::seconds(1)) {
            ::fsync(fd);
            last_sync = clock::now();
          }
        }
        res.records[i] = std::move(r);
        done[i] = 1;
        ++finished;
        cv.notify_all();
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(mu);
      if (!error) error = std::current_exception();
      abort = true;
    }
    std::lock_guard<std::mutex> lock(mu);
    --running;
    cv.notify_all();
  };

  std::vector<std::thread> pool;
  if (limit > 0)
    for (int t = 0; t < threads; ++t) pool.emplace_back(worker);
  {
    std::unique_lock<std::mutex> lock(mu);
    auto last_print = clock::now() - std::chrono::seconds(10);
    while (running > 0) {
      cv.wait_for(lock, std::chrono::milliseconds(250));
      if (o.progress && clock::now() - last_print > std::chrono::milliseconds(250)) {
        last_print = clock::now();
        const long f = finished;
        const double el = std::chrono::duration<double>(clock::now() - t0).count();
        const long total = res.resumed + n_todo;
        std::fprintf(stderr, "\r%s: %ld/%ld samples (%ld resumed), %.1f s", o.label.c_str(), res.resumed + f, total,
                     res.resumed, el);
        if (f > 0) std::fprintf(stderr, ", about %.0f s left   ", el / double(f) * double(limit - f));
        std::fflush(stderr);
      }
    }
  }
  for (std::thread& t : pool) t.join();
  if (o.progress) std::fprintf(stderr, "\n");
  if (fd >= 0) {
    ::fsync(fd);
    ::close(fd);
  }
  if (error) std::rethrow_exception(error);
  res.computed = finished;
  if (o.merge) o.merge(res.records);
  res.complete = true;
  for (long i = 0; i < samples; ++i)
    if (res.records[i].is_null()) res.complete = false;
  res.seconds = std::chrono::duration<double>(clock::now() - t0).count();
  return res;
}

}  // namespace stridemap
