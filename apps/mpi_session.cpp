// The MPI session (see the header): the module found and loaded, its C calls wrapped for JSON records.
#include "mpi_session.hpp"

#include <dlfcn.h>
#include <unistd.h>

#include <climits>
#include <cstdlib>
#include <cstring>

#include "cli_common.hpp"

namespace stridemap::cli {

struct MpiSession::Api {
  int (*init)(int*, int*);
  void (*finalize)();
  void (*abort)(int);
  void (*bcast_int)(int*);
  void (*bcast_bytes)(char*, int);
  void (*allgather_int)(int, int*);
  void (*allgatherv_bytes)(const char*, int, char*, const int*, const int*);
};

namespace {

bool under_mpirun() {
  return std::getenv("OMPI_COMM_WORLD_SIZE") || std::getenv("PMIX_RANK") || std::getenv("PMI_SIZE");
}

// The folder of the running executable (/proc/self/exe), with a trailing '/'.
std::string executable_dir() {
  char buf[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) return "./";
  std::string p(buf, size_t(n));
  return p.substr(0, p.rfind('/') + 1);
}

// The module: next to the executable (build tree), else in the install's libdir relative to bindir,
// else by the dynamic loader's search (the program's RUNPATH: a user's program built against an
// installed stridemap gets the install's libdir there from stridemapConfig.cmake; LD_LIBRARY_PATH).
void* open_module(std::string& tried) {
  const std::string dir = executable_dir();
  for (const std::string& p : {dir + "libstridemap_mpi.so", dir + STRIDEMAP_MPI_FROM_BIN "/libstridemap_mpi.so",
                               std::string("libstridemap_mpi.so")}) {
    // RTLD_GLOBAL: OpenMPI's own plugins (dlopened by MPI_Init) resolve symbols of libmpi
    if (void* h = dlopen(p.c_str(), RTLD_NOW | RTLD_GLOBAL)) return h;
    tried += (tried.empty() ? "" : ", ") + p + " (" + dlerror() + ")";
  }
  return nullptr;
}

template <class F>
void bind(void* h, const char* name, F& f) {
  f = reinterpret_cast<F>(dlsym(h, name));
  if (!f) throw ConfigError(std::string("mpirun: ") + name + " missing from libstridemap_mpi.so");
}

}  // namespace

MpiSession::MpiSession() {
  if (!under_mpirun()) return;
  const char* world = std::getenv("OMPI_COMM_WORLD_SIZE");
  std::string tried;
  void* h = open_module(tried);
  if (!h) {
    if (world && std::strcmp(world, "1") == 0) return;  // one rank: a plain run
    throw ConfigError("run under mpirun, but the MPI module libstridemap_mpi.so was not found (a build with "
                      "STRIDEMAP_WITH_MPI=OFF?); tried " + tried);
  }
  static Api api;
  bind(h, "stridemap_mpi_init", api.init);
  bind(h, "stridemap_mpi_finalize", api.finalize);
  bind(h, "stridemap_mpi_abort", api.abort);
  bind(h, "stridemap_mpi_bcast_int", api.bcast_int);
  bind(h, "stridemap_mpi_bcast_bytes", api.bcast_bytes);
  bind(h, "stridemap_mpi_allgather_int", api.allgather_int);
  bind(h, "stridemap_mpi_allgatherv_bytes", api.allgatherv_bytes);
  if (api.init(&rank_, &size_) != 0) throw ConfigError("mpirun: MPI_Init_thread failed");
  api_ = &api;
}

MpiSession::~MpiSession() {
  if (api_) api_->finalize();
}

void MpiSession::abort(int code) {
  if (api_ && size_ > 1) api_->abort(code);
}

void MpiSession::broadcast(std::string& text) const {
  if (!api_ || size_ == 1) return;
  int n = static_cast<int>(text.size());
  api_->bcast_int(&n);
  text.resize(static_cast<size_t>(n));
  api_->bcast_bytes(text.data(), n);
}

void MpiSession::allgather(std::vector<nlohmann::json>& records) const {
  if (!api_ || size_ == 1) return;
  nlohmann::json mine = nlohmann::json::array();
  for (size_t i = 0; i < records.size(); ++i)
    if (!records[i].is_null()) mine.push_back({i, records[i]});
  const std::string text = mine.dump();
  const int n = static_cast<int>(text.size());
  std::vector<int> lengths(static_cast<size_t>(size_)), offsets(static_cast<size_t>(size_), 0);
  api_->allgather_int(n, lengths.data());
  for (int r = 1; r < size_; ++r) offsets[r] = offsets[r - 1] + lengths[r - 1];
  std::string all(static_cast<size_t>(offsets[size_ - 1] + lengths[size_ - 1]), '\0');
  api_->allgatherv_bytes(text.data(), n, all.data(), lengths.data(), offsets.data());
  for (int r = 0; r < size_; ++r)
    for (const nlohmann::json& e :
         nlohmann::json::parse(all.substr(static_cast<size_t>(offsets[r]), static_cast<size_t>(lengths[r]))))
      if (records[e[0].get<size_t>()].is_null()) records[e[0].get<size_t>()] = e[1];
}

void MpiSession::prepare_output(const std::string& dir) const {
  std::string refused;
  if (rank_ == 0) try {
      cli::prepare_output(dir, true);
    } catch (const ConfigError& e) {
      refused = e.what();
    }
  broadcast(refused);
  if (!refused.empty()) throw ConfigError(refused);
  if (rank_ != 0) cli::prepare_output(dir, false);
}

int MpiSession::report_failure_here() { return report_failure(std::current_exception()); }

void MpiSession::share(JournalledOptions& options) const {
  options.rank = rank_;
  options.ranks = size_;
  if (size_ > 1) options.merge = [this](std::vector<nlohmann::json>& records) { allgather(records); };
}

}  // namespace stridemap::cli
