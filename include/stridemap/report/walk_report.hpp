// The walk of `stridemap simulate` (and of the Python module's simulate): a config's walker from its
// initial state for N steps, the config's `disturbance` section applied step by step as the
// robustness measures apply it (robustness/disturbance.hpp: the per-step disturbances of sample 0; a
// push phase refers to the reference gait's step time, resolved as `stridemap robustness` resolves
// it), and its report: per step figures and states, the outcome (walked N steps, or fell at step k
// with the reason), steps.csv and, when recorded, the sampled trajectory (time, mode, state, every
// torque term, energies: the simulator's channels). Without a disturbance the walk is an undisturbed
// simulation, bit for bit. Recording samples the trajectory by stopping the integrator at each sample
// time, so a recorded walk is compared with a recorded one.
#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "stridemap/config/config.hpp"
#include "stridemap/robustness/disturbance.hpp"
#include "stridemap/scenario/scenario.hpp"

namespace stridemap {

struct WalkReport {
  nlohmann::json summary;  // summary.json of `stridemap simulate --out` (and its --json)
  std::string steps_csv;   // steps.csv
  std::vector<std::string> columns;       // the trajectory's columns (hybrid/simulator.hpp), when recorded
  std::vector<std::vector<double>> rows;  // one per sample, the events' instants included
};

// Built in two stages so that a command can check its output folder between the input checks (the
// constructor: scenario, disturbance section; ConfigError naming the key) and the walk.
class ConfigWalk {
 public:
  // steps <= 0: the config's simulate.steps.
  ConfigWalk(const Config& config, long steps);
  long steps() const { return steps_; }
  const Scenario& scenario() const { return scenario_; }
  // The config's disturbances (sample 0), or null when the section disturbs nothing.
  const SampleDisturbances* disturbances() const { return disturbances_.get(); }
  // Walks; `config_label` goes to summary["config"]; `record` samples the trajectory every
  // simulate.sample_dt.
  WalkReport run(const std::string& config_label, bool record);

 private:
  Scenario scenario_;
  long steps_;
  std::unique_ptr<SampleDisturbances> disturbances_;
};

}  // namespace stridemap
