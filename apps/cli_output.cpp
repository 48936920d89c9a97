// Output folders and files of the command line, and the checks of its numeric values: --out is
// created, checked and locked before any computation; files are written through a mkstemp file in
// the target folder (fsync, rename), never onto an input config; plot scripts run without a shell.
// Every failure here is bad input (ConfigError, exit 2) naming the option or folder and the OS reason.
#include <charconv>
#include <fcntl.h>
#include <spawn.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <fstream>
#include <iostream>
#include <sstream>
#include <utility>

#include "cli_common.hpp"
#include "stridemap/parallel/resource_error.hpp"
#include "stridemap/returnmap/compute_budget.hpp"
#include "stridemap/robustness/walker.hpp"
#include "stridemap/parallel/hash.hpp"
#include "version.hpp"  // generated: STRIDEMAP_VERSION from git describe

extern char** environ;

namespace stridemap::cli {

namespace {

std::string os_reason() { return std::strerror(errno); }

// A failed write: the machine's refusal (disk full, quota, I/O error, file-size limit) is a resource
// failure, exit 5; anything else (permissions, a read-only folder) a fault of the output path, exit 2.
[[noreturn]] void throw_write_failure(const std::string& message, int error) {
  if (error == ENOSPC || error == EDQUOT || error == EIO || error == EFBIG) throw ResourceError(message);
  throw ConfigError(message);
}

std::string parent_of(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  return slash == 0 ? "/" : path.substr(0, slash);
}

// The inputs (configs read by load_config) as device and inode: an output never replaces one, whatever
// path (relative, symlink, hard link) names it.
std::vector<std::pair<dev_t, ino_t>>& inputs() {
  static std::vector<std::pair<dev_t, ino_t>> v;
  return v;
}

void refuse_input(const std::string& what, const std::string& path) {
  struct stat st {};
  if (stat(path.c_str(), &st) != 0) return;
  for (const auto& [dev, ino] : inputs())
    if (st.st_dev == dev && st.st_ino == ino)
      throw ConfigError(what + ": '" + path + "' is an input config; it is never overwritten");
}

// The folder's lock files stay open (and locked) until the process exits.
std::vector<int>& held_locks() {
  static std::vector<int> v;
  return v;
}

// What prepare_output created, so that a run refused by a later input check leaves no trace (discard_output).
struct Created {
  std::vector<std::string> dirs;  // outermost first
  std::string lock;               // the lock file, when its folder is one of `dirs`
};
Created& created() {
  static Created c;
  return c;
}

mode_t file_mode() {  // what an ofstream would have created: 0666 less the umask
  static const mode_t mode = [] {
    const mode_t mask = umask(022);
    umask(mask);
    return 0666 & ~mask;
  }();
  return mode;
}

}  // namespace

CLI::Validator finite_in(double lo, double hi) {
  std::ostringstream desc;
  desc << "FINITE in [" << lo << ", " << hi << "]";
  return CLI::Validator(
      [lo, hi](std::string& text) -> std::string {
        double x = 0.0;
        if (!CLI::detail::lexical_cast(text, x) || !std::isfinite(x)) return "'" + text + "' is not a finite number";
        if (x < lo || x > hi) {
          std::ostringstream m;
          m << "'" << text << "' is outside [" << lo << ", " << hi << "]";
          return m.str();
        }
        return {};
      },
      desc.str());
}

double parse_number(const std::string& option, const std::string& text, double lo, double hi) {
  const char* s = text.c_str();
  char* end = nullptr;
  errno = 0;
  const double x = std::strtod(s, &end);
  while (end && *end && std::isspace(static_cast<unsigned char>(*end))) ++end;
  if (text.empty() || end == s || *end != '\0' || !std::isfinite(x))
    throw ConfigError(option + ": '" + text + "' is not a finite number");
  if (x < lo || x > hi) {
    std::ostringstream m;
    m << option << ": " << text << " is outside [" << lo << ", " << hi << "]";
    throw ConfigError(m.str());
  }
  return x;
}

long parse_integer(const std::string& option, const std::string& text, long lo, long hi) {
  const char* s = text.c_str();
  char* end = nullptr;
  errno = 0;
  const long x = std::strtol(s, &end, 10);
  if (text.empty() || end == s || *end != '\0' || errno == ERANGE)
    throw ConfigError(option + ": '" + text + "' is not an integer");
  if (x < lo || x > hi)
    throw ConfigError(option + ": " + text + " is outside " + std::to_string(lo) + ".." + std::to_string(hi));
  return x;
}

void register_input(const std::string& path) {
  struct stat st {};
  if (stat(path.c_str(), &st) == 0) inputs().emplace_back(st.st_dev, st.st_ino);
}

void ensure_directory(const std::string& dir) {
  std::string partial;
  std::stringstream ss(dir);
  std::string part;
  if (!dir.empty() && dir[0] == '/') partial = "/";
  while (std::getline(ss, part, '/')) {
    if (part.empty()) continue;
    partial += part + "/";
    if (mkdir(partial.c_str(), 0755) == 0)
      created().dirs.push_back(partial);
    else if (errno != EEXIST)
      throw ConfigError("cannot create directory '" + partial + "': " + os_reason());
  }
  struct stat st {};
  if (stat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode))
    throw ConfigError("'" + dir + "' is not a directory");
}

