// Two shared libraries the stridemap program no longer loads at its start (issue 18 part 3: "start
// the process without loading what the command does not use"; docs/results.md, "Process start"):
//
// - METIS (libmetis.so.5), which CHOLMOD's archive calls for fill-reducing orderings: the two entry
//   points below open it with dlopen on their first call and forward to it. METIS has no archive in
//   Debian. Without the library they return METIS_ERROR, which CHOLMOD reports as a failed ordering.
// - libunwind (libunwind.so.8, and liblzma through it), which glog's archive calls for the stack
//   trace of a fatal error, only through unw_getcontext, unw_init_local, unw_get_reg(UNW_REG_IP) and
//   unw_step. They are served here by libgcc's unwinder (_Unwind_Backtrace, which the program has
//   anyway for C++ exceptions): unw_init_local records the return addresses of the frames above its
//   caller in the cursor, which the other two walk. libunwind's archive cannot replace its shared
//   object: it is not position-independent.
//
// Linked into the stridemap program alone (CMakeLists.txt, STRIDEMAP_START_LIBRARIES); tests,
// benchmarks and a user's programs load both libraries as usual. tests/test_start_libraries.cpp
// checks both against the real METIS and against the frames' return addresses.
#include <dlfcn.h>
#include <unwind.h>

#include <cstdint>

namespace {

// METIS_NodeND and METIS_ComputeVertexSeparator both take seven pointers (metis.h, idx_t *).
using Metis7 = int (*)(void*, void*, void*, void*, void*, void*, void*);
constexpr int kMetisError = -4;  // METIS_ERROR

struct MetisEntries {
  Metis7 node_nd = nullptr, vertex_separator = nullptr;
  MetisEntries() {
    void* lib = dlopen("libmetis.so.5", RTLD_NOW | RTLD_LOCAL);
    if (!lib) return;
    node_nd = reinterpret_cast<Metis7>(dlsym(lib, "METIS_NodeND"));
    vertex_separator = reinterpret_cast<Metis7>(dlsym(lib, "METIS_ComputeVertexSeparator"));
  }
};
const MetisEntries& metis() {
  static const MetisEntries entries;  // opened once, thread-safe
  return entries;
}

// libunwind's cursor (unw_cursor_t: 127 machine words on x86-64) holds here the number of recorded
// frames, the current one, and their return addresses.
constexpr int kCursorWords = 127, kMaxFrames = kCursorWords - 2;
constexpr int kRegIp = 16;  // UNW_REG_IP (UNW_X86_64_RIP)
constexpr int kBadReg = -3; // -UNW_EBADREG

struct Frames {
  std::uintptr_t* words;
  int skip;  // frames still to skip (unw_init_local's own)
};
_Unwind_Reason_Code record_frame(_Unwind_Context* context, void* arg) {
  auto* f = static_cast<Frames*>(arg);
  if (f->skip > 0) {
    --f->skip;
    return _URC_NO_REASON;
  }
  if (f->words[0] >= std::uintptr_t(kMaxFrames)) return _URC_END_OF_STACK;
  f->words[2 + f->words[0]++] = _Unwind_GetIP(context);
  return _URC_NO_REASON;
}

}  // namespace

extern "C" {

int METIS_NodeND(void* a, void* b, void* c, void* d, void* e, void* f, void* g) {
  const Metis7 fn = metis().node_nd;
  return fn ? fn(a, b, c, d, e, f, g) : kMetisError;
}
int METIS_ComputeVertexSeparator(void* a, void* b, void* c, void* d, void* e, void* f, void* g) {
  const Metis7 fn = metis().vertex_separator;
  return fn ? fn(a, b, c, d, e, f, g) : kMetisError;
}

// unw_getcontext: the context is not needed, unw_init_local walks the stack itself.
int _Ux86_64_getcontext(void*) { return 0; }

// unw_init_local: the cursor starts at the caller's frame, as libunwind's does after unw_getcontext
// in that caller.
[[gnu::noinline]] int _ULx86_64_init_local(void* cursor, void*) {
  auto* words = static_cast<std::uintptr_t*>(cursor);
  words[0] = 0;  // frames recorded
  words[1] = 0;  // the current one
  Frames f{words, 1};
  _Unwind_Backtrace(&record_frame, &f);
  return 0;
}

int _ULx86_64_get_reg(void* cursor, int reg, std::uintptr_t* value) {
  const auto* words = static_cast<const std::uintptr_t*>(cursor);
  if (reg != kRegIp) return kBadReg;
  if (words[1] >= words[0]) return kBadReg;
  *value = words[2 + words[1]];
  return 0;
}

// unw_step: > 0 while there is a frame above, 0 at the outermost.
int _ULx86_64_step(void* cursor) {
  auto* words = static_cast<std::uintptr_t*>(cursor);
  if (words[1] + 1 >= words[0]) return 0;
  ++words[1];
  return 1;
}

}  // extern "C"
