// Dense linear solve A x = b for double and for forward-mode dual numbers (ceres::Jet), used where
// a model needs a linear system solved inside automatically differentiated code (the impact, Eq. 2).
//
// Why not Eigen's LU on Jets: Eigen's triangular solves skip a row whose right-hand side compares
// equal to zero, and a Jet compares by its value alone, so a value that happens to be exactly 0.0
// with a nonzero derivative loses that derivative. It happened: the biped3d reset Jacobian's column
// for qd3 (exactly 0 before impact with the hip locked) came out wrong by 0.5 at one tolerance and
// right at another. Here the value is solved in double and every derivative direction by implicit
// differentiation, dx = A^{-1} (db - dA x), with the same factorisation.
#pragma once

#include <Eigen/Dense>
#include <type_traits>

namespace stridemap {

template <class T, int n>
Eigen::Matrix<T, n, 1> dense_solve(const Eigen::Matrix<T, n, n>& A, const Eigen::Matrix<T, n, 1>& b) {
  if constexpr (std::is_floating_point_v<T>) {
    return A.partialPivLu().solve(b);
  } else {
    constexpr int D = decltype(T::v)::RowsAtCompileTime;
    Eigen::Matrix<double, n, n> A0;
    Eigen::Matrix<double, n, 1> b0;
    for (int i = 0; i < n; ++i) {
      b0[i] = b[i].a;
      for (int j = 0; j < n; ++j) A0(i, j) = A(i, j).a;
    }
    const Eigen::PartialPivLU<Eigen::Matrix<double, n, n>> lu(A0);
    const Eigen::Matrix<double, n, 1> x0 = lu.solve(b0);
    Eigen::Matrix<double, n, D> rhs;
    for (int i = 0; i < n; ++i) {
      rhs.row(i) = b[i].v.transpose();
      for (int j = 0; j < n; ++j) rhs.row(i) -= A(i, j).v.transpose() * x0[j];
    }
    const Eigen::Matrix<double, n, D> dx = lu.solve(rhs);
    Eigen::Matrix<T, n, 1> x;
    for (int i = 0; i < n; ++i) {
      x[i].a = x0[i];
      x[i].v = dx.row(i).transpose();
    }
    return x;
  }
}

}  // namespace stridemap
