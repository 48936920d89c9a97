// The RHS floor of a stride map (issue 18's "stride map against its RHS floor"): the CPU time of one
// right-hand-side evaluation of a scenario's system, so that a map's CPU time over (its RHS evaluations
// x one RHS) says how much the integrator, the guards, the root location and the resets add to the
// work that no integrator can avoid. Used by bench_stride_map and bench_planar.
#pragma once

#include <benchmark/benchmark.h>

#include <ctime>
#include <type_traits>
#include <variant>

#include "stridemap/scenario/scenario.hpp"

namespace stridemap::bench {

inline double cpu_seconds() {
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

// Mean CPU time of one RHS at the scenario's first state, over calls adding up to 20 ms.
inline double rhs_cpu_ns(const Scenario& sc) {
  return std::visit(
      [&](const auto& sys) {
        using System = std::decay_t<decltype(sys)>;
        typename System::State x = sc.x0, xd;
        const Mode m = sc.mode0;
        long n = 0;
        const double t0 = cpu_seconds();
        double t1 = t0;
        while (t1 - t0 < 0.02) {
          for (int k = 0; k < 1000; ++k) {
            sys.template rhs<double>(0.1, x, m, xd);
            benchmark::DoNotOptimize(xd.data());
            x[0] += 1e-15;  // defeat hoisting
          }
          n += 1000;
          t1 = cpu_seconds();
        }
        return (t1 - t0) / double(n) * 1e9;
      },
      sc.system);
}

// Counters of a map benchmark: rhs_ns (one RHS) and rhs_floor_x = map CPU time / (RHS evaluations x rhs_ns).
inline void set_floor_counters(benchmark::State& st, const Scenario& sc, double map_cpu_s, long calls, double rhs_per_call) {
  const double rhs_ns = rhs_cpu_ns(sc);
  st.counters["rhs_ns"] = rhs_ns;
  st.counters["rhs_floor_x"] = map_cpu_s / double(calls) * 1e9 / (rhs_per_call * rhs_ns);
}

}  // namespace stridemap::bench
