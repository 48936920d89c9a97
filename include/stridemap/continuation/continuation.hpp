// Pseudo-arclength continuation (PALC) of fixed points x = F(x, p), with bifurcation detection and
// location along the way.
//
// Unknowns u = (x, p) in R^{n+1}, residual G(u) = F(x, p) - x. From a point u_a with unit tangent t_a:
//   predictor  u = u_a + ds t_a
//   corrector  Newton on [G(u); t_a^T (u - u_a) - ds] = 0 with the bordered Jacobian [G_x G_p; t_a^T]
//   tangent    t_b solves [G_x G_p; t_a^T] t = [0; 1], normalised (keeps the orientation, so folds where
//              p turns back are followed without special treatment).
// Step control: grow by `grow` after an easy correction, halve on failure (Newton, a failed map
// evaluation, or a tangent that turns by more than max_angle), end below ds_min. A target or a bound
// on p that the step would cross is hit exactly (corrected at fixed p).
// Along the branch the test functions (branch.hpp) and the event sequence are compared between
// consecutive points; a change is located by a bracketing solve in the arclength s along t_a, each
// evaluation a corrected point: Brent's method on the test function (fold, period doubling,
// Neimark-Sacker), bisection on "same events as u_a" (event-sequence change). Intervals across an event
// change or a change in the number of structural zeros are not searched by the test functions (the map
// is not smooth there). A branch that comes back to its first point ends (closed loop).
// Accuracy: Bifurcation::accuracy is the final bracket's width in p; the true error also contains the
// corrector's: with noisy maps (walkers at integrator tolerance 1e-10) a test function or an event
// sequence evaluated within ~1e-10 of the change depends on where inside the Newton tolerance the
// corrector stopped (compass gait period doubling: bracket 1e-13, agreement with an independent
// bisection 4e-11).
//
// Derivatives: G_x at every Newton iterate; G_p (two more maps) at the iterates after the first, the
// first one starting from G_p extrapolated quadratically along the branch through the last three points
// (interpolated between a bracket's ends when locating), except next to a multiplier +1 (within 0.2),
// where the nearly singular G_x amplifies its error; the accepted point keeps its last iterate's G_p for
// the tangent.
//
// Determinism: a point depends only on the previous points (x, p, tangent, ds_next, G_p), all of which
// a branch's JSON keeps, so a branch cut short (max_points, interrupted) and extended later equals the
// uninterrupted branch bit for bit.
#pragma once

#include <functional>
#include <limits>

#include "stridemap/continuation/branch.hpp"
#include "stridemap/continuation/parametric_map.hpp"

namespace stridemap {

struct NewtonOptions {
  int max_iterations = 10;
  double tolerance = 1e-10;        // converged when max |F(x, p) - x| is below this
  double noise_tolerance = 1e-8;   // ... or below this when an iteration no longer halves it: the map's
                                   // noise floor (integrator tolerances times the map's sensitivity;
                                   // high-period unstable orbits amplify it)
  double max_correction = 1.0;     // a Newton update longer than this (inf-norm) is a divergence
};

struct ContinuationOptions {
  double parameter_scale = 1.0;  // sigma: arclength and tangents are measured in (x, p / sigma); a sigma
                                 // of the size of the parameter range makes steps comparable across keys
  double ds = 1e-2;            // first arclength step (Euclidean norm in (x, p / sigma))
  double ds_min = 1e-8;        // below this the branch ends (solver failed or fall boundary)
  double ds_max = 1e-1;        // largest step
  double grow = 1.5;           // step factor after a correction in <= easy_iterations iterations
  int easy_iterations = 3;
  double shrink = 0.5;         // step factor after a failure
  double max_angle = 0.5;      // rad: a step whose tangent turns more than this is redone smaller
  int direction = 0;           // initial sense of p: 0 toward the target (or increasing), +1, -1
  double target = std::numeric_limits<double>::quiet_NaN();  // stop exactly here (NaN: no target)
  double p_min = -std::numeric_limits<double>::infinity();   // stop exactly at these bounds
  double p_max = std::numeric_limits<double>::infinity();
  int max_points = 200;        // points on the branch, including the first
  NewtonOptions newton;
  bool detect_bifurcations = true;
  bool detect_events = true;   // locate changes of the walker's event sequence
  double locate_tolerance = 1e-11;  // bracketing solve: stop when the bracket in p is below
                                    // locate_tolerance * max(|p|, 1e-3) (or in s below 1e-15 relative)
  int locate_max_corrections = 80;
  // The corrector's first iterate of a step starts from dF/dp extrapolated along the branch (see
  // Derivatives above); false: from its own, two more maps for a walker.
  bool extrapolate_parameter_derivative = true;
  // Called after each new point; return false to stop (branch end: interrupted). Progress, checkpoints.
  std::function<bool(const Branch&)> on_point;
};

// From an initial guess (x0 at p0; corrected at fixed p0 first) to a branch of fixed points.
Branch isol_to_branch(ParametricMap& F, const Eigen::VectorXd& x0, double p0, const ContinuationOptions& opt);

// Continues an existing branch from its last point (a branch that ended with max_points or interrupted;
// any end reason is cleared). The result equals an uninterrupted run with the same options.
Branch extend_branch(ParametricMap& F, Branch branch, const ContinuationOptions& opt);

// A point on the branch at fixed p (Newton at fixed parameter from the guess x): the primitive used for
// targets, bounds and warm-started sweeps. ok = false when Newton fails.
struct CorrectedPoint {
  bool ok = false;
  std::string failure;       // "newton" or the map's outcome name
  std::string detail;
  Eigen::VectorXd x;
  double p = 0.0;
  int iterations = 0;
  ParametricEvaluation at;   // F with derivatives at the point
};
CorrectedPoint correct_at_parameter(ParametricMap& F, const Eigen::VectorXd& x, double p, const NewtonOptions& opt);

// The data of a branch point at a corrected point (multipliers, stability, test functions, walker data).
BranchPoint make_branch_point(const CorrectedPoint& c);

}  // namespace stridemap
