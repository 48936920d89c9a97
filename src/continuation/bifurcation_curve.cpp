// Fold and period-doubling curves by pseudo-arclength continuation of the minimally augmented system,
// with codimension-two points detected and located along them (method in the header).
#include "stridemap/continuation/bifurcation_curve.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <stdexcept>

namespace stridemap {

namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

struct Curve {  // the problem: F, its critical multiplier, the parameter scales, the borders
  TwoParameterMap& F;
  NormalFormType type;
  double lambda;  // +1 fold, -1 period doubling (unused for Neimark-Sacker)
  Eigen::Vector2d scale;
  VectorXd b, c;  // fold / period doubling: borders of A
  MatrixXd B, Cb;  // Neimark-Sacker: the n x 2 borders of M = A^2 - 2 kappa A + I
  std::array<int, 2> rows{0, 3};  // Neimark-Sacker: which entries of the 2 x 2 G (column-major) are equations
  double h = 1e-5;  // difference step of the Jacobian derivatives
  bool ns() const { return type == NormalFormType::kNeimarkSacker; }
  int unknowns() const { return F.dim() + (ns() ? 3 : 2); }  // z = (x, p1 / s1, p2 / s2 [, kappa])
};

VectorXd x_of(const VectorXd& z, int n) { return z.head(n); }
Eigen::Vector2d p_of(const Curve& C, const VectorXd& z, int n) { return z.segment(n, 2).cwiseProduct(C.scale); }
double kappa_of(const Curve& C, const VectorXd& z) { return C.ns() ? z[C.F.dim() + 2] : NAN; }

struct Residual {
  bool ok = false;
  std::string outcome;
  VectorXd G;  // n + 1
  MatrixXd J;  // (n + 1) x (n + 2), in the scaled unknowns
  MatrixXd F_x;
  VectorXd v, w;     // fold / period doubling: right and left null vectors of the bordered A
  MatrixXd V, W;     // Neimark-Sacker: the same for M
  Eigen::Vector4d G4 = Eigen::Vector4d::Zero();  // Neimark-Sacker: all of G, column-major
  MatrixXd J4;       // and its derivatives (4 x (n + 3))
};

bool bordered_solve(const MatrixXd& A, const VectorXd& b, const VectorXd& c, VectorXd* v, double* g) {
  const int n = static_cast<int>(A.rows());
  MatrixXd M(n + 1, n + 1);
  M << A, b, c.transpose(), 0.0;
  VectorXd rhs = VectorXd::Zero(n + 1);
  rhs[n] = 1.0;
  Eigen::FullPivLU<MatrixXd> lu(M);
  if (!lu.isInvertible()) return false;
  const VectorXd s = lu.solve(rhs);
  *v = s.head(n);
  *g = s[n];
  return true;
}

// D_u F_x = d/dt F_x(x + t u) at t = 0, by central differences along u / |u|
bool directional_jacobian(Curve& C, const VectorXd& x, const Eigen::Vector2d& p, const VectorXd& u, MatrixXd* out) {
  const double un = u.norm();
  if (un == 0.0) {
    *out = MatrixXd::Zero(x.size(), x.size());
    return true;
  }
  const VectorXd d = u / un;
  const TwoParameterEvaluation a = C.F.evaluate_x(x + C.h * d, p, true), b = C.F.evaluate_x(x - C.h * d, p, true);
  if (!a.ok || !b.ok) return false;
  *out = (a.F_x - b.F_x) * (un / (2.0 * C.h));
  return true;
}

// F_x at p +- h_k e_k, both sides, for the parameter derivatives of the defining function
bool parameter_jacobians(Curve& C, const VectorXd& x, const Eigen::Vector2d& p, int k, MatrixXd* dA) {
  const double hk = 1e-6 * std::max(1.0, std::abs(p[k]));
  Eigen::Vector2d pp = p, pm = p;
  pp[k] += hk;
  pm[k] -= hk;
  const TwoParameterEvaluation a = C.F.evaluate_x(x, pp, true), b = C.F.evaluate_x(x, pm, true);
  if (!a.ok || !b.ok) return false;
  *dA = (a.F_x - b.F_x) / (2.0 * hk);
  return true;
}

// [M B ; C^T 0] [V ; G] = [0 ; I_2] (Neimark-Sacker's 2 x 2 bordering)
bool bordered_solve2(const MatrixXd& M, const MatrixXd& B, const MatrixXd& Cb, MatrixXd* V, Eigen::Matrix2d* G) {
  const int n = static_cast<int>(M.rows());
  MatrixXd K(n + 2, n + 2);
  K << M, B, Cb.transpose(), Eigen::Matrix2d::Zero();
  MatrixXd rhs = MatrixXd::Zero(n + 2, 2);
  rhs.bottomRows(2).setIdentity();
  Eigen::FullPivLU<MatrixXd> lu(K);
  if (!lu.isInvertible()) return false;
  const MatrixXd s = lu.solve(rhs);
  *V = s.topRows(n);
  *G = s.bottomRows(2);
  return true;
}

// Fold / period doubling: G = [F - x ; g], g from the bordered A = F_x - lambda I.
Residual residual_fold_flip(Curve& C, const VectorXd& z, bool jacobian) {
  Residual r;
  const int n = C.F.dim();
  const VectorXd x = x_of(z, n);
  const Eigen::Vector2d p = p_of(C, z, n);
  TwoParameterEvaluation e = C.F.evaluate_x(x, p, true);
  if (e.ok && jacobian) C.F.add_parameter_derivatives(x, p, e);  // F_p for the Jacobian only
  if (!e.ok) {
    r.outcome = e.outcome;
    return r;
  }
  const MatrixXd I = MatrixXd::Identity(n, n);
  const MatrixXd A = e.F_x - C.lambda * I;
  double g = 0.0, g2 = 0.0;
  if (!bordered_solve(A, C.b, C.c, &r.v, &g) || !bordered_solve(A.transpose(), C.c, C.b, &r.w, &g2)) {
    r.outcome = "singular_bordered_system";
    return r;
  }
  r.F_x = e.F_x;
  r.G.resize(n + 1);
  r.G << e.value - x, g;
  if (jacobian) {
    r.J.resize(n + 1, n + 2);
    r.J.topLeftCorner(n, n) = e.F_x - I;
    r.J.topRightCorner(n, 2) = e.F_p * C.scale.asDiagonal();
    // g_z = -w^T A_z v; in x, w^T (A_x dx) v = w^T (D_v F_x) dx by the symmetry of B
    MatrixXd D;
    if (!directional_jacobian(C, x, p, r.v, &D)) {
      r.outcome = "derivative_failed";
      return r;
    }
    r.J.block(n, 0, 1, n) = -(r.w.transpose() * D);
    for (int k = 0; k < 2; ++k) {
      if (!parameter_jacobians(C, x, p, k, &D)) {
        r.outcome = "derivative_failed";
        return r;
      }
      r.J(n, n + k) = -r.w.dot(D * r.v) * C.scale[k];
    }
  }
  r.ok = true;
  r.outcome = "ok";
  return r;
}

// Neimark-Sacker: G = [F - x ; G_rows], G the 2 x 2 block of the bordered M = A^2 - 2 kappa A + I
// (A = F_x), which has rank n - 2 exactly where A has multipliers e^{+-i theta}, kappa = cos theta
// (Govaerts, Ghaziani, Kuznetsov, Meijer, SIAM J. Sci. Comput. 29 (2007) 2644, Sec. 3.3). All four
// entries are computed (r.G4, r.J4) so the two best-conditioned ones can be chosen.
// G_z(l, k) = -W_l^T M_z V_k with M_z = A_z A + A A_z - 2 kappa A_z, M_kappa = -2 A; in x, by the
// symmetry of B: W_l^T M_x[dx] V_k = (W_l^T D_{A V_k} F_x + (A^T W_l - 2 kappa W_l)^T D_{V_k} F_x) dx.
Residual residual_neimark_sacker(Curve& C, const VectorXd& z, bool jacobian) {
  Residual r;
  const int n = C.F.dim();
  const VectorXd x = x_of(z, n);
  const Eigen::Vector2d p = p_of(C, z, n);
  const double kappa = kappa_of(C, z);
  TwoParameterEvaluation e = C.F.evaluate_x(x, p, true);
  if (e.ok && jacobian) C.F.add_parameter_derivatives(x, p, e);  // F_p for the Jacobian only
  if (!e.ok) {
    r.outcome = e.outcome;
    return r;
  }
  const MatrixXd I = MatrixXd::Identity(n, n);
  const MatrixXd& A = e.F_x;
  const MatrixXd M = A * A - 2.0 * kappa * A + I;
  MatrixXd V, W;
  Eigen::Matrix2d G, H;
  if (!bordered_solve2(M, C.B, C.Cb, &V, &G) || !bordered_solve2(M.transpose(), C.Cb, C.B, &W, &H)) {
    r.outcome = "singular_bordered_system";
    return r;
  }
  r.F_x = e.F_x;
  r.V = V;
  r.W = W;
  r.G4 = Eigen::Map<const Eigen::Vector4d>(G.data());
  r.G.resize(n + 2);
  r.G << e.value - x, r.G4[C.rows[0]], r.G4[C.rows[1]];
  if (jacobian) {
    r.J4 = MatrixXd::Zero(4, n + 3);
    std::array<MatrixXd, 2> Dv, Dav;
    for (int k = 0; k < 2; ++k)
      if (!directional_jacobian(C, x, p, V.col(k), &Dv[k]) ||
          !directional_jacobian(C, x, p, A * V.col(k), &Dav[k])) {
        r.outcome = "derivative_failed";
        return r;
      }
    std::array<MatrixXd, 2> Ap;
    for (int k = 0; k < 2; ++k)
      if (!parameter_jacobians(C, x, p, k, &Ap[k])) {
        r.outcome = "derivative_failed";
        return r;
      }
    for (int k = 0; k < 2; ++k)
      for (int l = 0; l < 2; ++l) {
        const int row = l + 2 * k;  // G(l, k), column-major as in G4
        const VectorXd wl = W.col(l), vk = V.col(k);
        r.J4.block(row, 0, 1, n) =
            -(wl.transpose() * Dav[k] + (A.transpose() * wl - 2.0 * kappa * wl).transpose() * Dv[k]);
        for (int j = 0; j < 2; ++j) {
          const MatrixXd Mp = Ap[j] * A + A * Ap[j] - 2.0 * kappa * Ap[j];
          r.J4(row, n + j) = -wl.dot(Mp * vk) * C.scale[j];
        }
        r.J4(row, n + 2) = 2.0 * wl.dot(A * vk);
      }
    r.J.resize(n + 2, n + 3);
    r.J.topRows(n) << e.F_x - I, e.F_p * C.scale.asDiagonal(), VectorXd::Zero(n);
    r.J.row(n) = r.J4.row(C.rows[0]);
    r.J.row(n + 1) = r.J4.row(C.rows[1]);
  }
  r.ok = true;
  r.outcome = "ok";
  return r;
}

Residual residual(Curve& C, const VectorXd& z, bool jacobian) {
  return C.ns() ? residual_neimark_sacker(C, z, jacobian) : residual_fold_flip(C, z, jacobian);
}

// Neimark-Sacker: the two entries of G whose rows, with F - x, give the best-conditioned Jacobian
// (largest smallest singular value), chosen again whenever the borders move.
void choose_rows(Curve& C, const VectorXd& z) {
  if (!C.ns()) return;
  const int n = C.F.dim();
  const Residual r = residual_neimark_sacker(C, z, true);
  if (!r.ok) return;
  double best = -1.0;
  for (int a = 0; a < 4; ++a)
    for (int b = a + 1; b < 4; ++b) {
      MatrixXd J(n + 2, n + 3);
      J << r.J.topRows(n), r.J4.row(a), r.J4.row(b);
      const double s = Eigen::JacobiSVD<MatrixXd>(J).singularValues().minCoeff();
      if (s > best) {
        best = s;
        C.rows = {a, b};
      }
    }
}

// The borders follow the null spaces of the point just accepted.
void update_borders(Curve& C, const VectorXd& z) {
  const Residual r = residual(C, z, false);
  if (!r.ok) return;
  if (C.ns()) {
    C.B = Eigen::HouseholderQR<MatrixXd>(r.W).householderQ() * MatrixXd::Identity(r.W.rows(), 2);
    C.Cb = Eigen::HouseholderQR<MatrixXd>(r.V).householderQ() * MatrixXd::Identity(r.V.rows(), 2);
    choose_rows(C, z);
  } else {
    C.b = r.w / r.w.norm();
    C.c = r.v / r.v.norm();
  }
}

// Newton on [G(z); t^T (z - z0) - s] from z0 + s t (or on G with z[fixed] kept, p2 by default, when t is
// empty).
bool correct(Curve& C, VectorXd& z, const VectorXd& z0, const VectorXd& t, double s, double tol, int* iterations,
             std::string* outcome, int fixed = -1) {
  const int n = C.F.dim(), N = C.unknowns();
  for (int it = 0; it < 12; ++it) {
    const Residual r = residual(C, z, true);
    if (!r.ok) {
      *outcome = r.outcome;
      return false;
    }
    MatrixXd M(N, N);
    VectorXd rhs(N);
    if (t.size() > 0) {
      M << r.J, t.transpose();
      rhs << r.G, t.dot(z - z0) - s;
    } else {  // one unknown fixed
      M << r.J, VectorXd::Unit(N, fixed < 0 ? n + 1 : fixed).transpose();
      rhs << r.G, 0.0;
    }
    if (r.G.cwiseAbs().maxCoeff() < tol && it > 0) {
      *iterations = it;
      return true;
    }
    const VectorXd dz = M.fullPivLu().solve(-rhs);
    if (!dz.allFinite() || dz.cwiseAbs().maxCoeff() > 1.0) {
      *outcome = "newton_diverged";
      return false;
    }
    z += dz;
  }
  *outcome = "newton_not_converged";
  return false;
}

VectorXd tangent(Curve& C, const VectorXd& z, const VectorXd& previous) {
  const int N = C.unknowns();
  const Residual r = residual(C, z, true);
  if (!r.ok) return {};
  MatrixXd M(N, N);
  M << r.J, previous.transpose();
  VectorXd rhs = VectorXd::Zero(N);
  rhs[N - 1] = 1.0;
  VectorXd t = M.fullPivLu().solve(rhs);
  return t / t.norm();
}

CurvePoint make_point(Curve& C, const VectorXd& z, bool normal_forms) {
  const int n = C.F.dim();
  CurvePoint q;
  q.x = x_of(z, n);
  q.p = p_of(C, z, n);
  q.kappa = kappa_of(C, z);
  const TwoParameterEvaluation e = C.F.evaluate_x(q.x, q.p, true);
  if (e.ok) {
    Eigen::EigenSolver<MatrixXd> es(e.F_x, false);
    for (int i = 0; i < n; ++i) q.multipliers.push_back(es.eigenvalues()[i]);
    std::sort(q.multipliers.begin(), q.multipliers.end(),
              [](std::complex<double> a, std::complex<double> b) { return std::abs(a) > std::abs(b); });
  }
  if (normal_forms) q.normal_form = normal_form(C.F, q.x, q.p, C.type);
  return q;
}

// The test functions of the codimension-two points (header), in a fixed order, the normal-form
// coefficient last.
struct TestFunctions {
  std::vector<std::string> names;
  std::vector<double> values;
};

// The multipliers without the critical one(s): lambda (fold, flip) or the pair kappa +- sqrt(kappa^2 - 1).
std::vector<std::complex<double>> other_multipliers(const Curve& C, const CurvePoint& q) {
  std::vector<std::complex<double>> other = q.multipliers;
  std::vector<std::complex<double>> critical;
  if (C.ns()) {
    const std::complex<double> root = std::sqrt(std::complex<double>(q.kappa * q.kappa - 1.0));
    critical = {q.kappa + root, q.kappa - root};
  } else {
    critical = {C.lambda};
  }
  for (const std::complex<double>& mu : critical) {
    if (other.empty()) break;
    other.erase(std::min_element(other.begin(), other.end(),
                                 [&](auto a, auto b) { return std::abs(a - mu) < std::abs(b - mu); }));
  }
  return other;
}

TestFunctions test_functions(const Curve& C, const CurvePoint& q) {
  const std::vector<std::complex<double>> other = other_multipliers(C, q);
  std::complex<double> minus_one = 1.0, plus_one = 1.0, ns = 1.0;  // prod (mu - 1), prod (mu + 1), prod (mu_i mu_j - 1)
  for (size_t i = 0; i < other.size(); ++i) {
    minus_one *= other[i] - 1.0;
    plus_one *= other[i] + 1.0;
    for (size_t j = i + 1; j < other.size(); ++j) ns *= other[i] * other[j] - 1.0;
  }
  TestFunctions t;
  const std::string coefficient = C.type == NormalFormType::kFold             ? "cusp"
                                  : C.type == NormalFormType::kPeriodDoubling ? "generalised_flip"
                                                                              : "chenciner";
  if (C.type == NormalFormType::kFold) {
    t.names = {"resonance_1_1", "fold_flip", "fold_neimark_sacker"};
    t.values = {minus_one.real(), plus_one.real(), ns.real()};
  } else if (C.type == NormalFormType::kPeriodDoubling) {
    t.names = {"resonance_1_2", "fold_flip", "flip_neimark_sacker"};
    t.values = {plus_one.real(), minus_one.real(), ns.real()};
  } else {
    t.names = {"resonance_1_1",       "resonance_1_2",       "resonance_1_3",        "resonance_1_4",
               "fold_neimark_sacker", "flip_neimark_sacker", "double_neimark_sacker"};
    t.values = {q.kappa - 1.0, q.kappa + 1.0, q.kappa + 0.5, q.kappa,
                minus_one.real(), plus_one.real(), ns.real()};
  }
  if (q.normal_form.ok) {
    t.names.push_back(coefficient);
    t.values.push_back(q.normal_form.coefficient);
  }
  return t;
}

size_t multiplier_tests(const Curve& C) { return C.ns() ? 7 : 3; }

// A neutral saddle (real multipliers with product 1) changes the sign of the Neimark-Sacker tests too:
// a genuine Neimark-Sacker point of the other multipliers has a complex pair on the unit circle.
bool genuine(const Curve& C, const std::string& type, const CurvePoint& q) {
  const bool pair_test = C.ns() ? type == "double_neimark_sacker" : type.find("neimark_sacker") != std::string::npos;
  if (!pair_test) return true;
  for (const auto& m : other_multipliers(C, q))
    if (std::abs(m.imag()) > 1e-8 && std::abs(std::abs(m) - 1.0) < 1e-6) return true;
  return false;
}

// Illinois (regula falsi) on the test function k in the arclength from the point za along t. A test
// that changes sign through a pole (the Lyapunov coefficient at a 1:3 resonance) is not a root: the
// located value must not exceed both ends of the bracket. One that jumps is located and labelled.
bool locate(Curve& C, const VectorXd& za, const VectorXd& t, double s_hi, size_t k, double fa, double fb,
            const CurveOptions& o, Codim2Point* out) {
  double lo = 0.0, hi = s_hi, flo = fa, fhi = fb, f_best = NAN;
  int side = 0;
  VectorXd z_best;
  for (int it = 0; it < 100 && hi - lo > o.locate_tolerance; ++it) {
    double s = (lo * fhi - hi * flo) / (fhi - flo);
    if (!(s > lo && s < hi)) s = 0.5 * (lo + hi);
    VectorXd z = za + s * t;
    int iterations = 0;
    std::string why;
    if (!correct(C, z, za, t, s, o.tolerance, &iterations, &why)) return false;
    const CurvePoint q = make_point(C, z, k >= multiplier_tests(C));
    const TestFunctions f = test_functions(C, q);
    if (k >= f.values.size()) return false;
    const double fs = f.values[k];
    z_best = z;
    f_best = fs;
    if ((fs > 0) == (flo > 0)) {
      lo = s;
      flo = fs;
      if (side == -1) fhi *= 0.5;
      side = -1;
    } else {
      hi = s;
      fhi = fs;
      if (side == 1) flo *= 0.5;
      side = 1;
    }
    if (fs == 0.0) break;
  }
  // through a pole the value grows far beyond both ends of the bracket; through a jump it stays at
  // their size (to the coefficient's own accuracy, hence the margin)
  if (z_best.size() == 0 || !(std::abs(f_best) <= 2.0 * std::max(std::abs(fa), std::abs(fb)))) return false;
  out->at = make_point(C, z_best, o.normal_forms);
  out->accuracy = hi - lo;
  // A coefficient that changes sign by a jump, not through zero (still a tenth of its size on both
  // sides where the bracket has closed): a discontinuity of the map's higher derivatives (an event
  // inside the difference step), not a codimension-two point (the 3D gait's d at its 1:4 resonance).
  if (k >= multiplier_tests(C) && out->note.empty() && std::abs(f_best) > 0.1 * std::min(std::abs(fa), std::abs(fb)))
    out->note = "uncertain: the coefficient changes sign by a jump (" + std::to_string(fa) + " to " + std::to_string(fb) +
                ", still " + std::to_string(f_best) + " where located), not through zero";
  return true;
}

// A normal-form coefficient whose sign its accuracy settles (at most a tenth of its size).
bool reliable(const NormalForm& nf) { return nf.ok && nf.accuracy < 0.1 * std::abs(nf.coefficient); }

// Where a Neimark-Sacker curve ends: at kappa = +-1 the pair becomes real (a neutral saddle beyond).
bool ends_curve(const Curve& C, const std::string& type) {
  return C.ns() && (type == "resonance_1_1" || type == "resonance_1_2");
}

std::vector<CurvePoint> half(Curve C, VectorXd z, VectorXd t, const CurveOptions& o, std::vector<Codim2Point>& codim2,
                             std::string* end) {
  const int n = C.F.dim();
  std::vector<CurvePoint> points;
  CurvePoint a = make_point(C, z, o.normal_forms);
  TestFunctions fa = test_functions(C, a);
  double ds = o.ds;
  while (static_cast<int>(points.size()) < o.max_points) {
    VectorXd zb = z + ds * t;
    int iterations = 0;
    std::string why;
    if (!correct(C, zb, z, t, ds, o.tolerance, &iterations, &why)) {
      ds *= 0.5;
      if (ds < o.ds_min) {
        *end = "solver_failed: " + why;
        return points;
      }
      continue;
    }
    const Eigen::Vector2d p = p_of(C, zb, n);
    if ((p.array() < o.p_min.array()).any() || (p.array() > o.p_max.array()).any()) {
      // the last point on the bound itself: the step cut where the first bound is crossed, then corrected
      // with that parameter fixed at it
      const Eigen::Vector2d p0 = p_of(C, z, n);
      double frac = 1.0;
      int k_hit = -1;
      for (int k = 0; k < 2; ++k)
        for (double bound : {o.p_min[k], o.p_max[k]})
          if ((p[k] - bound) * (p0[k] - bound) < 0.0 && (bound - p0[k]) / (p[k] - p0[k]) < frac) {
            frac = (bound - p0[k]) / (p[k] - p0[k]);
            k_hit = k;
          }
      if (k_hit >= 0) {
        VectorXd zc = z + frac * ds * t;
        zc[n + k_hit] = (p[k_hit] > o.p_max[k_hit] ? o.p_max[k_hit] : o.p_min[k_hit]) / C.scale[k_hit];
        if (correct(C, zc, z, VectorXd(), 0.0, o.tolerance, &iterations, &why, n + k_hit))
          points.push_back(make_point(C, zc, o.normal_forms));
      }
      *end = "parameter_bound";
      return points;
    }
    const CurvePoint b = make_point(C, zb, o.normal_forms);
    const TestFunctions fb = test_functions(C, b);
    std::string ended;
    CurvePoint end_point;
    for (size_t k = 0; k < std::min(fa.values.size(), fb.values.size()); ++k) {
      if ((fa.values[k] > 0) == (fb.values[k] > 0)) continue;
      Codim2Point c2;
      c2.type = fa.names[k];
      if (k >= multiplier_tests(C) && !(reliable(a.normal_form) && reliable(b.normal_form)))
        c2.note = "uncertain: the coefficient's sign is not resolved by its accuracy on both sides";
      if (locate(C, z, t, ds, k, fa.values[k], fb.values[k], o, &c2) && genuine(C, c2.type, c2.at)) {
        codim2.push_back(c2);
        if (ends_curve(C, c2.type)) {
          ended = c2.type;
          end_point = c2.at;
        }
      }
    }
    if (!ended.empty()) {  // the curve stops at the resonance; the point beyond is a neutral saddle
      points.push_back(end_point);
      *end = ended;
      return points;
    }
    points.push_back(b);
    update_borders(C, zb);  // the tangent keeps its orientation
    const VectorXd tb = tangent(C, zb, t);
    if (tb.size() == 0) {
      *end = "tangent_failed";
      return points;
    }
    z = zb;
    t = tb;
    a = b;
    fa = fb;
    if (iterations <= 3) ds = std::min(o.ds_max, 1.5 * ds);
  }
  *end = "max_points";
  return points;
}

// The critical pair's kappa = cos(theta) at the start: the complex multiplier nearest the unit circle.
bool start_kappa(const MatrixXd& A, double* kappa) {
  const Eigen::VectorXcd mu = Eigen::EigenSolver<MatrixXd>(A, false).eigenvalues();
  int best = -1;
  for (int i = 0; i < mu.size(); ++i)
    if (mu[i].imag() > 1e-10 && (best < 0 || std::abs(std::abs(mu[i]) - 1.0) < std::abs(std::abs(mu[best]) - 1.0)))
      best = i;
  if (best < 0) return false;
  *kappa = std::cos(std::arg(mu[best]));
  return true;
}

}  // namespace

