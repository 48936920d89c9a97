// Fixed points of return maps with Ceres: single and multiple shooting (see the header).
#include "stridemap/fixedpoint/fixed_point.hpp"

#include <ceres/ceres.h>

namespace stridemap {

namespace {

// Single shooting: r(x) = P(x) - x with the exact Jacobian dP/dx - I.
class FixedPointResidual final : public ceres::CostFunction {
 public:
  FixedPointResidual(ReturnMap& map, int* evaluations) : map_(map), evals_(evaluations) {
    set_num_residuals(map.dim());
    mutable_parameter_block_sizes()->push_back(map.dim());
  }
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const int n = map_.dim();
    const Eigen::Map<const Eigen::VectorXd> x(parameters[0], n);
    const MapEvaluation ev = map_.evaluate(x, jacobians && jacobians[0]);
    ++*evals_;
    if (!ev.ok) return false;
    Eigen::Map<Eigen::VectorXd>(residuals, n) = ev.x_next - x;
    if (jacobians && jacobians[0]) {
      Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> J(jacobians[0], n, n);
      J = ev.jacobian - Eigen::MatrixXd::Identity(n, n);
    }
    return true;
  }

 private:
  ReturnMap& map_;
  int* evals_;
};

// Multiple shooting: r_k = G_k(s_k) - s_{k+1}, depending on two nodes (one when the chain has a single
// step, where it reduces to single shooting).
class SegmentResidual final : public ceres::CostFunction {
 public:
  SegmentResidual(ReturnMap& map, int k, bool closes_on_itself, int* evaluations)
      : map_(map), k_(k), self_(closes_on_itself), evals_(evaluations) {
    set_num_residuals(map.dim());
    mutable_parameter_block_sizes()->push_back(map.dim());
    if (!self_) mutable_parameter_block_sizes()->push_back(map.dim());
  }
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const int n = map_.dim();
    const Eigen::Map<const Eigen::VectorXd> s(parameters[0], n);
    const Eigen::Map<const Eigen::VectorXd> next(self_ ? parameters[0] : parameters[1], n);
    const bool want = jacobians && (jacobians[0] || (!self_ && jacobians[1]));
    const MapEvaluation ev = map_.evaluate_segment(k_, s, want);
    ++*evals_;
    if (!ev.ok) return false;
    Eigen::Map<Eigen::VectorXd>(residuals, n) = ev.x_next - next;
    using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
    if (jacobians && jacobians[0]) {
      Eigen::Map<RowMajor> J(jacobians[0], n, n);
      J = ev.jacobian;
      if (self_) J -= Eigen::MatrixXd::Identity(n, n);
    }
    if (!self_ && jacobians && jacobians[1]) Eigen::Map<RowMajor>(jacobians[1], n, n) = -Eigen::MatrixXd::Identity(n, n);
    return true;
  }

 private:
  ReturnMap& map_;
  int k_;
  bool self_;
  int* evals_;
};

// Stops Levenberg-Marquardt once the residual is at the map's noise floor: below 1e-12, or below the
// acceptance tolerance when a step fails to reduce it (further iterations would only shrink the trust
// region, each costing a map evaluation).
class StopAtNoiseFloor final : public ceres::IterationCallback {
 public:
  explicit StopAtNoiseFloor(double tolerance) : tol_(tolerance) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    const double r = std::sqrt(2.0 * s.cost);
    if (r < 1e-12 || (!s.step_is_successful && r < tol_)) return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
    return ceres::SOLVER_CONTINUE;
  }

 private:
  double tol_;
};

ceres::Solver::Options solver_options(const FixedPointOptions& opt, bool sparse, ceres::IterationCallback* stop) {
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  if (sparse && ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::SUITE_SPARSE)) {
    so.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
    so.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
  }
  so.max_num_iterations = opt.max_iterations;
  so.function_tolerance = 1e-30;
  so.gradient_tolerance = 1e-30;
  so.parameter_tolerance = 1e-15;
  so.minimizer_progress_to_stdout = opt.verbose;
  so.logging_type = opt.verbose ? ceres::PER_MINIMIZER_ITERATION : ceres::SILENT;
  so.num_threads = 1;
  so.callbacks.push_back(stop);
  return so;
}