void prepare_output(const std::string& dir, bool lock) {
  if (dir.empty()) return;
  try {
    ensure_directory(dir);
  } catch (const ConfigError& e) {
    throw ConfigError(std::string("--out ") + dir + ": " + e.what());
  }
  if (access(dir.c_str(), W_OK | X_OK) != 0)
    throw ConfigError("--out " + dir + ": cannot write there: " + os_reason());
  if (!lock) return;
  // A second run into the same folder would interleave journals and outputs: refused while one runs.
  const std::string path = dir + "/.stridemap.lock";
  const int fd = open(path.c_str(), O_RDWR | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd < 0) throw ConfigError("--out " + dir + ": cannot create its lock file " + path + ": " + os_reason());
  if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const bool busy = errno == EWOULDBLOCK;
    const std::string reason = os_reason();
    close(fd);
    if (busy) throw ConfigError("--out " + dir + ": another stridemap run is writing " + dir + "; wait for it or use another folder");
    throw ConfigError("--out " + dir + ": cannot lock " + path + ": " + reason);
  }
  held_locks().push_back(fd);
  if (!created().dirs.empty()) created().lock = path;
}

void discard_output() {
  Created& c = created();
  if (!c.lock.empty()) unlink(c.lock.c_str());
  // rmdir removes only empty folders: anything written meanwhile stays
  for (auto d = c.dirs.rbegin(); d != c.dirs.rend(); ++d) rmdir(d->c_str());
  c = {};
}

int report_failure(const std::exception_ptr& failure) {
  try {
    std::rethrow_exception(failure);
  } catch (const ConfigError& e) {
    discard_output();
    std::cerr << "stridemap: error: " << e.what() << "\n";
    return 2;
  } catch (const BudgetExhausted& e) {
    std::cerr << "stridemap: " << e.what() << "\n";
    return 4;
  } catch (const NoCycleError& e) {  // a numerical outcome of the config's gait, not a fault of ours
    std::cerr << "stridemap: no_cycle: " << e.what() << "\n";
    return 1;
  } catch (const ResourceError& e) {  // threads, disk space: the same command succeeds with more of them
    discard_output();
    std::cerr << "stridemap: resources: " << e.what() << "\n";
    return 5;
  } catch (const std::bad_alloc&) {
    discard_output();
    std::cerr << "stridemap: resources: out of memory; use fewer threads or a smaller problem\n";
    return 5;
  } catch (const PlotError& e) {  // the data are written; the figure is not
    std::cerr << "stridemap: plotting failed: " << e.what() << "\n";
    return 3;
  } catch (const std::exception& e) {
    std::cerr << "stridemap: internal error: " << e.what() << "\n";
    return 3;
  } catch (...) {
    std::cerr << "stridemap: internal error: unknown exception\n";
    return 3;
  }
}