TwoParameterCurve continue_bifurcation_curve(TwoParameterMap& F, NormalFormType type, const VectorXd& x,
                                            const Eigen::Vector2d& p, const CurveOptions& o) {
  const int n = F.dim();
  Curve C{F, type, type == NormalFormType::kFold ? 1.0 : -1.0, o.scale, VectorXd(), VectorXd(), MatrixXd(), MatrixXd()};
  TwoParameterCurve curve;
  curve.type = type;
  const TwoParameterEvaluation e = F.evaluate_x(x, p, true);
  if (!e.ok) {
    curve.end_backward = curve.end_forward = "start_failed: " + e.outcome;
    return curve;
  }
  const int N = C.unknowns();
  VectorXd z(N);
  z.head(n + 2) << x, p.cwiseQuotient(o.scale);
  if (C.ns()) {
    double kappa = 0.0;
    if (n < 2 || !start_kappa(e.F_x, &kappa)) {
      curve.end_backward = curve.end_forward = "start_failed: no complex multiplier pair at the start";
      return curve;
    }
    z[n + 2] = kappa;
    const MatrixXd M = e.F_x * e.F_x - 2.0 * kappa * e.F_x + MatrixXd::Identity(n, n);
    Eigen::JacobiSVD<MatrixXd> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
    C.Cb = svd.matrixV().rightCols(2);
    C.B = svd.matrixU().rightCols(2);
    choose_rows(C, z);
  } else {
    const MatrixXd A = e.F_x - C.lambda * MatrixXd::Identity(n, n);
    Eigen::JacobiSVD<MatrixXd> svd(A, Eigen::ComputeFullU | Eigen::ComputeFullV);
    C.c = svd.matrixV().col(n - 1);
    C.b = svd.matrixU().col(n - 1);
  }
  int iterations = 0;
  std::string why;
  if (!correct(C, z, z, VectorXd(), 0.0, o.tolerance, &iterations, &why)) {
    curve.end_backward = curve.end_forward = "start_failed: " + why;
    return curve;
  }
  if (C.ns() && std::abs(z[n + 2]) >= 1.0) {
    curve.end_backward = curve.end_forward = "start_failed: a neutral saddle (real multipliers with product 1)";
    return curve;
  }
  if (C.ns()) update_borders(C, z);  // null spaces of the corrected point, not of the guess
  const VectorXd t0 = tangent(C, z, VectorXd::Unit(N, n + 1));  // p2 increasing first
  if (t0.size() == 0) {
    curve.end_backward = curve.end_forward = "start_failed: tangent";
    return curve;
  }
  std::vector<Codim2Point> back2, fwd2;
  std::vector<CurvePoint> back = half(C, z, -t0, o, back2, &curve.end_backward);
  std::vector<CurvePoint> fwd = half(C, z, t0, o, fwd2, &curve.end_forward);
  std::reverse(back.begin(), back.end());
  curve.points = back;
  curve.points.push_back(make_point(C, z, o.normal_forms));
  curve.points.insert(curve.points.end(), fwd.begin(), fwd.end());
  curve.codim2 = back2;
  curve.codim2.insert(curve.codim2.end(), fwd2.begin(), fwd2.end());
  return curve;
}

