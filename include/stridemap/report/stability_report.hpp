// The stability report (the main job of `stridemap analyze`): find the limit cycle of a config's
// return map, its Floquet multipliers two ways (exact and finite differences), the gait's figures
// (step and stride time, step length, speed, mechanical power and peak torque of each control term),
// and a plain verdict. Output as JSON, Markdown and plain text.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "stridemap/fixedpoint/fixed_point.hpp"
#include "stridemap/floquet/floquet.hpp"
#include "stridemap/returnmap/return_map.hpp"

namespace stridemap {

struct AnalyzeOptions {
  FixedPointOptions fixed_point;
  int guess_iterations = 30;   // map iterations from the initial state for a second guess
  bool finite_differences = true;
  double fd_step = 1e-4;
  double fd_rtol = 1e-12;       // integrator tolerance for the finite-difference Jacobian
  double sample_dt = 1e-3;      // for powers and peak torques
};

struct StabilityAnalysis {
  bool converged = false;
  std::string verdict;      // stable | unstable | no limit cycle found
  std::string explanation;  // why
  std::string warning;      // the cycle is not a gait (degenerate step), or empty
  FixedPointResult fixed_point;
  FloquetResult exact;
  FloquetResult finite;
  bool has_finite = false;
  double exact_vs_finite = 0.0;  // max distance between the two multiplier sets
  nlohmann::json gait;           // figures of the gait
  nlohmann::json attempts;       // the solver attempts made
};

StabilityAnalysis analyze_stability(ReturnMap& map, const AnalyzeOptions& opt = {});
nlohmann::json report_json(const ReturnMap& map, const StabilityAnalysis& a);
std::string report_markdown(const ReturnMap& map, const StabilityAnalysis& a);
std::string report_text(const ReturnMap& map, const StabilityAnalysis& a);

}  // namespace stridemap
