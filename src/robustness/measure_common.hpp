// Pieces shared by the measures' implementations (not installed).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "stridemap/config/config.hpp"
#include "stridemap/robustness/disturbance.hpp"
#include "stridemap/robustness/measure.hpp"
#include "measure_options.hpp"
#include "stridemap/robustness/measures.hpp"
#include "stridemap/robustness/sweep.hpp"
#include "stridemap/robustness/walker.hpp"

namespace stridemap::robustness_detail {

using nlohmann::json;

struct Context {
  Config config;
  DisturbanceSpec spec;   // push phase resolved to a time
  GaitReference ref;
  SharedMeasureOptions shared;
  long steps = 20;         // shared.steps
  double tolerance = 1e-3;  // robustness.recovery.tolerance
};

// `given`: the reference found by the caller (a cycle continued along a branch), used as it is
// (robustness.start = cycle); otherwise found from the config (find_gait_reference).
Context make_context(const Config& config, bool need_cycle, const GaitReference* given = nullptr);

// The options of one sweep (stage) of a measure: journal "<prefix>.<stage>.journal", fingerprint of
// the measure, stage, config and the stage's own description.
SweepOptions stage_options(const SweepOptions& base, const std::string& measure, const std::string& stage,
                           const Config& config, const json& extra = json());
// The same with the stage's inputs given as text (effective_text of the key groups it reads).
SweepOptions stage_options(const SweepOptions& base, const std::string& measure, const std::string& stage,
                           const std::string& inputs, const json& extra = json());

json reference_json(const Context& c);

// Walks from the reference under a sample's disturbances; fills outcome, steps, recovery figures.
struct WalkFigures {
  WalkOutcome walk;
  long first_out = -1, last_out = -1;  // first and last step whose post-impact state is beyond tolerance
  double final_deviation = 0.0;
  std::vector<double> deviations;      // after every completed step (if asked)
  bool survived(long steps) const { return walk.steps_completed >= steps; }
  json to_json(long steps) const;
};
WalkFigures walk_from_reference(DisturbedWalker& w, const Context& c, const DisturbanceSpec& spec, std::uint64_t sample,
                                const Eigen::VectorXd& x0, bool keep_deviations);

// printf into a string (the measures' text summaries); "%g" of a number (figure names such as NAME@PHASE).
std::string format(const char* fmt, ...) __attribute__((format(printf, 1, 2)));
std::string g6(double v);

// The measures implemented apart (registered in measures.cpp).
MeasureResult run_gsn(const Config& config, const SweepOptions& sweep, const GaitReference* given);
HeadlineFigures gsn_headline(const MeasureResult& r);
std::string gsn_text(const MeasureResult& r);
MeasureResult run_mfpt(const Config& config, const SweepOptions& sweep, const GaitReference* given);
HeadlineFigures mfpt_headline(const MeasureResult& r);
std::string mfpt_text(const MeasureResult& r);

}  // namespace stridemap::robustness_detail