namespace {

nlohmann::json point_json(const CurvePoint& q) {
  nlohmann::json j;
  j["p"] = {q.p[0], q.p[1]};
  j["x"] = std::vector<double>(q.x.data(), q.x.data() + q.x.size());
  j["multipliers"] = nlohmann::json::array();
  for (const auto& m : q.multipliers) j["multipliers"].push_back({m.real(), m.imag()});
  j["normal_form"] = normal_form_to_json(q.normal_form);
  if (std::isfinite(q.kappa)) {  // Neimark-Sacker: kappa = cos(theta) of the defining system, rotation number
    j["kappa"] = q.kappa;
    j["rotation_number"] = std::acos(std::clamp(q.kappa, -1.0, 1.0)) / (2.0 * M_PI);
  }
  return j;
}

}  // namespace

nlohmann::json curve_to_json(const TwoParameterCurve& c, const std::array<std::string, 2>& parameters) {
  nlohmann::json j;
  j["type"] = normal_form_type_name(c.type);
  j["parameters"] = {parameters[0], parameters[1]};
  j["end"] = {{"backward", c.end_backward}, {"forward", c.end_forward}};
  j["points"] = nlohmann::json::array();
  for (const CurvePoint& q : c.points) j["points"].push_back(point_json(q));
  j["codim2"] = nlohmann::json::array();
  for (const Codim2Point& q : c.codim2) {
    nlohmann::json e = point_json(q.at);
    e["type"] = q.type;
    e["arclength_bracket"] = q.accuracy;
    if (!q.note.empty()) e["note"] = q.note;
    j["codim2"].push_back(e);
  }
  return j;
}

