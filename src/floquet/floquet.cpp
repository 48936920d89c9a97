// Floquet multipliers from a return-map Jacobian (see the header).
#include "stridemap/floquet/floquet.hpp"

#include <algorithm>
#include <memory>
#include <vector>

#include "stridemap/parallel/work_list.hpp"

namespace stridemap {

FloquetResult floquet_multipliers(const Eigen::MatrixXd& J, int structural_zeros, const std::string& explanation) {
  FloquetResult f;
  f.expected_trivial = structural_zeros;
  f.trivial_explanation = explanation;
  Eigen::EigenSolver<Eigen::MatrixXd> es(J, true);
  std::vector<Multiplier> all;
  for (int i = 0; i < J.rows(); ++i) {
    Multiplier m;
    m.value = es.eigenvalues()[i];
    m.vector = es.eigenvectors().col(i);
    m.vector.normalize();
    int imax = 0;
    m.vector.cwiseAbs().maxCoeff(&imax);
    if (std::abs(m.vector[imax]) > 0) m.vector *= std::conj(m.vector[imax]) / std::abs(m.vector[imax]);
    all.push_back(m);
  }
  std::sort(all.begin(), all.end(), [](const Multiplier& a, const Multiplier& b) {
    if (a.abs() != b.abs()) return a.abs() > b.abs();
    return a.value.imag() > b.value.imag();
  });
  const int n = static_cast<int>(all.size());
  const int z = std::min(structural_zeros, n);
  f.multipliers.assign(all.begin(), all.end() - z);
  f.trivial.assign(all.end() - z, all.end());
  for (const Multiplier& m : f.trivial)
    if (m.abs() > 1e-6) f.trivial_split_ok = false;
  f.spectral_radius = f.multipliers.empty() ? 0.0 : f.multipliers.front().abs();
  f.stable = f.spectral_radius < 1.0;
  return f;
}

Eigen::MatrixXd finite_difference_jacobian(ReturnMap& map, const Eigen::VectorXd& x, double h, bool* ok,
                                           int threads) {
  const int n = map.dim();
  // evaluation e = 4 j + 2 s + sign: coordinate j, step h_j / (1 + s), sign +/-
  const int tasks = 4 * n;
  std::vector<Eigen::VectorXd> images(tasks);
  std::vector<char> good(tasks, 0);
  const int workers = work_list_threads(tasks, threads);
  std::vector<std::unique_ptr<ReturnMap>> copies;  // worker 0 evaluates on `map` itself
  for (int t = 1; t < workers; ++t) copies.push_back(map.clone());
  run_work_list(
      tasks,
      [&](int worker) -> WorkItem {
        ReturnMap& m = worker == 0 ? map : *copies[worker - 1];
        return [&](long e) {
          const int j = static_cast<int>(e / 4), s = static_cast<int>((e / 2) % 2);
          const double hj = h * std::max(1.0, std::abs(x[j])) / (1 + s);
          Eigen::VectorXd xe = x;
          xe[j] += (e % 2 == 0) ? hj : -hj;
          const MapEvaluation ev = m.evaluate(xe, false);
          good[e] = ev.ok;
          if (ev.ok) images[e] = ev.x_next;
        };
      },
      {workers, {}});

  Eigen::MatrixXd J(n, n);
  if (ok) *ok = true;
  for (int j = 0; j < n; ++j) {
    const double hj = h * std::max(1.0, std::abs(x[j]));
    if (!(good[4 * j] && good[4 * j + 1] && good[4 * j + 2] && good[4 * j + 3])) {
      if (ok) *ok = false;
      J.col(j).setConstant(std::numeric_limits<double>::quiet_NaN());
      continue;
    }
    const Eigen::VectorXd d1 = (images[4 * j] - images[4 * j + 1]) / (2.0 * hj);
    const Eigen::VectorXd d2 = (images[4 * j + 2] - images[4 * j + 3]) / hj;  // step hj / 2
    J.col(j) = (4.0 * d2 - d1) / 3.0;  // Richardson: the h^2 terms cancel
  }
  return J;
}

double multiplier_distance(const std::vector<Multiplier>& a, const std::vector<Multiplier>& b) {
  if (a.size() != b.size()) return std::numeric_limits<double>::infinity();
  std::vector<bool> used(b.size(), false);
  double worst = 0.0;
  for (const Multiplier& m : a) {
    double best = std::numeric_limits<double>::infinity();
    size_t bi = 0;
    for (size_t i = 0; i < b.size(); ++i)
      if (!used[i] && std::abs(m.value - b[i].value) < best) {
        best = std::abs(m.value - b[i].value);
        bi = i;
      }
    used[bi] = true;
    worst = std::max(worst, best);
  }
  return worst;
}

}  // namespace stridemap
