// Limit cycles as fixed points of a return map, P(x) = x, solved with Ceres (Levenberg-Marquardt).
//   single shooting:   unknown x, residual P(x) - x, exact Jacobian dP/dx - I (sensitivities and
//                      saltation matrices);
//   multiple shooting: one node per step of the map, x_0 ... x_{k-1}, residuals
//                      step_i(x_i) - x_{i+1} (the last one closes the orbit), a block-sparse Jacobian
//                      solved by Ceres' sparse normal Cholesky (SuiteSparse CHOLMOD). Each segment is one
//                      step, so the unstable growth a single shot accumulates over k steps is split up.
// A map evaluation that fails (a fall, no heel strike) is reported to Ceres as an invalid point, which
// shrinks the trust region: failure is a labelled outcome, never an exception.
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "stridemap/returnmap/return_map.hpp"

namespace stridemap {

struct FixedPointOptions {
  std::string method = "single";  // single | multiple
  int max_iterations = 60;
  double tolerance = 1e-8;        // accept when max |P(x) - x| is below this (map noise at rtol 1e-10
                                  // times the map's sensitivity is ~1e-9 for the simplest walker)
  bool verbose = false;
};

struct FixedPointResult {
  bool converged = false;
  std::string reason;            // why it stopped (converged, no convergence, map failed ...)
  Eigen::VectorXd x;             // the fixed point (post-impact state)
  double residual = 0.0;         // max |P(x) - x|
  int iterations = 0;
  int map_evaluations = 0;
  std::string method;
  MapEvaluation at;              // the map (with Jacobian) evaluated at x
};

FixedPointResult find_fixed_point(ReturnMap& map, const Eigen::VectorXd& guess, const FixedPointOptions& opt = {});

// A guess from simulation: iterate the map `evaluations` times from x (stops at a failure).
Eigen::VectorXd guess_by_iteration(ReturnMap& map, const Eigen::VectorXd& x, int evaluations, bool* ok = nullptr);

}  // namespace stridemap
