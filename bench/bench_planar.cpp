// Speed of the planar walkers and of continuation: one step map of the compass gait and of the
// simplest walker (plain and with its exact Jacobian, inline sensitivities and CVODES's), a full
// analyze of each, and the compass gait's branch in the slope from 0.5 to 6 degrees with multipliers
// at every point and the period doubling located (the range AUTO-07p is timed on,
// ../shared/peers/auto07p-compass). Run: build/bench_planar --benchmark_repetitions=5.
#include <benchmark/benchmark.h>

#include <cmath>

#include "stridemap/continuation/branch_run.hpp"
#include "stridemap/fixedpoint/fixed_point.hpp"
#include "stridemap/report/stability_report.hpp"
#include "stridemap/returnmap/return_map.hpp"
#include "stridemap/scenario/scenario.hpp"
#include "rhs_floor.hpp"

using namespace stridemap;

namespace {
Config planar_config(const char* file, const char* jacobian = "inline", double tol = 0.0) {
  Config c = Config::from_file(std::string(STRIDEMAP_DATA_DIR) + "/" + file);
  c.set_value("integrator.jacobian", std::string(jacobian));
  if (tol > 0.0) {
    c.set_value("integrator.rtol", tol);
    c.set_value("integrator.atol", tol);
  }
  return c;
}

void BM_StepMap(benchmark::State& st, const char* file, bool jacobian, const char* sens, double tol) {
  auto map = make_return_map(planar_config(file, sens, tol));
  const FixedPointResult fp = find_fixed_point(*map, map->initial_state());
  if (!fp.converged) {
    st.SkipWithError("no fixed point");
    return;
  }
  long rhs = 0, steps = 0, calls = 0;
  const double cpu0 = bench::cpu_seconds();
  for (auto _ : st) {
    const MapEvaluation ev = map->evaluate(fp.x, jacobian);
    benchmark::DoNotOptimize(ev.x_next.data());
    rhs += ev.stats.rhs_evals;
    steps += ev.stats.steps;
    ++calls;
  }
  st.counters["rhs"] = double(rhs) / double(calls);
  st.counters["steps"] = double(steps) / double(calls);
  if (!jacobian) bench::set_floor_counters(st, build_scenario(planar_config(file, sens, tol)), bench::cpu_seconds() - cpu0,
                                           calls, double(rhs) / double(calls));
}

void BM_Analyze(benchmark::State& st, const char* file, const char* sens) {
  const Config c = planar_config(file, sens);
  for (auto _ : st) {
    auto map = make_return_map(c);
    AnalyzeOptions o;
    o.finite_differences = false;
    const StabilityAnalysis a = analyze_stability(*map, o);
    benchmark::DoNotOptimize(a.exact.spectral_radius);
  }
}

// `stridemap continue data/compass_gait.yaml --param ground.slope --from 0.5deg --to 6deg`
void BM_CompassBranch(benchmark::State& st, const char* sens) {
  const double deg = M_PI / 180.0;
  BranchRunOptions o;
  o.key = "ground.slope";
  o.from = 0.5 * deg;
  o.to = 6.0 * deg;
  long points = 0, evaluations = 0, parameter_derivatives = 0, doublings = 0;
  for (auto _ : st) {
    BranchRun run(planar_config("compass_gait.yaml", sens), o);
    std::string why;
    if (!run.find_start(&why)) {
      st.SkipWithError(why.c_str());
      return;
    }
    const BranchRunResult r = run.run(nullptr, nullptr);
    points = static_cast<long>(r.branch.points.size());
    evaluations = r.branch.map_evaluations;
    parameter_derivatives = r.branch.parameter_derivatives;
    doublings = r.period_doubling ? 1 : 0;
    benchmark::DoNotOptimize(points);
  }
  st.counters["points"] = double(points);
  st.counters["map_evaluations"] = double(evaluations);
  st.counters["dF_dp"] = double(parameter_derivatives);
  st.counters["period_doubling"] = double(doublings);
}
}  // namespace

BENCHMARK_CAPTURE(BM_StepMap, compass, "compass_gait.yaml", false, "inline", 0.0)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_StepMap, compass_rtol_1e12, "compass_gait.yaml", false, "inline", 1e-12)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_StepMap, compass_jacobian, "compass_gait.yaml", true, "inline", 0.0)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_StepMap, compass_jacobian_cvodes, "compass_gait.yaml", true, "cvodes", 0.0)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_StepMap, simplest, "simplest_walker.yaml", false, "inline", 0.0)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_StepMap, simplest_jacobian, "simplest_walker.yaml", true, "inline", 0.0)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_StepMap, simplest_jacobian_cvodes, "simplest_walker.yaml", true, "cvodes", 0.0)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Analyze, compass, "compass_gait.yaml", "inline")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Analyze, compass_cvodes, "compass_gait.yaml", "cvodes")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Analyze, simplest, "simplest_walker.yaml", "inline")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Analyze, simplest_cvodes, "simplest_walker.yaml", "cvodes")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_CompassBranch, inline, "inline")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_CompassBranch, cvodes, "cvodes")->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
