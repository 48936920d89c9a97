// Pseudo-arclength continuation with bifurcation detection and location (see the header).
#include "stridemap/continuation/continuation.hpp"

#include "stridemap/returnmap/compute_budget.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>

namespace stridemap {

namespace {

using Vec = Eigen::VectorXd;
using Mat = Eigen::MatrixXd;

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

// Continuation coordinates u = (x, p / sigma), sigma = ContinuationOptions::parameter_scale.
Vec join(const Vec& x, double p, double sigma) {
  Vec u(x.size() + 1);
  u.head(x.size()) = x;
  u[x.size()] = p / sigma;
  return u;
}

// Newton on [G(x, p); c^T u - d] = 0, G(x, p) = F(x, p) - x, p = sigma u_n, with the bordered Jacobian
// [G_x sigma G_p; c^T]. With a finite p_fixed, p is kept exactly at that value and (F_x - I) dx = -G is
// solved instead (targets and bounds are hit bit for bit).
// G_x is the map's at every iterate. G_p = F_p costs two parameter-shifted maps: the first iterate uses
// F_p_guess where one is given (extrapolated along the branch from the previous points' F_p, or
// interpolated between a bracket's ends), the later iterates their own. A guessed step that does not
// cut the residual tenfold (a good guess cuts it several hundredfold, as its own F_p does) is taken
// again from the first iterate with its own F_p. The accepted point keeps the previous iterate's F_p,
// one update away, for its tangent (its own where it is the first iterate).
CorrectedPoint newton(ParametricMap& F, Vec u, const Vec& c, double d, double sigma, const NewtonOptions& opt,
                      Branch* stats, double p_fixed = std::numeric_limits<double>::quiet_NaN(),
                      Vec F_p_guess = Vec()) {
  const int n = F.dim();
  const bool fixed = std::isfinite(p_fixed);
  CorrectedPoint r;
  if (stats) ++stats->corrections;
  double g_prev = std::numeric_limits<double>::infinity();
  Vec F_p_previous;  // computed at the previous iterate
  struct Kept {      // the first iterate, while its step used the guess
    Vec u;
    ParametricEvaluation ev;
    double g = 0.0;
  };
  std::optional<Kept> first;
  for (int it = 0;; ++it) {
    double p = fixed ? p_fixed : sigma * u[n];
    ParametricEvaluation ev = F.evaluate_x(u.head(n), p, true);
    if (stats) ++stats->map_evaluations;
    auto failed = [&](const ParametricEvaluation& e) {
      r.x = u.head(n);
      r.p = p;
      r.iterations = it;
      r.failure = e.outcome;
      r.detail = e.detail;
      return r;
    };
    if (!ev.ok && !first) return failed(ev);
    double g = ev.ok ? (ev.value - u.head(n)).cwiseAbs().maxCoeff() : std::numeric_limits<double>::infinity();
    if (first) {
      if (!(g <= 0.1 * first->g)) {  // the guessed step failed: the first iterate again, with its own F_p
        u = std::move(first->u);
        ev = std::move(first->ev);
        g = first->g;
        g_prev = std::numeric_limits<double>::infinity();
        p = sigma * u[n];
      }
      first.reset();
    }
    r.x = u.head(n);
    r.p = p;
    r.iterations = it;
    const Vec G = ev.value - u.head(n);
    const double constraint = fixed ? 0.0 : c.dot(u) - d;
    const bool at_noise_floor = g <= opt.noise_tolerance && g > 0.5 * g_prev;
    if ((g <= opt.tolerance || at_noise_floor) && std::abs(constraint) <= 1e-12 * (1.0 + std::abs(d))) {
      if (F_p_previous.size()) {
        ev.F_p = std::move(F_p_previous);
      } else {
        F.add_parameter_derivative(u.head(n), p, ev);
        if (stats) ++stats->parameter_derivatives;
        if (!ev.ok) return failed(ev);
      }
      r.ok = true;
      r.at = std::move(ev);
      return r;
    }
    if (it >= opt.max_iterations) {
      r.failure = "newton";
      r.detail = "no convergence in " + std::to_string(it) + " iterations (residual " + fmt(g) + ")";
      return r;
    }
    g_prev = g;
    Vec du = Vec::Zero(n + 1);
    if (fixed) {
      du.head(n) = (ev.F_x - Mat::Identity(n, n)).fullPivLu().solve(-G);
    } else {
      Mat J(n + 1, n + 1);
      J.topLeftCorner(n, n) = ev.F_x - Mat::Identity(n, n);
      J.row(n) = c.transpose();
      Vec res(n + 1);
      res << G, constraint;
      const bool guessed = it == 0 && F_p_guess.size() == n;
      if (guessed) {
        J.topRightCorner(n, 1) = sigma * F_p_guess;
        du = J.fullPivLu().solve(-res);
      }
      if (!guessed || !du.allFinite() || du.cwiseAbs().maxCoeff() > opt.max_correction) {
        F.add_parameter_derivative(u.head(n), p, ev);
        if (stats) ++stats->parameter_derivatives;
        if (!ev.ok) return failed(ev);
        F_p_previous = ev.F_p;
        J.topRightCorner(n, 1) = sigma * ev.F_p;
        du = J.fullPivLu().solve(-res);
      } else {
        first = Kept{u, std::move(ev), g};
      }
      F_p_guess.resize(0);
    }
    if (!du.allFinite() || du.cwiseAbs().maxCoeff() > opt.max_correction) {
      r.failure = "newton";
      r.detail = "diverged (update " + fmt(du.cwiseAbs().maxCoeff()) + ")";
      return r;
    }
    u += du;
  }
}

// Whether a guessed F_p may start the corrector near point a: G_x = F_x - I amplifies F_p's error by
// up to 1 / min |mu - 1| over the multipliers, so not near a fold or a branch point.
bool F_p_guess_safe(const BranchPoint& a) {
  for (const Multiplier& m : a.floquet.multipliers)
    if (std::abs(m.value - 1.0) < 0.2) return false;
  return a.parameter_derivative.size() > 0;
}

// Unit tangent from [G_x sigma G_p; t_prev^T] t = e_{n+1}: orthogonal to the residual's gradient, same
// sense as t_prev.
Vec bordered_tangent(const ParametricEvaluation& at, const Vec& t_prev, double sigma) {
  const int n = static_cast<int>(at.F_x.rows());
  Mat J(n + 1, n + 1);
  J.topLeftCorner(n, n) = at.F_x - Mat::Identity(n, n);
  J.topRightCorner(n, 1) = sigma * at.F_p;
  J.row(n) = t_prev.transpose();
  Vec rhs = Vec::Zero(n + 1);
  rhs[n] = 1.0;
  Vec t = J.fullPivLu().solve(rhs);
  return t / t.norm();
}

// Unit null vector of [G_x sigma G_p] (for a first point, where no previous tangent fixes the sense).
Vec null_tangent(const ParametricEvaluation& at, double sigma) {
  const int n = static_cast<int>(at.F_x.rows());
  Mat J(n, n + 1);
  J.leftCols(n) = at.F_x - Mat::Identity(n, n);
  J.col(n) = sigma * at.F_p;
  Eigen::JacobiSVD<Mat> svd(J, Eigen::ComputeFullV);
  Vec t = svd.matrixV().col(n);
  return t / t.norm();
}

bool sign_change(double a, double b) { return std::isfinite(a) && std::isfinite(b) && ((a < 0) != (b < 0)); }

// The parameter limits a step from pa to pb crosses (target, p_min, p_max): the first one on the way.
struct Limit {
  bool crossed = false;
  double value = 0.0;
  BranchEnd end = BranchEnd::kRunning;
};
Limit crossed_limit(double pa, double pb, const ContinuationOptions& opt) {
  Limit best;
  double best_f = 2.0;
  auto consider = [&](double L, BranchEnd e) {
    if (!std::isfinite(L) || pa == L) return;
    if (!((pa < L && pb >= L) || (pa > L && pb <= L))) return;
    const double f = (L - pa) / (pb - pa);
    if (f < best_f) {
      best_f = f;
      best = {true, L, e};
    }
  };
  consider(opt.target, BranchEnd::kReachedTarget);
  consider(opt.p_min, BranchEnd::kParameterBound);
  consider(opt.p_max, BranchEnd::kParameterBound);
  return best;
}

double test_value(const TestFunctions& t, BifurcationType k) {
  switch (k) {
    case BifurcationType::kFold:
    case BifurcationType::kBranchPoint: return t.fold;
    case BifurcationType::kPeriodDoubling: return t.period_doubling;
    default: return t.neimark_sacker;
  }
}

// The interval between two consecutive points: corrected points at arclength s along t_a.
struct Interval {
  ParametricMap& F;
  const BranchPoint& a;
  const BranchPoint& b;
  const ContinuationOptions& opt;
  Branch& stats;
  Vec ua, ub, ta;
  double sb;
  Interval(ParametricMap& F_, const BranchPoint& a_, const BranchPoint& b_, const ContinuationOptions& o, Branch& st)
      : F(F_), a(a_), b(b_), opt(o), stats(st) {
    ua = join(a.x, a.p, opt.parameter_scale);
    ub = join(b.x, b.p, opt.parameter_scale);
    ta = a.tangent;
    sb = ta.dot(ub - ua);
  }
  CorrectedPoint at(double s) {
    const Vec guess = ua + (s / sb) * (ub - ua);
    Vec F_p;
    if (opt.extrapolate_parameter_derivative && F_p_guess_safe(a) && F_p_guess_safe(b))
      F_p = a.parameter_derivative + (s / sb) * (b.parameter_derivative - a.parameter_derivative);
    return newton(F, guess, ta, ta.dot(ua) + s, opt.parameter_scale, opt.newton, &stats,
                  std::numeric_limits<double>::quiet_NaN(), F_p);
  }
  double p_tolerance(double p) const { return opt.locate_tolerance * std::max(std::abs(p), 1e-3); }
};

Multiplier critical_multiplier(const FloquetResult& f, BifurcationType k, bool* complex_pair) {
  Multiplier best;
  double dist = std::numeric_limits<double>::infinity();
  if (complex_pair) *complex_pair = false;
  for (const Multiplier& m : f.multipliers) {
    double d = 0.0;
    if (k == BifurcationType::kPeriodDoubling) {
      d = std::abs(m.value + 1.0);
    } else if (k == BifurcationType::kNeimarkSacker) {
      if (m.value.imag() < 0.0) continue;  // the pair's Im > 0 member stands for it
      d = std::abs(m.abs() - 1.0);
    } else {
      d = std::abs(m.value - 1.0);
    }
    if (d < dist) {
      dist = d;
      best = m;
    }
  }
  if (k == BifurcationType::kNeimarkSacker && complex_pair) {
    // a complex pair of modulus ~1, not a neutral saddle (two real multipliers with product 1)
    *complex_pair = std::abs(best.value.imag()) > 1e-9 && dist < 1e-4;
  }
  return best;
}

// Brent's method (zeroin) in s on the test function; every evaluation a corrected point on the branch.
// B is the best estimate, C the other end of the bracket, A the previous B.
struct Node {
  double s, f, p;
  BranchPoint point;
};
void locate_test(Interval& iv, BifurcationType kind, Bifurcation& out, double* s_found) {
  Node A{0.0, test_value(iv.a.tests, kind), iv.a.p, iv.a};
  Node B{iv.sb, test_value(iv.b.tests, kind), iv.b.p, iv.b};
  Node C = A;
  double d = B.s - A.s, e = d;
  int used = 0;
  bool located = false;
  std::string why;
  while (true) {
    if ((B.f < 0) == (C.f < 0)) {
      C = A;
      d = e = B.s - A.s;
    }
    if (std::abs(C.f) < std::abs(B.f)) {
      A = B;
      B = C;
      C = A;
    }
    const double tol_s = 4e-16 * std::abs(B.s) + 1e-15 * std::abs(iv.sb);
    const double m = 0.5 * (C.s - B.s);
    if (B.f == 0.0 || std::abs(C.p - B.p) <= iv.p_tolerance(B.p) || std::abs(m) <= tol_s) {
      located = true;
      break;
    }
    if (used >= iv.opt.locate_max_corrections) {
      why = "bracketing solve stopped after " + std::to_string(used) + " corrections";
      break;
    }
    if (std::abs(e) >= tol_s && std::abs(A.f) > std::abs(B.f)) {
      double p, q;
      const double s = B.f / A.f;
      if (A.s == C.s) {  // secant
        p = 2.0 * m * s;
        q = 1.0 - s;
      } else {  // inverse quadratic interpolation
        const double qa = A.f / C.f, r = B.f / C.f;
        p = s * (2.0 * m * qa * (qa - r) - (B.s - A.s) * (r - 1.0));
        q = (qa - 1.0) * (r - 1.0) * (s - 1.0);
      }
      if (p > 0) q = -q;
      p = std::abs(p);
      if (2.0 * p < std::min(3.0 * m * q - std::abs(tol_s * q), std::abs(e * q))) {
        e = d;
        d = p / q;
      } else {  // interpolation not acceptable: bisect
        d = m;
        e = m;
      }
    } else {
      d = m;
      e = m;
    }
    A = B;
    const double s_new = B.s + (std::abs(d) > tol_s ? d : (m > 0 ? tol_s : -tol_s));
    const CorrectedPoint c = iv.at(s_new);
    ++used;
    if (!c.ok) {
      why = "corrector failed at s = " + fmt(s_new) + ": " + c.failure + " " + c.detail;
      break;
    }
    B.point = make_branch_point(c);
    B = Node{s_new, test_value(B.point.tests, kind), c.p, B.point};
  }
  out.type = kind;
  out.p = B.p;
  out.x = B.point.x;
  out.step_length = B.point.step_length;
  out.step_lengths = B.point.step_lengths;
  out.floquet = B.point.floquet;
  out.accuracy = std::abs(C.p - B.p);
  out.corrections = used;
  out.located = located;
  out.detail = why;
  *s_found = B.s;
}

// Bisection in s on "same event sequence as point a".
void locate_event(Interval& iv, Bifurcation& out, double* s_found) {
  double lo = 0.0, hi = iv.sb, plo = iv.a.p, phi = iv.b.p;
  BranchPoint before = iv.a, after = iv.b;
  int used = 0;
  out.located = true;
  while (std::abs(phi - plo) > iv.p_tolerance(0.5 * (plo + phi)) && std::abs(hi - lo) > 1e-15 * std::abs(iv.sb)) {
    if (used >= iv.opt.locate_max_corrections) {
      out.located = false;
      out.detail = "bisection stopped after " + std::to_string(used) + " corrections; ";
      break;
    }
    const double mid = 0.5 * (lo + hi);
    const CorrectedPoint c = iv.at(mid);
    ++used;
    if (!c.ok) {
      out.located = false;
      out.detail = "corrector failed at s = " + fmt(mid) + " (" + c.failure + " " + c.detail + "); ";
      break;
    }
    if (c.at.events == iv.a.events) {
      lo = mid;
      plo = c.p;
      before = make_branch_point(c);
    } else {
      hi = mid;
      phi = c.p;
      after = make_branch_point(c);
    }
  }
  out.type = BifurcationType::kEventSequenceChanged;
  out.p = 0.5 * (plo + phi);
  out.x = before.x;
  out.step_length = before.step_length;
  out.step_lengths = before.step_lengths;
  out.floquet = before.floquet;
  out.floquet_after = after.floquet;
  out.accuracy = std::abs(phi - plo);
  out.corrections = used;
  out.detail += "events " + iv.a.events + " -> " + after.events;
  if (after.events != iv.b.events) out.detail += " (" + iv.b.events + " at the next point)";
  *s_found = 0.5 * (lo + hi);
}

void detect(ParametricMap& F, const BranchPoint& a, const BranchPoint& b, int index, const ContinuationOptions& opt,
            Branch& br) {
  Interval iv(F, a, b, opt, br);
  if (!(iv.sb > 0.0)) return;
  std::vector<std::pair<double, Bifurcation>> found;
  if (opt.detect_events && a.events != b.events) {
    Bifurcation f;
    double s = 0.0;
    locate_event(iv, f, &s);
    f.after_point = index;
    found.emplace_back(s, f);
  }
  const bool smooth = a.events == b.events && a.floquet.multipliers.size() == b.floquet.multipliers.size();
  if (opt.detect_bifurcations && smooth) {
    std::vector<BifurcationType> kinds;
    // at a period-doubling switch point the doubled map has the multiplier +1 by construction
    if (a.label != "pd_switch" && sign_change(a.tests.fold, b.tests.fold)) kinds.push_back(BifurcationType::kFold);
    if (sign_change(a.tests.period_doubling, b.tests.period_doubling))
      kinds.push_back(BifurcationType::kPeriodDoubling);
    if (sign_change(a.tests.neimark_sacker, b.tests.neimark_sacker)) kinds.push_back(BifurcationType::kNeimarkSacker);
    for (BifurcationType k : kinds) {
      Bifurcation f;
      double s = 0.0;
      locate_test(iv, k, f, &s);
      bool pair = true;
      f.critical = critical_multiplier(f.floquet, k, &pair);
      if (k == BifurcationType::kNeimarkSacker && !pair) continue;  // neutral saddle: no bifurcation
      if (k == BifurcationType::kFold && (a.tangent[a.tangent.size() - 1] > 0) == (b.tangent[b.tangent.size() - 1] > 0))
        f.type = BifurcationType::kBranchPoint;  // the parameter does not turn back: a branch point
      if (k == BifurcationType::kNeimarkSacker) {
        const std::string d = "angle " + fmt(f.critical.angle()) + " rad";
        f.detail = f.detail.empty() ? d : d + "; " + f.detail;
      }
      f.after_point = index;
      found.emplace_back(s, f);
    }
  }
  std::sort(found.begin(), found.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
  for (auto& [s, f] : found) br.bifurcations.push_back(std::move(f));
}

// One PALC step from the last point: the next point, or an end reason.
struct StepOutcome {
  bool ok = false;
  BranchPoint point;
  BranchEnd end = BranchEnd::kRunning;  // the branch ends with (or instead of) this point
  std::string outcome, detail;
};

StepOutcome step(ParametricMap& F, const BranchPoint& a, const ContinuationOptions& opt, Branch& br) {
  const int n = F.dim();
  const double sigma = opt.parameter_scale;
  const Vec ua = join(a.x, a.p, sigma);
  const Vec& ta = a.tangent;
  const Vec none;
  double ds = a.ds_next;
  std::string failure, detail;
  bool map_failure = false;
  StepOutcome out;
  // F_p at the predicted point ua + ds ta, extrapolated from this point's and the previous ones' (empty
  // without two: the corrector computes its own)
  const size_t m = br.points.size();
  auto usable = [&](size_t back) {  // the point `back` before a, smooth with it and with its F_p
    return m > back && br.points[m - 1 - back].parameter_derivative.size() == n &&
           br.points[m - 1 - back].events == a.events;
  };
  auto F_p_ahead = [&](double step) {
    if (!opt.extrapolate_parameter_derivative || !usable(0) || !usable(1) || !F_p_guess_safe(a)) return Vec();
    const BranchPoint& b1 = br.points[m - 2];
    const double s1 = -(ua - join(b1.x, b1.p, sigma)).norm();
    if (!(s1 < 0.0)) return Vec();
    if (!usable(2)) return Vec(a.parameter_derivative + (step / -s1) * (a.parameter_derivative - b1.parameter_derivative));
    const BranchPoint& b2 = br.points[m - 3];
    const double s2 = s1 - (join(b1.x, b1.p, sigma) - join(b2.x, b2.p, sigma)).norm();
    if (!(s2 < s1)) return Vec();
    // Lagrange through (0, a), (s1, b1), (s2, b2) at s = step
    const double l0 = (step - s1) * (step - s2) / (s1 * s2), l1 = step * (step - s2) / (s1 * (s1 - s2)),
                 l2 = step * (step - s1) / (s2 * (s2 - s1));
    return Vec(l0 * a.parameter_derivative + l1 * b1.parameter_derivative + l2 * b2.parameter_derivative);
  };
  // the point at a limit L (target or bound) on the segment from ua to u (whose parameter is p_u)
  auto at_limit = [&](const Limit& lim, const Vec& u, double p_u) {
    Vec guess = ua + ((lim.value - a.p) / (p_u - a.p)) * (u - ua);
    guess[n] = lim.value / sigma;
    return newton(F, guess, none, 0.0, sigma, opt.newton, &br, lim.value);
  };
  while (true) {
    if (!(ds >= opt.ds_min)) {
      out.end = map_failure ? BranchEnd::kFallBoundary : BranchEnd::kSolverFailed;
      out.outcome = failure;
      out.detail = "step below ds_min = " + fmt(opt.ds_min) + " at " + F.parameter_name() + " = " + fmt(a.p) +
                   "; last failure: " + failure + (detail.empty() ? "" : " (" + detail + ")");
      return out;
    }
    const Vec pred = ua + ds * ta;
    Limit lim = crossed_limit(a.p, sigma * pred[n], opt);
    CorrectedPoint c;
    if (lim.crossed) {
      c = at_limit(lim, pred, sigma * pred[n]);
      if (c.ok && (join(c.x, c.p, sigma) - pred).norm() > 2.0 * ds) {
        c.ok = false;
        c.failure = "newton";
        c.detail = "the point at the limit is not near the predicted one";
      }
    } else {
      c = newton(F, pred, ta, ta.dot(ua) + ds, sigma, opt.newton, &br, std::numeric_limits<double>::quiet_NaN(),
                 F_p_ahead(ds));
      if (c.ok) {
        lim = crossed_limit(a.p, c.p, opt);  // the corrected point overshoots a limit: hit it exactly
        if (lim.crossed) c = at_limit(lim, join(c.x, c.p, sigma), c.p);
      }
    }
    if (!c.ok) {
      failure = c.failure;
      detail = c.detail;
      map_failure = c.failure != "newton";
      ds *= opt.shrink;
      continue;
    }
    const Vec tb = bordered_tangent(c.at, ta, sigma);
    const double angle = std::acos(std::clamp(ta.dot(tb), -1.0, 1.0));
    if (!tb.allFinite() || (!lim.crossed && angle > opt.max_angle)) {
      failure = "newton";
      detail = "tangent turned by " + fmt(angle) + " rad in one step";
      map_failure = false;
      ds *= opt.shrink;
      continue;
    }
    out.ok = true;
    out.point = make_branch_point(c);
    out.point.tangent = tb;
    out.point.newton_iterations = c.iterations;
    out.point.ds_next = c.iterations <= opt.easy_iterations ? std::min(ds * opt.grow, opt.ds_max) : ds;
    if (lim.crossed) {
      out.end = lim.end;
      out.point.label = lim.end == BranchEnd::kReachedTarget ? "target" : "bound";
    }
    return out;
  }
}

// The last step passed the first point again, in the same sense: the branch is a closed curve.
bool closes_loop(const Branch& br, double sigma) {
  if (br.points.size() < 4) return false;
  const BranchPoint &first = br.points.front(), &a = br.points[br.points.size() - 2], &b = br.points.back();
  const Vec u0 = join(first.x, first.p, sigma), ua = join(a.x, a.p, sigma), ub = join(b.x, b.p, sigma);
  const double step = (ub - ua).norm();
  // the first point lies within the last step's reach, ahead of a and not ahead of b
  return (ub - u0).norm() <= step && (u0 - ua).dot(ub - ua) > 0.0 && first.tangent.dot(b.tangent) > 0.0;
}

}  // namespace

CorrectedPoint correct_at_parameter(ParametricMap& F, const Eigen::VectorXd& x, double p, const NewtonOptions& opt) {
  return newton(F, join(x, p, 1.0), Vec(), 0.0, 1.0, opt, nullptr, p);
}

BranchPoint make_branch_point(const CorrectedPoint& c) {
  BranchPoint b;
  b.p = c.p;
  b.x = c.x;
  b.newton_iterations = c.iterations;
  b.floquet = floquet_multipliers(c.at.F_x, c.at.structural_zeros, c.at.structural_explanation);
  b.tests = test_functions(b.floquet);
  b.period = c.at.time;
  b.step_length = c.at.step_length;
  b.step_lengths = c.at.step_lengths;
  b.events = c.at.events;
  b.parameter_derivative = c.at.F_p;
  return b;
}

Branch isol_to_branch(ParametricMap& F, const Eigen::VectorXd& x0, double p0, const ContinuationOptions& opt) {
  Branch br;
  br.parameter = F.parameter_name();
  br.coordinates = F.coordinate_names();
  br.iterates = F.iterates();
  const int n = F.dim();
  const double sigma = opt.parameter_scale;
  const CorrectedPoint c = newton(F, join(x0, p0, sigma), Vec(), 0.0, sigma, opt.newton, &br, p0);
  if (!c.ok) {
    br.end = c.failure == "newton" ? BranchEnd::kSolverFailed : BranchEnd::kFallBoundary;
    br.end_outcome = c.failure;
    br.end_detail = "no fixed point at " + F.parameter_name() + " = " + fmt(p0) + ": " + c.detail;
    return br;
  }
  BranchPoint a = make_branch_point(c);
  a.tangent = null_tangent(c.at, sigma);
  int sense = opt.direction;
  if (sense == 0) sense = std::isfinite(opt.target) && opt.target < p0 ? -1 : 1;
  if (a.tangent[n] * sense < 0) a.tangent = -a.tangent;
  a.ds_next = opt.ds;
  a.label = "start";
  br.points.push_back(a);
  if (opt.target == p0) {
    br.end = BranchEnd::kReachedTarget;
    return br;
  }
  if (opt.on_point && !opt.on_point(br)) {
    br.end = BranchEnd::kInterrupted;
    return br;
  }
  return extend_branch(F, std::move(br), opt);
}

Branch extend_branch(ParametricMap& F, Branch br, const ContinuationOptions& opt) {
  br.end = BranchEnd::kRunning;
  br.end_outcome.clear();
  br.end_detail.clear();
  if (br.points.empty()) {
    br.end = BranchEnd::kSolverFailed;
    br.end_detail = "no starting point";
    return br;
  }
  while (true) {
    if (static_cast<int>(br.points.size()) >= opt.max_points) {
      br.end = BranchEnd::kMaxPoints;
      br.end_detail = std::to_string(br.points.size()) + " points";
      break;
    }
    const BranchPoint a = br.points.back();
    StepOutcome s;
    const size_t bifurcations_before = br.bifurcations.size();
    try {  // a spent budget ends the branch after its last whole point (step and detection from a are redone on resume)
      s = step(F, a, opt, br);
      if (s.ok) detect(F, a, s.point, static_cast<int>(br.points.size()) - 1, opt, br);
    } catch (const BudgetExhausted& e) {
      br.bifurcations.erase(br.bifurcations.begin() + static_cast<long>(bifurcations_before), br.bifurcations.end());
      br.end = BranchEnd::kBudgetExhausted;
      br.end_detail = e.what();
      break;
    }
    if (!s.ok) {
      br.end = s.end;
      br.end_outcome = s.outcome;
      br.end_detail = s.detail;
      break;
    }
    br.points.push_back(std::move(s.point));
    if (s.end == BranchEnd::kRunning && closes_loop(br, opt.parameter_scale)) {
      br.end = BranchEnd::kClosedLoop;
      br.end_detail = "back at the first point after " + std::to_string(br.points.size()) + " points";
      break;
    }
    if (s.end != BranchEnd::kRunning) {
      br.end = s.end;
      br.end_detail = F.parameter_name() + " = " + fmt(br.points.back().p);
      break;
    }
    if (opt.on_point && !opt.on_point(br)) {
      br.end = BranchEnd::kInterrupted;
      br.end_detail = "after " + std::to_string(br.points.size()) + " points";
      break;
    }
  }
  return br;
}

}  // namespace stridemap