void check_output_file(const std::string& option, const std::string& path) {
  refuse_input(option, path);
  struct stat st {};
  if (stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) throw ConfigError(option + ": '" + path + "' is a directory");
  const std::string dir = parent_of(path);
  if (access(dir.c_str(), W_OK | X_OK) != 0)
    throw ConfigError(option + ": cannot write into '" + dir + "': " + os_reason());
}

void write_file_atomic(const std::string& path, const std::string& content) {
  refuse_input("output", path);
  // mkstemp opens O_CREAT|O_EXCL under a fresh name: nothing planted at a known temporary path is followed.
  std::string tmpl = parent_of(path) + "/.stridemap-XXXXXX";
  const int fd = mkstemp(tmpl.data());
  if (fd < 0) throw ConfigError("cannot create a temporary file in '" + parent_of(path) + "': " + os_reason());
  auto fail = [&](const std::string& what) {
    const int error = errno;
    close(fd);
    unlink(tmpl.c_str());
    throw_write_failure(what + " '" + path + "': " + std::strerror(error), error);
  };
  fchmod(fd, file_mode());
  for (size_t done = 0; done < content.size();) {
    const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) fail("cannot write");
    done += static_cast<size_t>(n);
  }
  if (fsync(fd) != 0) fail("cannot sync");
  if (close(fd) != 0) {
    const int error = errno;
    unlink(tmpl.c_str());
    throw_write_failure("cannot write '" + path + "': " + std::strerror(error), error);
  }
  if (std::rename(tmpl.c_str(), path.c_str()) != 0) {
    const std::string reason = os_reason();
    unlink(tmpl.c_str());
    throw ConfigError("cannot write '" + path + "': " + reason);
  }
  const int dfd = open(parent_of(path).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {  // the rename itself durable
    fsync(dfd);
    close(dfd);
  }
}

namespace {
json& provenance_of_run() {
  static json p = nullptr;
  return p;
}
}  // namespace

