// Fixed points of return maps with Ceres: single and multiple shooting (see the header).
#include "stridemap/fixedpoint/fixed_point.hpp"

#include <ceres/ceres.h>

#include <cstdio>

namespace stridemap {

namespace {

// The last map evaluation with a Jacobian, so that the final report of a solve does not integrate
// the sensitivities at the same point again (one evaluation with sensitivities is ~7x one without).
struct LastJacobianEvaluation {
  Eigen::VectorXd x;
  MapEvaluation ev;
  bool valid = false;
};

// Single shooting: r(x) = P(x) - x with the exact Jacobian dP/dx - I.
class FixedPointResidual final : public ceres::CostFunction {
 public:
  FixedPointResidual(ReturnMap& map, int* evaluations, LastJacobianEvaluation* last)
      : map_(map), evals_(evaluations), last_(last) {
    set_num_residuals(map.dim());
    mutable_parameter_block_sizes()->push_back(map.dim());
  }
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const int n = map_.dim();
    const Eigen::Map<const Eigen::VectorXd> x(parameters[0], n);
    const bool want = jacobians && jacobians[0];
    const MapEvaluation ev = map_.evaluate(x, want);
    ++*evals_;
    if (want && ev.ok) *last_ = {x, ev, true};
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
  LastJacobianEvaluation* last_;
};

// Multiple shooting, one residual block per segment j of the plan:
//   r_j = ( x_end_j(s_j, tau_j) - s_{j+1} ;  t_end_j(s_j, tau_j) - tau_{j+1} )
// with s the node states and tau the node step times (a node that starts a step has tau = 0 and no
// time unknown, and no time residual points at it). A plan of one segment closes on itself.
class ShootingResidual final : public ceres::CostFunction {
 public:
  ShootingResidual(ReturnMap& map, const ShootingSegment& seg, bool self, bool has_tau, bool next_has_tau,
                   int* evaluations)
      : map_(map), seg_(seg), self_(self), tau_(has_tau), next_tau_(next_has_tau), evals_(evaluations) {
    const int n = map.dim();
    set_num_residuals(n + (next_tau_ ? 1 : 0));
    auto* sizes = mutable_parameter_block_sizes();
    sizes->push_back(n);
    if (tau_) sizes->push_back(1);
    if (!self_) {
      sizes->push_back(n);
      if (next_tau_) sizes->push_back(1);
    }
  }
  bool Evaluate(double const* const* p, double* residuals, double** jacobians) const override {
    const int n = map_.dim(), m = num_residuals();
    int b = 0;
    const Eigen::Map<const Eigen::VectorXd> s(p[b++], n);
    const double t0 = tau_ ? p[b++][0] : 0.0;
    const int b_next = b;
    const Eigen::Map<const Eigen::VectorXd> next(self_ ? p[0] : p[b], n);
    const double t_next = (!self_ && next_tau_) ? p[b + 1][0] : 0.0;
    bool want = false;
    if (jacobians)
      for (int i = 0; i < static_cast<int>(parameter_block_sizes().size()); ++i) want = want || jacobians[i];
    const SegmentEvaluation ev = map_.evaluate_shooting_segment(seg_, s, t0, want);
    ++*evals_;
    if (!ev.ok) return false;
    Eigen::Map<Eigen::VectorXd> r(residuals, m);
    r.head(n) = ev.x_end - next;
    if (next_tau_) r[n] = ev.t_end - t_next;
    if (!want) return true;
    using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
    if (jacobians[0]) {
      Eigen::Map<RowMajor> J(jacobians[0], m, n);
      J.topRows(n) = ev.dx_dx0;
      if (self_) J.topRows(n) -= Eigen::MatrixXd::Identity(n, n);
      if (next_tau_) J.row(n) = ev.dt_dx0;
    }
    if (tau_ && jacobians[1]) {
      Eigen::Map<Eigen::VectorXd> J(jacobians[1], m);
      J.head(n) = ev.dx_dt0;
      if (next_tau_) J[n] = ev.dt_dt0;
    }
    if (self_) return true;
    if (jacobians[b_next]) {
      Eigen::Map<RowMajor> J(jacobians[b_next], m, n);
      J.setZero();
      J.topRows(n) = -Eigen::MatrixXd::Identity(n, n);
    }
    if (next_tau_ && jacobians[b_next + 1]) {
      Eigen::Map<Eigen::VectorXd> J(jacobians[b_next + 1], m);
      J.setZero();
      J[n] = -1.0;
    }
    return true;
  }

