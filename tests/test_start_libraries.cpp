// apps/start_libraries.cpp, linked as in the stridemap program (without libmetis and libunwind):
// - METIS is not mapped before the first call, and the forwarded METIS_NodeND orders a grid graph
//   into a permutation with its inverse; METIS_ComputeVertexSeparator splits it into two parts and a
//   separator with no edge between the parts.
// - The libunwind calls glog makes (stacktrace_libunwind-inl.h) walk the caller's frames: the first
//   is the caller's own, the second returns where the caller returns (__builtin_return_address).
#include <gtest/gtest.h>

#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

extern "C" {
int METIS_NodeND(void*, void*, void*, void*, void*, void*, void*);
int METIS_ComputeVertexSeparator(void*, void*, void*, void*, void*, void*, void*);
int _Ux86_64_getcontext(void*);
int _ULx86_64_init_local(void*, void*);
int _ULx86_64_get_reg(void*, int, std::uintptr_t*);
int _ULx86_64_step(void*);
}

namespace {

bool mapped(const std::string& name) {
  std::ifstream maps("/proc/self/maps");
  std::string line;
  while (std::getline(maps, line))
    if (line.find(name) != std::string::npos) return true;
  return false;
}

// The n x n grid graph in METIS's compressed rows (Debian's METIS: 32-bit idx_t).
struct Grid {
  std::vector<std::int32_t> xadj{0}, adjncy;
  explicit Grid(int n) {
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        const int v = i * n + j;
        for (int w : {v - n, v - 1, v + 1, v + n}) {
          if (w < 0 || w >= n * n || (w == v - 1 && j == 0) || (w == v + 1 && j == n - 1)) continue;
          adjncy.push_back(w);
        }
        xadj.push_back(std::int32_t(adjncy.size()));
      }
  }
};

TEST(StartLibraries, MetisOpensOnItsFirstCallAndOrders) {
  EXPECT_FALSE(mapped("libmetis"));
  const int n = 8;
  Grid g(n);
  std::int32_t nv = n * n;
  std::vector<std::int32_t> perm(nv, -1), iperm(nv, -1);
  ASSERT_EQ(METIS_NodeND(&nv, g.xadj.data(), g.adjncy.data(), nullptr, nullptr, perm.data(), iperm.data()), 1);
  EXPECT_TRUE(mapped("libmetis"));
  std::vector<int> seen(nv, 0);
  for (int i = 0; i < nv; ++i) {
    ASSERT_GE(perm[i], 0);
    ASSERT_LT(perm[i], nv);
    ++seen[perm[i]];
    EXPECT_EQ(iperm[perm[i]], i);
  }
  for (int s : seen) EXPECT_EQ(s, 1);

  std::int32_t sepsize = -1;
  std::vector<std::int32_t> part(nv, -1);
  ASSERT_EQ(METIS_ComputeVertexSeparator(&nv, g.xadj.data(), g.adjncy.data(), nullptr, nullptr, &sepsize,
                                         part.data()),
            1);
  int separator = 0;
  for (int v = 0; v < nv; ++v) {
    ASSERT_TRUE(part[v] >= 0 && part[v] <= 2);
    separator += part[v] == 2;
    if (part[v] == 2) continue;
    for (int k = g.xadj[v]; k < g.xadj[v + 1]; ++k) {
      const int w = g.adjncy[k];
      EXPECT_TRUE(part[w] == 2 || part[w] == part[v]) << v << " and " << w << " in different parts";
    }
  }
  EXPECT_EQ(separator, sepsize);
  EXPECT_GT(separator, 0);
  EXPECT_LT(separator, nv / 2);
}

// glog's GetStackTrace, frame by frame.
[[gnu::noinline]] std::vector<std::uintptr_t> frames_here(std::uintptr_t& own_return) {
  own_return = reinterpret_cast<std::uintptr_t>(__builtin_return_address(0));
  alignas(16) std::uintptr_t cursor[127];
  alignas(16) unsigned char context[1024];
  EXPECT_EQ(_Ux86_64_getcontext(context), 0);
  EXPECT_GE(_ULx86_64_init_local(cursor, context), 0);
  std::vector<std::uintptr_t> ips;
  while (ips.size() < 64) {
    std::uintptr_t ip = 0;
    if (_ULx86_64_get_reg(cursor, 16, &ip) < 0) break;
    ips.push_back(ip);
    if (_ULx86_64_step(cursor) <= 0) break;
  }
  std::uintptr_t unused = 0;
  EXPECT_LT(_ULx86_64_get_reg(cursor, 7, &unused), 0);  // only the instruction pointer is served
  return ips;
}

TEST(StartLibraries, UnwindWalksTheCallersFrames) {
  std::uintptr_t own_return = 0;
  const std::vector<std::uintptr_t> ips = frames_here(own_return);
  ASSERT_GE(ips.size(), 3u);  // frames_here, this test, gtest's runner at least
  // the first frame is frames_here's own (an address just past the function's start), the second
  // where frames_here returns to
  const auto start = reinterpret_cast<std::uintptr_t>(&frames_here);
  EXPECT_GT(ips[0], start);
  EXPECT_LT(ips[0], start + 4096);
  EXPECT_EQ(ips[1], own_return);
  EXPECT_FALSE(mapped("libunwind"));
}

}  // namespace
