// The stability report (the main job of `stridemap analyze`): find the limit cycle of a config's
// return map, its Floquet multipliers two ways (exact and finite differences), the gait's figures
// (step and stride time, step length, speed, mechanical power and peak torque of each control term),
// and a plain verdict, and (AnalyzeOptions::accuracy) the accuracy of what it prints: how far each
// fixed-point coordinate and multiplier moves when the cycle is found again with every tolerance ten
// times tighter. Output as JSON, Markdown and plain text.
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
  bool accuracy = false;        // also estimate the accuracy (a second solve at tenfold tighter tolerances)
};

// The change of each printed figure when the integrator's rtol and atol and the fixed-point tolerance
// are all divided by ten and the cycle is solved again from the one found: an estimate of the error
// of the figures at the config's tolerances (computed, not assumed from the tolerances).
struct AccuracyEstimate {
  bool requested = false;                   // AnalyzeOptions::accuracy was set
  bool computed = false;
  std::string note;                         // why not computed (the tightened solve failed), or empty
  double rtol = 0.0, atol = 0.0;            // the tightened integrator tolerances
  double fixed_point_tolerance = 0.0;       // the tightened fixed-point tolerance
  Eigen::VectorXd fixed_point_change;       // |x_tight - x| per coordinate, after impact
  Eigen::VectorXd before_impact_change;     // the same for the state just before the last impact
  std::vector<double> multiplier_change;    // per exact multiplier (matched by nearest value)
  double spectral_radius_change = 0.0;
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
  AccuracyEstimate accuracy;
  nlohmann::json gait;           // figures of the gait
  nlohmann::json attempts;       // the solver attempts made
};

StabilityAnalysis analyze_stability(ReturnMap& map, const AnalyzeOptions& opt = {});
nlohmann::json report_json(const ReturnMap& map, const StabilityAnalysis& a);
std::string report_markdown(const ReturnMap& map, const StabilityAnalysis& a);
std::string report_text(const ReturnMap& map, const StabilityAnalysis& a);

}  // namespace stridemap