void record_provenance(const CommonOptions& o) {
  std::ifstream in(o.config_path, std::ios::binary);
  std::ostringstream content;
  content << in.rdbuf();
  char date[32];
  const std::time_t now = std::time(nullptr);
  std::strftime(date, sizeof date, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  provenance_of_run() = {{"config", o.config_path},
                         {"config_hash", "fnv1a64:" + fnv1a64_hex(content.str())},
                         {"overrides", o.sets},
                         {"stridemap_version", STRIDEMAP_VERSION},
                         {"date", date}};
}

json run_provenance() { return provenance_of_run(); }

void record_computed_by(int ranks, int threads) {
  if (!provenance_of_run().is_null()) provenance_of_run()["computed_by"] = {{"ranks", ranks}, {"threads", threads}};
}

json stamp_json(json j) {
  if (j.is_object() && !provenance_of_run().is_null()) j["provenance"] = provenance_of_run();
  return j;
}

bool& scaled_units() {  // the command's config (the first load_config) is a dimensionless model
  static bool scaled = false;
  return scaled;
}

std::string stamp_csv(const std::string& plain, const ColumnContext& columns) {
  ColumnContext context = columns;
  context.scaled = scaled_units();
  const std::string csv = csv_with_units(plain, context);
  const json& p = provenance_of_run();
  if (p.is_null()) return csv;
  auto line = [](std::string s) {  // one comment line whatever the path or value holds
    for (char& c : s)
      if (c == '\n' || c == '\r') c = ' ';
    return s;
  };
  std::string overrides;
  for (const auto& s : p["overrides"]) overrides += (overrides.empty() ? "--set " : " --set ") + s.get<std::string>();
  std::string c;
  for (const char* k : {"config", "config_hash", "stridemap_version", "date"})
    c += std::string("# ") + k + ": " + line(p[k].get<std::string>()) + "\n";
  return c + "# overrides: " + (overrides.empty() ? "none" : line(overrides)) + "\n" + csv;
}

// %.12g per value, as the stream's precision(12) printed them, by std::to_chars: a long walk's
// trajectory is hundreds of thousands of rows, and the stream's formatting was most of simulate's time.
std::string samples_csv(const std::vector<std::string>& columns, const std::vector<std::vector<double>>& rows) {
  std::string o;
  for (size_t i = 0; i < columns.size(); ++i) o += (i ? "," : "") + columns[i];
  o += "\n";
  o.reserve(o.size() + rows.size() * (rows.empty() ? 0 : rows.front().size()) * 14);
  char buf[32];
  for (const auto& row : rows) {
    for (size_t i = 0; i < row.size(); ++i) {
      if (i) o += ',';
      const auto r = std::to_chars(buf, buf + sizeof buf, row[i], std::chars_format::general, 12);
      o.append(buf, r.ptr);
    }
    o += '\n';
  }
  return o;
}

namespace {

// Runs argv (no shell); the child's stdout goes to our stderr when `stdout_to_stderr`. Returns the exit status or -1.
int spawn_wait(const std::vector<std::string>& args, bool stdout_to_stderr, bool quiet = false) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  if (quiet) {
    posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&fa, STDERR_FILENO, "/dev/null", O_WRONLY, 0);
  } else if (stdout_to_stderr) {
    posix_spawn_file_actions_adddup2(&fa, STDERR_FILENO, STDOUT_FILENO);
  }
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) return -1;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// A python3 that imports matplotlib: Debian's first, then each python3 on PATH (found without a shell).
std::string find_python() {
  std::vector<std::string> candidates = {"/usr/bin/python3"};
  if (const char* path = std::getenv("PATH")) {
    std::stringstream ss(path);
    for (std::string d; std::getline(ss, d, ':');)
      if (!d.empty() && d[0] == '/') candidates.push_back(d + "/python3");
  }
  for (const std::string& p : candidates)
    if (access(p.c_str(), X_OK) == 0 && spawn_wait({p, "-c", "import matplotlib"}, false, true) == 0) return p;
  return {};
}

std::string& installed_analysis_dir() {
  static std::string dir;  // set once by run_cli_installed, before any command runs
  return dir;
}

// The folder of the plot scripts: DATADIR/stridemap/analysis beside an installed command (found from
// /proc/self/exe), else that of the install a user's program was built against, else the source
// tree's (a command run from its build folder).
std::string analysis_dir(const std::string& script) {
  const std::string& built_against = installed_analysis_dir();
  if (!built_against.empty() && access((built_against + "/" + script).c_str(), R_OK) == 0) return built_against;
  char exe[4096];
  const ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
  if (n > 0) {
    exe[n] = '\0';
    const std::string installed = parent_of(exe) + "/" + STRIDEMAP_ANALYSIS_FROM_BIN;
    if (access((installed + "/" + script).c_str(), R_OK) == 0) return installed;
  }
  return STRIDEMAP_ANALYSIS_DIR;
}

}  // namespace

void set_installed_analysis_dir(const std::string& dir) { installed_analysis_dir() = dir; }

void plot_with_script(const std::string& script, const std::string& dir, bool json_stdout,
                      const std::vector<std::string>& extra) {
  const std::string python = find_python();
  const std::string path = analysis_dir(script) + "/" + script;
  if (python.empty()) throw PlotError("no python3 with matplotlib (/usr/bin/python3 or on PATH) for " + path);
  // With --json, stdout is one JSON document: the script's chatter goes to stderr.
  std::vector<std::string> argv = {python, path, dir};
  argv.insert(argv.end(), extra.begin(), extra.end());
  const int status = spawn_wait(argv, json_stdout);
  std::string command;
  for (const std::string& a : argv) command += (command.empty() ? "" : " ") + a;
  if (status != 0)
    throw PlotError(command + (status < 0 ? ": did not run or was killed" : ": exit status " +
                    std::to_string(status)) + " (its own message is above)");
}

}  // namespace stridemap::cli
