// Floquet multipliers of a limit cycle: the eigenvalues of the return map's Jacobian at its fixed
// point, computed two ways:
//   exact    the Jacobian from forward sensitivities composed with saltation matrices (the map's own
//            evaluate(x, true));
//   finite   central differences of the map, column j with steps h_j and h_j / 2, h_j = h max(1, |x_j|),
//            combined by Richardson extrapolation (error O(h^4)). Walking maps are strongly nonlinear
//            (the simplest walker's plain central difference at h = 1e-4 is off by 4e-4); with the
//            default h = 1e-4 at integrator tolerances 1e-12 the truncation is ~1e-12 and the
//            integrator's step-selection noise ~ tol / h ~ 1e-8.
// Multipliers that vanish for structural reasons (ReturnMap::structural_zero_count) are separated from
// the others: they are the smallest in modulus and must be ~0; if they are not, the split is flagged.
// Pitfall: for a k-fold map the Jacobian is a product of k factors; its small eigenvalues lose relative
// accuracy as the factors' conditioning multiplies, which is one reason to prefer the step map for
// symmetric gaits.
#pragma once

#include <Eigen/Dense>
#include <complex>
#include <string>
#include <vector>

#include "stridemap/returnmap/return_map.hpp"

namespace stridemap {

struct Multiplier {
  std::complex<double> value;
  Eigen::VectorXcd vector;  // right eigenvector, normalised to unit 2-norm, largest entry real positive
  double abs() const { return std::abs(value); }
  double angle() const { return std::arg(value); }
};

struct FloquetResult {
  std::vector<Multiplier> multipliers;  // non-trivial, sorted by decreasing modulus
  std::vector<Multiplier> trivial;      // structural zeros
  int expected_trivial = 0;
  bool trivial_split_ok = true;         // the structural ones are indeed ~0 (|lambda| < 1e-6)
  std::string trivial_explanation;
  double spectral_radius = 0.0;         // over the non-trivial multipliers
  bool stable = false;                  // spectral radius < 1
};

FloquetResult floquet_multipliers(const Eigen::MatrixXd& jacobian, int structural_zeros,
                                  const std::string& explanation = "");

// Central-difference Jacobian of the map at x, Richardson-extrapolated from steps h_j and h_j / 2 with
// h_j = h max(1, |x_j|) (fails with ok = false if a perturbed evaluation fails). The 4n evaluations
// are independent and run on `threads` threads (0: all cores), each with its own copy of the map;
// the result does not depend on the thread count (each evaluation is a pure function of its point).
Eigen::MatrixXd finite_difference_jacobian(ReturnMap& map, const Eigen::VectorXd& x, double h, bool* ok,
                                           int threads = 0);

// Largest distance between two multiplier sets (matched greedily by nearest value).
double multiplier_distance(const std::vector<Multiplier>& a, const std::vector<Multiplier>& b);

}  // namespace stridemap
