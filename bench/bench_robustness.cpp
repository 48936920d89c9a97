// Sweep throughput of `stridemap robustness`: strides simulated per second per core, at 1 and 2
// worker threads, for survival walks on random terrain (each sample its own stream and simulator,
// robustness/sweep.hpp), on the paper's controlled 3D gait and on the compass gait.
// Counters: strides/s/core (a stride = two steps), steps/s in all. Run: build/bench_robustness.
#include <benchmark/benchmark.h>

#include "stridemap/config/config.hpp"
#include "stridemap/robustness/disturbance.hpp"
#include "stridemap/robustness/sweep.hpp"
#include "stridemap/robustness/walker.hpp"

using namespace stridemap;

namespace {

void BM_SurvivalSweep(benchmark::State& st, const char* file, double height_sd) {
  Config c = Config::from_file(std::string(STRIDEMAP_DATA_DIR) + "/" + file);
  c.set_value("disturbance.terrain.height_sd", height_sd);
  const DisturbanceSpec spec = disturbance_spec(c);
  const int threads = static_cast<int>(st.range(0));
  const long samples = 16 * threads, steps = 20;
  auto probe = make_walker(c);
  const Eigen::VectorXd x0 = probe->initial_state();
  const int side = probe->initial_side();
  long total_steps = 0;
  for (auto _ : st) {
    SweepOptions o;
    o.threads = threads;
    const SweepResult r = run_sweep(
        samples,
        [&]() -> SampleTask {
          std::shared_ptr<DisturbedWalker> w(make_walker(c).release());
          return [w, &spec, x0, side, steps](long i) {
            SampleDisturbances d(spec, static_cast<std::uint64_t>(i));
            const WalkOutcome o = w->walk(x0, side, steps, [&](long k) { return &d.step(k); });
            return nlohmann::json{{"steps", o.steps_completed + (o.outcome == Outcome::kWalking ? 0 : 1)}};
          };
        },
        o);
    for (const auto& rec : r.records) total_steps += rec["steps"].get<long>();
  }
  st.counters["steps/s"] = benchmark::Counter(double(total_steps), benchmark::Counter::kIsRate);
  st.counters["strides/s/core"] = benchmark::Counter(0.5 * double(total_steps) / threads, benchmark::Counter::kIsRate);
}

}  // namespace

BENCHMARK_CAPTURE(BM_SurvivalSweep, controlled_spline, "controlled_spline.yaml", 0.002)
    ->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_SurvivalSweep, compass_gait, "compass_gait.yaml", 0.001)
    ->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_MAIN();
