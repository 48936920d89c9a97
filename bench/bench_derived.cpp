// What the generic path costs: each shipped walker's right-hand side (and its Jacobian, the
// sensitivities' work) through its hand-written closed forms against the same walker derived from its
// description (model/derived_dynamics.hpp, hybrid/derived_system.hpp), and one step-map evaluation of
// each. The two fields are equal (tests/test_physics_suite.cpp); only the time differs.
// Run: build/bench_derived.
#include <benchmark/benchmark.h>

#include "stridemap/hybrid/derived_system.hpp"
#include "stridemap/hybrid/simulator.hpp"
#include "stridemap/returnmap/return_map.hpp"
#include "stridemap/scenario/scenario.hpp"

using namespace stridemap;

namespace {

Config data(const char* file) { return Config::from_file(std::string(STRIDEMAP_DATA_DIR) + "/" + file); }

// The registered (hand-written) system of a data config and its derived twin.
template <class System>
struct Twins {
  using Derived = DerivedSystem<typename System::Description>;
  System hand;
  Derived derived;
  typename System::State x;
  explicit Twins(const char* file) {
    const Config c = data(file);
    const Scenario sc = build_scenario(c);
    hand = std::get<System>(sc.system);
    // the same fall limits (the simplest walker's own defaults), the same slope
    derived = Derived(typename Derived::Model(typename System::Description(c), c.number("ground.slope")), hand.falls());
    x = sc.x0;
  }
};

template <class System, bool derived>
void BM_Rhs(benchmark::State& st, const char* file) {
  Twins<System> t(file);
  typename System::State x = t.x, xd;
  const Mode m;
  for (auto _ : st) {
    if constexpr (derived) {
      t.derived.template rhs<double>(0.1, x, m, xd);
    } else {
      t.hand.template rhs<double>(0.1, x, m, xd);
    }
    benchmark::DoNotOptimize(xd.data());
    x[0] += 1e-12;  // defeat hoisting
  }
}

template <class System, bool derived>
void BM_RhsJacobian(benchmark::State& st, const char* file) {
  Twins<System> t(file);
  const IntegratorOptions opt;
  typename System::State x = t.x;
  if constexpr (derived) {
    HybridSimulator<typename Twins<System>::Derived> sim(t.derived, opt);
    for (auto _ : st) {
      auto J = sim.field_jacobian(0.1, x, Mode{});
      benchmark::DoNotOptimize(J.data());
      x[0] += 1e-12;
    }
  } else {
    HybridSimulator<System> sim(t.hand, opt);
    for (auto _ : st) {
      auto J = sim.field_jacobian(0.1, x, Mode{});
      benchmark::DoNotOptimize(J.data());
      x[0] += 1e-12;
    }
  }
}

// One step of the passive gait from its config's initial state (adams_inline, rtol 1e-10).
template <class System, bool derived>
void BM_Step(benchmark::State& st, const char* file) {
  Twins<System> t(file);
  const Scenario sc = build_scenario(data(file));
  long rhs = 0, calls = 0;
  auto run = [&](auto& sim) {
    for (auto _ : st) {
      const auto r = sim.step(t.x, sc.mode0, false);
      benchmark::DoNotOptimize(r.x_plus.data());
      rhs += r.stats.rhs_evals;
      ++calls;
    }
  };
  if constexpr (derived) {
    HybridSimulator<typename Twins<System>::Derived> sim(t.derived, sc.integrator);
    run(sim);
  } else {
    HybridSimulator<System> sim(t.hand, sc.integrator);
    run(sim);
  }
  st.counters["rhs"] = double(rhs) / double(calls);
}

// A walker that exists only as a description: one step of the rimless wheel.
void BM_RimlessWheelStep(benchmark::State& st) {
  const Scenario sc = build_scenario(data("rimless_wheel.yaml"));
  using System = DerivedSystem<RimlessWheelDescription>;
  HybridSimulator<System> sim(std::get<System>(sc.system), sc.integrator);
  const System::State x = sc.x0;
  long rhs = 0, calls = 0;
  for (auto _ : st) {
    const auto r = sim.step(x, sc.mode0, false);
    benchmark::DoNotOptimize(r.x_plus.data());
    rhs += r.stats.rhs_evals;
    ++calls;
  }
  st.counters["rhs"] = double(rhs) / double(calls);
}

}  // namespace

namespace {
template <class System>
void register_twins(const std::string& label, const char* file) {
  using benchmark::RegisterBenchmark;
  for (const bool derived : {false, true}) {
    const std::string which = label + (derived ? "_derived" : "_hand_written");
    RegisterBenchmark(("BM_Rhs/" + which).c_str(), [file, derived](benchmark::State& st) {
      derived ? BM_Rhs<System, true>(st, file) : BM_Rhs<System, false>(st, file);
    })->Unit(benchmark::kNanosecond);
    RegisterBenchmark(("BM_RhsJacobian/" + which).c_str(), [file, derived](benchmark::State& st) {
      derived ? BM_RhsJacobian<System, true>(st, file) : BM_RhsJacobian<System, false>(st, file);
    })->Unit(benchmark::kNanosecond);
    RegisterBenchmark(("BM_Step/" + which).c_str(), [file, derived](benchmark::State& st) {
      derived ? BM_Step<System, true>(st, file) : BM_Step<System, false>(st, file);
    })->Unit(benchmark::kMicrosecond);
  }
}
}  // namespace

int main(int argc, char** argv) {
  register_twins<Biped3dSystem>("biped3d", "passive_3d.yaml");
  register_twins<CompassGaitSystem>("compass_gait", "compass_gait.yaml");
  register_twins<SimplestWalkerSystem>("simplest_walker", "simplest_walker.yaml");
  benchmark::RegisterBenchmark("BM_Step/rimless_wheel_derived", BM_RimlessWheelStep)->Unit(benchmark::kMicrosecond);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
