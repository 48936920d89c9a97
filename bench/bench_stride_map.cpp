// Speed of the hot path: one stride-map evaluation of the paper's controlled 3D gait (rtol 1e-10),
// the same with sensitivities (exact Jacobian), one right-hand-side evaluation, and a full analyze.
// Counters: rhs = right-hand-side evaluations per call, so time per call / rhs against the time of a
// single RHS shows the overhead over the unavoidable work (rhs_floor_x, bench/rhs_floor.hpp).
// Run: build/bench_stride_map.
#include <benchmark/benchmark.h>

#include "stridemap/scenario/scenario.hpp"
#include "stridemap/fixedpoint/fixed_point.hpp"
#include "stridemap/hybrid/simulator.hpp"
#include "stridemap/report/stability_report.hpp"
#include "stridemap/returnmap/return_map.hpp"
#include "rhs_floor.hpp"

using namespace stridemap;

namespace {
// method: integrator.method; jacobian: "inline" or "cvodes" (integrator.jacobian), with "-off" for
// integrator.jacobian_error_control off
Config spline_config(const char* method, std::string jacobian = "inline") {
  Config c = Config::from_file(std::string(STRIDEMAP_DATA_DIR) + "/controlled_spline.yaml");
  c.set_value("integrator.method", std::string(method));
  const bool off = jacobian.size() > 4 && jacobian.substr(jacobian.size() - 4) == "-off";
  if (off) jacobian.resize(jacobian.size() - 4);
  c.set_value("integrator.jacobian", jacobian);
  c.set_value("integrator.jacobian_error_control", std::string(off ? "off" : "on"));
  return c;
}

void BM_StrideMap(benchmark::State& st, const char* method, bool jacobian, const char* sens = "inline") {
  auto map = make_return_map(spline_config(method, sens));
  const FixedPointResult fp = find_fixed_point(*map, map->initial_state());
  const Eigen::VectorXd x = fp.x;
  long rhs = 0, sens_rhs = 0, jacs = 0, steps = 0, roots = 0, calls = 0;
  const double cpu0 = bench::cpu_seconds();
  for (auto _ : st) {
    const MapEvaluation ev = map->evaluate(x, jacobian);
    benchmark::DoNotOptimize(ev.x_next.data());
    rhs += ev.stats.rhs_evals;
    sens_rhs += ev.stats.sens_rhs_evals;
    jacs += ev.stats.jac_evals;
    steps += ev.stats.steps;
    roots += ev.stats.root_evals;
    ++calls;
  }
  st.counters["rhs"] = double(rhs) / double(calls);
  st.counters["sens_rhs"] = double(sens_rhs) / double(calls);
  st.counters["field_jac"] = double(jacs) / double(calls);
  st.counters["steps"] = double(steps) / double(calls);
  st.counters["root_fn"] = double(roots) / double(calls);
  if (!jacobian) bench::set_floor_counters(st, build_scenario(spline_config(method, sens)), bench::cpu_seconds() - cpu0,
                                           calls, double(rhs) / double(calls));
}

void BM_RightHandSide(benchmark::State& st) {
  const Scenario sc = build_scenario(spline_config("adams"));
  const auto& sys = std::get<Biped3dSystem>(sc.system);
  Biped3dSystem::State x = sc.x0, xd;
  Mode m;
  double t = 0.1;
  for (auto _ : st) {
    sys.rhs<double>(t, x, m, xd);
    benchmark::DoNotOptimize(xd.data());
    x[0] += 1e-12;  // defeat hoisting
  }
}

void BM_RightHandSideJacobian(benchmark::State& st) {
  const Scenario sc = build_scenario(spline_config("adams"));
  HybridSimulator<Biped3dSystem> sim(std::get<Biped3dSystem>(sc.system), sc.integrator);
  Biped3dSystem::State x = sc.x0;
  for (auto _ : st) {
    auto J = sim.field_jacobian(0.1, x, Mode{});
    benchmark::DoNotOptimize(J.data());
    x[0] += 1e-12;
  }
}

void BM_Analyze(benchmark::State& st, const char* method, bool with_fd) {
  const Config c = spline_config(method);
  for (auto _ : st) {
    auto map = make_return_map(c);
    AnalyzeOptions o;
    o.finite_differences = with_fd;
    const StabilityAnalysis a = analyze_stability(*map, o);
    benchmark::DoNotOptimize(a.exact.spectral_radius);
  }
}
}  // namespace

BENCHMARK_CAPTURE(BM_StrideMap, adams_inline, "adams_inline", false)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_StrideMap, adams, "adams", false)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_StrideMap, bdf, "bdf", false)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_StrideMap, erk_fehlberg8, "erk", false)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_StrideMap, adams_inline_jacobian, "adams_inline", true)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_StrideMap, adams_inline_jacobian_state_steps, "adams_inline", true, "inline-off")
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_StrideMap, adams_inline_jacobian_cvodes, "adams_inline", true, "cvodes")
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_StrideMap, adams_sensitivities, "adams", true)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_StrideMap, bdf_sensitivities, "bdf", true)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_RightHandSide)->Unit(benchmark::kNanosecond);
BENCHMARK(BM_RightHandSideJacobian)->Unit(benchmark::kNanosecond);
BENCHMARK_CAPTURE(BM_Analyze, without_fd, "adams_inline", false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Analyze, with_fd_check, "adams_inline", true)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Analyze, without_fd_cvodes_adams, "adams", false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Analyze, with_fd_check_cvodes_adams, "adams", true)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