void finish(ReturnMap& map, const Eigen::VectorXd& x, const ceres::Solver::Summary& summary, int evals,
            const FixedPointOptions& opt, FixedPointResult& res) {
  res.iterations = static_cast<int>(summary.iterations.size()) - 1;
  res.x = x;
  res.at = map.evaluate(x, true);
  res.map_evaluations = evals + 1;
  if (!res.at.ok) {
    res.reason = "the map fails at the final point: " + std::string(outcome_name(res.at.outcome)) + " (" +
                 res.at.detail + ")";
    return;
  }
  res.residual = (res.at.x_next - x).cwiseAbs().maxCoeff();
  res.converged = res.residual <= opt.tolerance;
  res.reason = res.converged ? "converged"
                             : "no convergence: residual " + std::to_string(res.residual) + " after " +
                                   std::to_string(res.iterations) + " iterations (" + summary.message + ")";
}

FixedPointResult single_shooting(ReturnMap& map, const Eigen::VectorXd& guess, const FixedPointOptions& opt) {
  FixedPointResult res;
  res.method = "single";
  Eigen::VectorXd x = guess;
  int evals = 0;
  ceres::Problem problem;
  problem.AddResidualBlock(new FixedPointResidual(map, &evals), nullptr, x.data());
  ceres::Solver::Summary summary;
  StopAtNoiseFloor stop(opt.tolerance);
  ceres::Solve(solver_options(opt, false, &stop), &problem, &summary);
  finish(map, x, summary, evals, opt, res);
  return res;
}

FixedPointResult multiple_shooting(ReturnMap& map, const Eigen::VectorXd& guess, const FixedPointOptions& opt) {
  FixedPointResult res;
  res.method = "multiple";
  const int k = map.steps_per_evaluation();
  std::vector<Eigen::VectorXd> nodes(k, guess);
  for (int i = 0; i + 1 < k; ++i) {  // initial nodes by simulation where it succeeds
    const MapEvaluation ev = map.evaluate_segment(i, nodes[i], false);
    nodes[i + 1] = ev.ok ? ev.x_next : nodes[i];
  }
  int evals = k;
  ceres::Problem problem;
  for (int i = 0; i < k; ++i) {
    if (k == 1) {
      problem.AddResidualBlock(new SegmentResidual(map, 0, true, &evals), nullptr, nodes[0].data());
    } else {
      problem.AddResidualBlock(new SegmentResidual(map, i, false, &evals), nullptr, nodes[i].data(),
                               nodes[(i + 1) % k].data());
    }
  }
  ceres::Solver::Summary summary;
  StopAtNoiseFloor stop(opt.tolerance);
  ceres::Solve(solver_options(opt, true, &stop), &problem, &summary);
  finish(map, nodes[0], summary, evals, opt, res);
  return res;
}

}  // namespace

FixedPointResult find_fixed_point(ReturnMap& map, const Eigen::VectorXd& guess, const FixedPointOptions& opt) {
  return opt.method == "multiple" ? multiple_shooting(map, guess, opt) : single_shooting(map, guess, opt);
}

Eigen::VectorXd guess_by_iteration(ReturnMap& map, const Eigen::VectorXd& x0, int evaluations, bool* ok) {
  Eigen::VectorXd x = x0;
  if (ok) *ok = true;
  for (int i = 0; i < evaluations; ++i) {
    const MapEvaluation ev = map.evaluate(x, false);
    if (!ev.ok) {
      if (ok) *ok = false;
      return x;
    }
    x = ev.x_next;
  }
  return x;
}

}  // namespace stridemap
