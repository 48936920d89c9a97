// The Markov chain of the mean first-passage time on sampled states (robustness.mfpt.chain =
// sampled; see mfpt_sampled.cpp). Not installed: used by mfpt.cpp only.
#pragma once

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <string>
#include <vector>

#include "measure_common.hpp"

namespace stridemap::robustness_detail {

struct SampledChainSetup {
  Eigen::VectorXd xs;          // the cycle's post-impact state (the start, node 0)
  int side = 1;
  bool biped = false;          // mirror the end state to the starting side
  Eigen::MatrixXd A;           // dP/dx at the cycle
  Eigen::VectorXd bh;          // dP/dh at the cycle (landing height)
  double sd = 0.0;             // terrain height standard deviation
  std::vector<double> h, p;    // terrain nodes and their probabilities
  double spacing = 0.5;        // robustness.mfpt.spacing
  double off_weight = 0.1;     // robustness.mfpt.spacing_own_weight
  double radius = 100.0;       // robustness.mfpt.radius
  long max_nodes = 200000;     // robustness.mfpt.max_nodes
  long min_nodes = 0;          // robustness.mfpt.min_nodes
  int refine_rounds = 8;       // robustness.mfpt.refine_rounds
  double refine_fraction = 0.1;  // robustness.mfpt.refine_fraction
  std::string tag;             // the roughness's tag in the journals' names
};


struct SampledChainResult {
  bool complete = false;       // false: a stage stopped before its end (stop_after, other ranks)
  long computed = 0, resumed = 0;
  json entry;                  // markov, markov_states, markov_exit_probability, ...
};

// The stationary covariance S = L S L^T + B of a stable L, by iteration (mfpt.cpp).
Eigen::MatrixXd stationary_covariance(const Eigen::MatrixXd& L, const Eigen::MatrixXd& B, int max_iterations);

// Solves the absorbing chain's (I - T) x = r for each right-hand side, M = I - T (mfpt.cpp).
std::vector<Eigen::VectorXd> solve_chain(const Eigen::SparseMatrix<double, Eigen::RowMajor>& M,
                                         const std::vector<Eigen::VectorXd>& rhs);

SampledChainResult sampled_chain(const Config& config, const Config& sweeps_config, const SweepOptions& base,
                                 const SampledChainSetup& setup);

}  // namespace stridemap::robustness_detail
