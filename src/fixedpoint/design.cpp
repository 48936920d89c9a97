// Gait design with Ceres (see the header).
#include "stridemap/fixedpoint/design.hpp"

#include <ceres/ceres.h>

#include <algorithm>
#include <cstdio>

namespace stridemap {

double gait_feature(const ReturnMap& map, const std::string& f, const Eigen::VectorXd& x, const MapEvaluation& ev) {
  const auto names = map.coordinate_names();
  const auto it = std::find(names.begin(), names.end(), f);
  if (it != names.end()) return x[it - names.begin()];
  const double n = static_cast<double>(map.steps_per_evaluation());
  if (f == "step_time") return ev.time / n;
  if (f == "step_length") return ev.length / n;
  if (f == "speed") return ev.length / ev.time;
  std::string known;
  for (const auto& c : names) known += c + ", ";
  throw ConfigError("--target: unknown feature '" + f + "' (known: " + known + "step_time, step_length, speed)");
}

namespace {

class DesignResidual final : public ceres::CostFunction {
 public:
  DesignResidual(ReturnMap& map, const std::vector<std::string>& keys, const std::vector<DesignTarget>& targets)
      : map_(map), keys_(keys), targets_(targets) {
    set_num_residuals(map.dim() + static_cast<int>(targets.size()));
    mutable_parameter_block_sizes()->push_back(map.dim());
    mutable_parameter_block_sizes()->push_back(static_cast<int>(keys.size()));
  }
  bool Evaluate(double const* const* par, double* residuals, double** jac) const override {
    const int n = map_.dim(), k = static_cast<int>(keys_.size()), m = static_cast<int>(targets_.size());
    const Eigen::Map<const Eigen::VectorXd> x(par[0], n), p(par[1], k);
    Eigen::VectorXd r;
    Eigen::MatrixXd Jx;
    if (!residual(x, p, jac && jac[0], r, &Jx)) return false;
    Eigen::Map<Eigen::VectorXd>(residuals, n + m) = r;
    using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
    if (jac && jac[0]) Eigen::Map<RowMajor>(jac[0], n + m, n) = Jx;
    if (jac && jac[1]) {
      Eigen::Map<RowMajor> Jp(jac[1], n + m, k);
      for (int j = 0; j < k; ++j) {
        const double h = 1e-6 * std::max(1.0, std::abs(p[j]));
        Eigen::VectorXd pp = p, pm = p, rp, rm;
        pp[j] += h;
        pm[j] -= h;
        if (!residual(x, pp, false, rp, nullptr) || !residual(x, pm, false, rm, nullptr)) return false;
        Jp.col(j) = (rp - rm) / (2.0 * h);
      }
      set(p);
    }
    return true;
  }

 private:
  void set(const Eigen::VectorXd& p) const {
    for (size_t j = 0; j < keys_.size(); ++j) map_.set_parameter(keys_[j], p[j]);
  }
  bool residual(const Eigen::VectorXd& x, const Eigen::VectorXd& p, bool want_jx, Eigen::VectorXd& r,
                Eigen::MatrixXd* Jx) const {
    const int n = map_.dim(), m = static_cast<int>(targets_.size());
    try {
      set(p);
    } catch (const ConfigError&) {
      return false;  // a parameter left its bounds: an invalid point for the trust region
    }
    const MapEvaluation ev = map_.evaluate(x, want_jx);
    if (!ev.ok) return false;
    r.resize(n + m);
    r.head(n) = ev.x_next - x;
    for (int i = 0; i < m; ++i) r[n + i] = gait_feature(map_, targets_[i].feature, x, ev) - targets_[i].value;
    if (want_jx) {
      Jx->resize(n + m, n);
      Jx->topRows(n) = ev.jacobian - Eigen::MatrixXd::Identity(n, n);
      // features' x-derivatives by central differences (cheap: they reuse nothing exact)
      for (int j = 0; j < n; ++j) {
        const double h = 1e-6 * std::max(1.0, std::abs(x[j]));
        Eigen::VectorXd xp = x, xm = x;
        xp[j] += h;
        xm[j] -= h;
        const MapEvaluation ep = map_.evaluate(xp, false), em = map_.evaluate(xm, false);
        if (!ep.ok || !em.ok) return false;
        for (int i = 0; i < m; ++i)
          (*Jx)(n + i, j) = (gait_feature(map_, targets_[i].feature, xp, ep) -
                             gait_feature(map_, targets_[i].feature, xm, em)) / (2.0 * h);
      }
    }
    return true;
  }

  ReturnMap& map_;
  std::vector<std::string> keys_;
  std::vector<DesignTarget> targets_;
};

}  // namespace

DesignResult design_gait(ReturnMap& map, const Eigen::VectorXd& x_guess, const std::vector<std::string>& keys,
                         const std::vector<DesignTarget>& targets, const FixedPointOptions& opt) {
  DesignResult res;
  res.free_keys = keys;
  for (const std::string& k : keys) {
    const ParamSpec* s = find_parameter(k);
    if (!s) throw ConfigError("--free: unknown config key '" + k + "' (did you mean '" + nearest_parameter(k) + "'?)");
    if (s->type != ParamType::kNumber) throw ConfigError("--free: '" + k + "' is not a numeric key");
  }
  {
    const MapEvaluation probe = map.evaluate(x_guess, false);
    for (const DesignTarget& t : targets) gait_feature(map, t.feature, x_guess, probe);  // validates names
  }
  Eigen::VectorXd x = x_guess, p(keys.size());
  for (size_t j = 0; j < keys.size(); ++j) p[j] = map.parameter(keys[j]);
  ceres::Problem problem;
  problem.AddResidualBlock(new DesignResidual(map, keys, targets), nullptr, x.data(), p.data());
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = opt.max_iterations;
  so.function_tolerance = 1e-30;
  so.gradient_tolerance = 1e-30;
  so.parameter_tolerance = 1e-15;
  so.logging_type = opt.verbose ? ceres::PER_MINIMIZER_ITERATION : ceres::SILENT;
  so.minimizer_progress_to_stdout = opt.verbose;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  res.iterations = static_cast<int>(summary.iterations.size()) - 1;
  for (size_t j = 0; j < keys.size(); ++j) map.set_parameter(keys[j], p[j]);
  res.parameters = p;
  res.x = x;
  const MapEvaluation ev = map.evaluate(x, false);
  if (!ev.ok) {
    res.reason = "the map fails at the final point: " + std::string(outcome_name(ev.outcome)) + " (" + ev.detail + ")";
    return res;
  }
  res.residual = (ev.x_next - x).cwiseAbs().maxCoeff();
  for (const DesignTarget& t : targets) {
    const double v = gait_feature(map, t.feature, x, ev);
    res.achieved.push_back({t.feature, v});
    res.residual = std::max(res.residual, std::abs(v - t.value));
  }
  res.converged = res.residual <= opt.tolerance;
  char residual[32];
  std::snprintf(residual, sizeof residual, "%.3g", res.residual);
  res.reason = res.converged ? "converged" : "no convergence: residual " + std::string(residual) + " (" +
                                                 summary.message + ")";
  return res;
}

}  // namespace stridemap