std::string curve_csv(const TwoParameterCurve& c, const std::array<std::string, 2>& parameters,
                      const std::vector<std::string>& coordinates) {
  std::string out = parameters[0] + "," + parameters[1];
  for (const std::string& n : coordinates) out += "," + n;
  const bool ns = c.type == NormalFormType::kNeimarkSacker;
  out += ",spectral_radius,normal_form_coefficient,normal_form_accuracy,criticality";
  out += ns ? ",rotation_number\n" : "\n";
  char buf[64];
  for (const CurvePoint& q : c.points) {
    auto add = [&](double v) {
      std::snprintf(buf, sizeof buf, "%.17g", v);
      out += buf;
    };
    add(q.p[0]);
    out += ",";
    add(q.p[1]);
    for (int i = 0; i < q.x.size(); ++i) {
      out += ",";
      add(q.x[i]);
    }
    out += ",";
    add(q.multipliers.empty() ? NAN : std::abs(q.multipliers.front()));
    out += ",";
    add(q.normal_form.ok ? q.normal_form.coefficient : NAN);
    out += ",";
    add(q.normal_form.ok ? q.normal_form.accuracy : NAN);
    out += "," + (q.normal_form.ok ? q.normal_form.criticality : std::string());
    if (ns) {
      out += ",";
      add(std::acos(std::clamp(q.kappa, -1.0, 1.0)) / (2.0 * M_PI));
    }
    out += "\n";
  }
  return out;
}

}  // namespace stridemap
