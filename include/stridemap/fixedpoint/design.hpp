// Gait design: solve for free config parameters p (for example the paper's unstated E0 and virtual
// slope) together with the limit cycle x, so that the cycle has prescribed features:
//     P(x; p) - x = 0,   feature_i(x, p) - target_i = 0.
// Features: any coordinate name of the post-impact state (its value on the section, e.g. q2), or
// step_time, step_length, speed (means over the map's steps). Solved with Ceres (Levenberg-Marquardt);
// dP/dx is exact (sensitivities), dP/dp by central differences (the map is rebuilt per parameter).
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "stridemap/fixedpoint/fixed_point.hpp"

namespace stridemap {

struct DesignTarget {
  std::string feature;
  double value = 0.0;
};

struct DesignResult {
  bool converged = false;
  std::string reason;
  std::vector<std::string> free_keys;
  Eigen::VectorXd parameters;
  Eigen::VectorXd x;
  double residual = 0.0;  // max over fixed-point and target residuals
  int iterations = 0;
  std::vector<std::pair<std::string, double>> achieved;  // feature values at the solution
};

// Throws ConfigError for an unknown feature or a non-numeric key.
DesignResult design_gait(ReturnMap& map, const Eigen::VectorXd& x_guess, const std::vector<std::string>& free_keys,
                         const std::vector<DesignTarget>& targets, const FixedPointOptions& opt = {});

// Value of a feature at a map evaluation from x (see the header comment).
double gait_feature(const ReturnMap& map, const std::string& feature, const Eigen::VectorXd& x, const MapEvaluation& ev);

}  // namespace stridemap
