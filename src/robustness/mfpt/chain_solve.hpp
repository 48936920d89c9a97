// Linear algebra of the mean first-passage time's Markov chain (Byl & Tedrake 2009): the absorbing
// chain's expected steps, and the linearised stationary spread its metric is measured in. Not installed.
#pragma once

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <vector>

namespace stridemap::robustness_detail {

// The stationary covariance S = L S L^T + B of a stable L, by iteration from 0 to a relative change
// of 1e-15 (at most max_iterations).
Eigen::MatrixXd stationary_covariance(const Eigen::MatrixXd& L, const Eigen::MatrixXd& B, int max_iterations);

// Solves the absorbing chain's (I - T) x = r for each right-hand side, M = I - T.
std::vector<Eigen::VectorXd> solve_chain(const Eigen::SparseMatrix<double, Eigen::RowMajor>& M,
                                         const std::vector<Eigen::VectorXd>& rhs);

}  // namespace stridemap::robustness_detail
