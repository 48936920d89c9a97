// A branch of fixed points x = F(x, p) of a parametric map, as computed by continuation: its points,
// the bifurcations located between them and the labelled reason it ended. Also its JSON form, which
// round-trips every double exactly, so a branch written to disk can be extended later and give the same
// points as an uninterrupted run.
#pragma once

#include <Eigen/Dense>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "stridemap/continuation/normal_forms.hpp"
#include "stridemap/floquet/floquet.hpp"

namespace stridemap {

// Test functions of codimension-one bifurcations of fixed points, from the non-trivial multipliers
// lambda_i of F_x (structural zeros excluded). Each changes sign when a multiplier crosses:
//   fold               prod (lambda_i - 1)                     (= det(F_x - I) up to a constant sign)
//   period_doubling    prod (lambda_i + 1)                     (= det(F_x + I))
//   neimark_sacker     prod_{i<j} (lambda_i lambda_j - 1)      (the bialternate product: continuous, also
//                      zero at neutral saddles lambda_i lambda_j = 1 with real lambdas, which are discarded)
struct TestFunctions {
  double fold = 0.0, period_doubling = 0.0, neimark_sacker = 0.0;
};
TestFunctions test_functions(const FloquetResult& f);

struct BranchPoint {
  double p = 0.0;
  Eigen::VectorXd x;
  Eigen::VectorXd tangent;  // unit tangent (dx, dp / sigma) in the direction of continuation (sigma:
                            // ContinuationOptions::parameter_scale)
  double ds_next = 0.0;     // the arclength step the next point tries first
  int newton_iterations = 0;
  FloquetResult floquet;
  TestFunctions tests;
  double period = std::numeric_limits<double>::quiet_NaN();       // walkers: map time
  double step_length = std::numeric_limits<double>::quiet_NaN();  // walkers: mean step length
  std::vector<double> step_lengths;  // walkers: each step's length (ParametricEvaluation::step_lengths)
  std::string events;       // walkers: 'L'/'H' per step (see ParametricEvaluation)
  std::string label;        // "" | "start" | "target" | "bound" | "pd_switch"
  Eigen::VectorXd parameter_derivative;  // F_p at the point: the corrector's first iterates nearby
                                         // start from it (empty in journals from before it was kept)
};

enum class BifurcationType { kFold, kBranchPoint, kPeriodDoubling, kNeimarkSacker, kEventSequenceChanged };
const char* bifurcation_name(BifurcationType t);

struct Bifurcation {
  BifurcationType type = BifurcationType::kFold;
  int after_point = 0;      // located between points after_point and after_point + 1
  double p = 0.0;
  Eigen::VectorXd x;
  double step_length = std::numeric_limits<double>::quiet_NaN();  // walkers: at the located point (mean)
  std::vector<double> step_lengths;  // walkers: each step's there (figures draw the branch through it)
  FloquetResult floquet;    // at the located point (event change: on the side of point after_point)
  FloquetResult floquet_after;  // event change only: just across the change (the multipliers jump there)
  Multiplier critical;      // the multiplier on the unit circle (+1, -1, or the pair's Im > 0 member);
                            // event change: none (value 0, empty vector)
  double accuracy = 0.0;    // width in p of the final bracket
  int corrections = 0;      // corrected points spent locating it
  bool located = true;      // false: the bracketing solve stopped early (see detail)
  std::string detail;       // e.g. "events H -> L", "multiplier pair at angle 1.047"
  NormalForm normal_form;   // fold, period doubling, Neimark-Sacker: the coefficient that decides what is born
                            // (normal_forms.hpp), filled in by BranchRun; not ok: not computed (see its detail)
};

enum class BranchEnd {
  kRunning,          // not ended (being computed)
  kReachedTarget,    // stopped exactly at the target parameter value
  kMaxPoints,        // the point budget is used up
  kFallBoundary,     // the map cannot be evaluated beyond here (no heel strike, invalid impact, fall);
                     // end_detail names the map's outcome
  kSolverFailed,     // the corrector failed down to the minimum step
  kParameterBound,   // stopped exactly at p_min or p_max (the key's documented range)
  kInterrupted,      // stopped by the caller (on_point returned false); can be resumed
  kClosedLoop,       // the branch came back to its first point (an isola or a loop): every point is known
  kBudgetExhausted,  // the compute budget (budget.*, returnmap/compute_budget.hpp) ran out: the points so
                     // far are kept and a rerun with a larger budget resumes; end_detail says which limit
};
const char* branch_end_name(BranchEnd e);

struct Branch {
  std::string parameter;
  std::vector<std::string> coordinates;
  int iterates = 1;                   // period of the points as orbits of the underlying map
  std::vector<BranchPoint> points;
  std::vector<Bifurcation> bifurcations;
  BranchEnd end = BranchEnd::kRunning;
  std::string end_outcome;            // fall boundary: the map's outcome name (no_heel_strike ...)
  std::string end_detail;
  long corrections = 0;               // corrected points computed (including failed attempts)
  long map_evaluations = 0;           // F evaluations with derivatives (F_x)
  long parameter_derivatives = 0;     // F_p evaluations among them (two more maps each for a walker)
};

nlohmann::json branch_to_json(const Branch& b);
Branch branch_from_json(const nlohmann::json& j);
nlohmann::json bifurcation_to_json(const Bifurcation& b);
Bifurcation bifurcation_from_json(const nlohmann::json& j);
nlohmann::json multiplier_to_json(const Multiplier& m);

// A one-screen summary: points, stable ranges, bifurcations with their parameters, the end reason.
std::string branch_summary(const Branch& b);

}  // namespace stridemap
