// The absorbing Markov chain's linear algebra for the mean first-passage time (Byl & Tedrake 2009):
// the expected steps before absorption m solve (I - T) m = T 1.
#include "chain_solve.hpp"

#include <Eigen/IterativeLinearSolvers>

namespace stridemap::robustness_detail {

Eigen::MatrixXd stationary_covariance(const Eigen::MatrixXd& L, const Eigen::MatrixXd& B, int max_iterations) {
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(L.rows(), L.rows());
  for (int it = 0; it < max_iterations; ++it) {
    const Eigen::MatrixXd next = L * S * L.transpose() + B;
    if ((next - S).norm() <= 1e-15 * next.norm()) break;
    S = next;
  }
  return S;
}

// BiCGSTAB (Jacobi-preconditioned) first: a sparse LU's fill-in on a large chain takes minutes and
// gigabytes; the LU only if BiCGSTAB does not reach its tolerance for every right-hand side.
std::vector<Eigen::VectorXd> solve_chain(const Eigen::SparseMatrix<double, Eigen::RowMajor>& M,
                                         const std::vector<Eigen::VectorXd>& rhs) {
  std::vector<Eigen::VectorXd> sol(rhs.size());
  Eigen::BiCGSTAB<Eigen::SparseMatrix<double, Eigen::RowMajor>> it(M);
  it.setTolerance(1e-13);
  it.setMaxIterations(20000);
  bool ok = true;
  for (size_t k = 0; k < rhs.size() && ok; ++k) {
    sol[k] = it.solve(rhs[k]);
    ok = it.info() == Eigen::Success;
  }
  if (!ok) {
    const Eigen::SparseMatrix<double> Mc = M;  // the LU wants columns
    Eigen::SparseLU<Eigen::SparseMatrix<double>> lu(Mc);
    for (size_t k = 0; k < rhs.size(); ++k) sol[k] = lu.solve(rhs[k]);
  }
  return sol;
}

}  // namespace stridemap::robustness_detail
