// Limit cycles as fixed points of a return map, P(x) = x, solved with Ceres (Levenberg-Marquardt).
//   single shooting:   unknown x, residual P(x) - x, exact Jacobian dP/dx - I (sensitivities and
//                      saltation matrices);
//   multiple shooting: the map cut into segments (returnmap/return_map.hpp: ShootingPlan): one per
//                      continuous mode (default: the hip lock starts a new one) and optionally each mode
//                      cut into time slices, or one per step. Unknowns: the node states s_j and, for
//                      nodes inside a step, their step times tau_j (time-dependent controllers);
//                      residuals x_end_j(s_j, tau_j) - s_{j+1} and t_end_j - tau_{j+1} (the last
//                      segment closes the orbit). The block-sparse Jacobian (exact: sensitivities,
//                      event-time derivatives, reset Jacobians) is solved by Ceres' sparse normal
//                      Cholesky (SuiteSparse CHOLMOD). Short segments split up the growth a single
//                      shot accumulates along an unstable orbit.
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
  std::string segments = "mode";  // multiple shooting: a segment per mode (hip lock) or per step
  int slices = 1;                 // multiple shooting: time slices per mode (segments = mode)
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
  int segments = 1;              // multiple shooting: number of segments (nodes)
  std::string segmentation;      // multiple shooting: "mode" or "step"
  std::string note;              // e.g. why the segmentation fell back to one per step
  MapEvaluation at;              // the map (with Jacobian) evaluated at x
};

FixedPointResult find_fixed_point(ReturnMap& map, const Eigen::VectorXd& guess, const FixedPointOptions& opt = {});

// A guess from simulation: iterate the map `evaluations` times from x (stops at a failure).
Eigen::VectorXd guess_by_iteration(ReturnMap& map, const Eigen::VectorXd& x, int evaluations, bool* ok = nullptr);

}  // namespace stridemap