 private:
  ReturnMap& map_;
  ShootingSegment seg_;
  bool self_, tau_, next_tau_;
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
            const FixedPointOptions& opt, FixedPointResult& res, const LastJacobianEvaluation* last = nullptr) {
  res.iterations = static_cast<int>(summary.iterations.size()) - 1;
  res.x = x;
  if (last && last->valid && last->x == x) {  // the same bits: the same evaluation
    res.at = last->ev;
    res.map_evaluations = evals;
  } else {
    res.at = map.evaluate(x, true);
    res.map_evaluations = evals + 1;
  }
  if (!res.at.ok) {
    res.reason = "the map fails at the final point: " + std::string(outcome_name(res.at.outcome)) + " (" +
                 res.at.detail + ")";
    return;
  }
  res.residual = (res.at.x_next - x).cwiseAbs().maxCoeff();
  res.converged = res.residual <= opt.tolerance;
  char residual[32];
  std::snprintf(residual, sizeof residual, "%.3g", res.residual);
  res.reason = res.converged ? "converged"
                             : "no convergence: residual " + std::string(residual) + " after " +
                                   std::to_string(res.iterations) + " iterations (" + summary.message + ")";
}

FixedPointResult single_shooting(ReturnMap& map, const Eigen::VectorXd& guess, const FixedPointOptions& opt) {
  FixedPointResult res;
  res.method = "single";
  Eigen::VectorXd x = guess;
  int evals = 0;
  ceres::Problem problem;
  LastJacobianEvaluation last;
  problem.AddResidualBlock(new FixedPointResidual(map, &evals, &last), nullptr, x.data());
  ceres::Solver::Summary summary;
  StopAtNoiseFloor stop(opt.tolerance);
  ceres::Solve(solver_options(opt, false, &stop), &problem, &summary);
  finish(map, x, summary, evals, opt, res, &last);
  return res;
}

FixedPointResult multiple_shooting(ReturnMap& map, const Eigen::VectorXd& guess, const FixedPointOptions& opt) {
  FixedPointResult res;
  res.method = "multiple";
  ShootingPlan plan = map.shooting_plan(guess, opt.segments, opt.slices);
  int evals = static_cast<int>(plan.segments.size());
  if (!plan.ok) {  // no mode sequence from the guess: one node per step still works
    res.note = "segments per step: " + plan.detail;
    plan = map.shooting_plan(guess, "step", 1);
    evals += static_cast<int>(plan.segments.size());
  }
  const int k = static_cast<int>(plan.segments.size());
  res.segments = k;
  res.segmentation = plan.segments.front().end == SegmentEnd::kStep ? "step" : opt.segments;
  std::vector<Eigen::VectorXd> nodes = plan.states;
  std::vector<double> times = plan.times;
  ceres::Problem problem;
  for (int i = 0; i < k; ++i) {
    const int j = (i + 1) % k;
    const bool tau = !plan.segments[i].starts_step, next_tau = !plan.segments[j].starts_step;
    std::vector<double*> blocks = {nodes[i].data()};
    if (tau) blocks.push_back(&times[i]);
    if (j != i) {
      blocks.push_back(nodes[j].data());
      if (next_tau) blocks.push_back(&times[j]);
    }
    problem.AddResidualBlock(new ShootingResidual(map, plan.segments[i], j == i, tau, next_tau, &evals), nullptr,
                             blocks);
  }
  ceres::Solver::Summary summary;
  StopAtNoiseFloor stop(opt.tolerance);
  ceres::Solve(solver_options(opt, true, &stop), &problem, &summary);
  finish(map, nodes[0], summary, evals, opt, res);
  // The nodes match to the solver's tolerance, but a map evaluated in one piece integrates without the
  // nodes' restarts and differs by the integration error (3e-9 for 16 segments of the controlled
  // gait). A few single-shooting iterations from node 0, kept only if they lower the residual, make
  // the result a fixed point of the map itself; near the cycle this is safe even when it is unstable.
  if (res.at.ok && res.residual > 1e-12) {
    FixedPointOptions polish = opt;
    polish.max_iterations = 5;
    polish.tolerance = 1e-13;  // iterate to the noise floor; acceptance below uses opt.tolerance
    const FixedPointResult p = single_shooting(map, res.x, polish);
    if (p.at.ok && p.residual < res.residual) {
      char from[32];
      std::snprintf(from, sizeof from, "%.2e", res.residual);
      res.note += std::string(res.note.empty() ? "" : "; ") + "polished by " + std::to_string(p.iterations) +
                  " single-shooting iteration(s) from residual " + from;
      res.x = p.x;
      res.at = p.at;
      res.residual = p.residual;
      res.converged = p.residual <= opt.tolerance;
      res.iterations += p.iterations;
      res.map_evaluations += p.map_evaluations;
      if (res.converged) res.reason = "converged";
    }
  }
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
