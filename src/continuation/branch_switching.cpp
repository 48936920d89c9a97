// From a period-doubling point to the branch of period-2 points (see the header).
#include "stridemap/continuation/branch_switching.hpp"

namespace stridemap {

Branch pd_to_doubled_branch(ParametricMap& doubled, const Bifurcation& pd, const ContinuationOptions& opt, int sign) {
  Branch br;
  br.parameter = doubled.parameter_name();
  br.coordinates = doubled.coordinate_names();
  br.iterates = doubled.iterates();
  const int n = doubled.dim();
  if (pd.type != BifurcationType::kPeriodDoubling || pd.critical.vector.size() != n) {
    br.end = BranchEnd::kSolverFailed;
    br.end_detail = "not a period-doubling point with its critical eigenvector";
    return br;
  }
  // The switch point itself: a fixed point of F o F (to the accuracy of the period-1 point), where
  // F o F has the multiplier (-1)^2 = +1.
  CorrectedPoint c0;
  c0.x = pd.x;
  c0.p = pd.p;
  c0.at = doubled.evaluate(pd.x, pd.p, true);
  ++br.map_evaluations;
  ++br.parameter_derivatives;
  if (!c0.at.ok) {
    br.end = BranchEnd::kFallBoundary;
    br.end_outcome = c0.at.outcome;
    br.end_detail = "F o F fails at the period-doubling point: " + c0.at.detail;
    return br;
  }
  c0.ok = true;
  BranchPoint a = make_branch_point(c0);
  // The eigenvalue -1 is real, so its eigenvector is real up to the normalisation's phase.
  Eigen::VectorXd v = pd.critical.vector.real();
  v /= v.norm();
  if (sign < 0) v = -v;
  a.tangent = Eigen::VectorXd::Zero(n + 1);
  a.tangent.head(n) = v;  // the period-2 branch leaves along v with dp/ds = 0 (a pitchfork of F o F)
  a.ds_next = opt.ds;
  a.label = "pd_switch";
  br.points.push_back(a);
  if (opt.on_point && !opt.on_point(br)) {
    br.end = BranchEnd::kInterrupted;
    return br;
  }
  return extend_branch(doubled, std::move(br), opt);
}

}  // namespace stridemap
