// Fold and period-doubling curves by pseudo-arclength continuation of the minimally augmented system,
// with codimension-two points detected and located along them (method in the header).
#include "stridemap/continuation/bifurcation_curve.hpp"

#include <algorithm>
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
  double lambda;  // +1 fold, -1 period doubling
  Eigen::Vector2d scale;
  VectorXd b, c;  // borders of A
  double h = 1e-5;  // difference step of the Jacobian derivatives
};

// z = (x, p1 / s1, p2 / s2): the scaled unknowns
VectorXd x_of(const VectorXd& z, int n) { return z.head(n); }
Eigen::Vector2d p_of(const Curve& C, const VectorXd& z, int n) { return z.tail(2).cwiseProduct(C.scale); }

struct Residual {
  bool ok = false;
  std::string outcome;
  VectorXd G;  // n + 1
  MatrixXd J;  // (n + 1) x (n + 2), in the scaled unknowns
  MatrixXd F_x;
  VectorXd v, w;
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

Residual residual(Curve& C, const VectorXd& z, bool jacobian) {
  Residual r;
  const int n = C.F.dim();
  const VectorXd x = x_of(z, n);
  const Eigen::Vector2d p = p_of(C, z, n);
  const TwoParameterEvaluation e = C.F.evaluate(x, p, true);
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
    // g_z = -w^T A_z v, A_z v by central differences of the Jacobian
    auto jac = [&](const VectorXd& y, const Eigen::Vector2d& q, MatrixXd* out) {
      const TwoParameterEvaluation f = C.F.evaluate(y, q, true);
      if (f.ok) *out = f.F_x;
      return f.ok;
    };
    const double vn = r.v.norm();
    const VectorXd d = r.v / vn;
    MatrixXd Jp, Jm;
    if (!jac(x + C.h * d, p, &Jp) || !jac(x - C.h * d, p, &Jm)) {
      r.outcome = "derivative_failed";
      return r;
    }
    r.J.block(n, 0, 1, n) = -(r.w.transpose() * (Jp - Jm)) * (vn / (2.0 * C.h));
    for (int k = 0; k < 2; ++k) {
      const double hk = 1e-6 * std::max(1.0, std::abs(p[k]));
      Eigen::Vector2d pp = p, pm = p;
      pp[k] += hk;
      pm[k] -= hk;
      if (!jac(x, pp, &Jp) || !jac(x, pm, &Jm)) {
        r.outcome = "derivative_failed";
        return r;
      }
      r.J(n, n + k) = -r.w.dot((Jp - Jm) * r.v) / (2.0 * hk) * C.scale[k];
    }
  }
  r.ok = true;
  r.outcome = "ok";
  return r;
}

// Newton on [G(z); t^T (z - z0) - s] from z0 + s t (or on G with z's last entry fixed when t is empty).
bool correct(Curve& C, VectorXd& z, const VectorXd& z0, const VectorXd& t, double s, double tol, int* iterations,
             std::string* outcome) {
  const int n = C.F.dim();
  for (int it = 0; it < 12; ++it) {
    const Residual r = residual(C, z, true);
    if (!r.ok) {
      *outcome = r.outcome;
      return false;
    }
    MatrixXd M(n + 2, n + 2);
    VectorXd rhs(n + 2);
    if (t.size() > 0) {
      M << r.J, t.transpose();
      rhs << r.G, t.dot(z - z0) - s;
    } else {  // p2 fixed
      M << r.J, VectorXd::Unit(n + 2, n + 1).transpose();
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
  const int n = C.F.dim();
  const Residual r = residual(C, z, true);
  if (!r.ok) return {};
  MatrixXd M(n + 2, n + 2);
  M << r.J, previous.transpose();
  VectorXd rhs = VectorXd::Zero(n + 2);
  rhs[n + 1] = 1.0;
  VectorXd t = M.fullPivLu().solve(rhs);
  return t / t.norm();
}

CurvePoint make_point(Curve& C, const VectorXd& z, bool normal_forms) {
  const int n = C.F.dim();
  CurvePoint q;
  q.x = x_of(z, n);
  q.p = p_of(C, z, n);
  const TwoParameterEvaluation e = C.F.evaluate(q.x, q.p, true);
  if (e.ok) {
    Eigen::EigenSolver<MatrixXd> es(e.F_x, false);
    for (int i = 0; i < n; ++i) q.multipliers.push_back(es.eigenvalues()[i]);
    std::sort(q.multipliers.begin(), q.multipliers.end(),
              [](std::complex<double> a, std::complex<double> b) { return std::abs(a) > std::abs(b); });
  }
  if (normal_forms) q.normal_form = normal_form(C.F, q.x, q.p, C.type);
  return q;
}

// The test functions of the codimension-two points (header), in a fixed order.
struct TestFunctions {
  std::vector<std::string> names;
  std::vector<double> values;
};

TestFunctions test_functions(const Curve& C, const CurvePoint& q) {
  std::vector<std::complex<double>> other = q.multipliers;
  if (!other.empty()) {
    auto closest = std::min_element(other.begin(), other.end(), [&](auto a, auto b) {
      return std::abs(a - C.lambda) < std::abs(b - C.lambda);
    });
    other.erase(closest);
  }
  std::complex<double> same = 1.0, opposite = 1.0, ns = 1.0;
  for (size_t i = 0; i < other.size(); ++i) {
    same *= other[i] - C.lambda;
    opposite *= other[i] + C.lambda;
    for (size_t j = i + 1; j < other.size(); ++j) ns *= other[i] * other[j] - 1.0;
  }
  TestFunctions t;
  const bool fold = C.type == NormalFormType::kFold;
  t.names = {fold ? "resonance_1_1" : "resonance_1_2", "fold_flip", fold ? "fold_neimark_sacker" : "flip_neimark_sacker"};
  t.values = {same.real(), opposite.real(), ns.real()};
  if (q.normal_form.ok) {
    t.names.push_back(fold ? "cusp" : "generalised_flip");
    t.values.push_back(q.normal_form.coefficient);
  }
  return t;
}

// A neutral saddle (real multipliers with product 1) changes the sign of the Neimark-Sacker test too.
bool genuine(const std::string& type, const CurvePoint& q, double lambda) {
  if (type.find("neimark_sacker") == std::string::npos) return true;
  for (const auto& m : q.multipliers)
    if (std::abs(m.imag()) > 1e-8 && std::abs(std::abs(m) - 1.0) < 1e-6 && std::abs(m - lambda) > 1e-6) return true;
  return false;
}

// Illinois (regula falsi) on the test function k in the arclength from the point za along t.
bool locate(Curve& C, const VectorXd& za, const VectorXd& t, double s_hi, size_t k, double fa, double fb,
            const CurveOptions& o, Codim2Point* out) {
  double lo = 0.0, hi = s_hi, flo = fa, fhi = fb;
  int side = 0;
  VectorXd z_best;
  for (int it = 0; it < 100 && hi - lo > o.locate_tolerance; ++it) {
    double s = (lo * fhi - hi * flo) / (fhi - flo);
    if (!(s > lo && s < hi)) s = 0.5 * (lo + hi);
    VectorXd z = za + s * t;
    int iterations = 0;
    std::string why;
    if (!correct(C, z, za, t, s, o.tolerance, &iterations, &why)) return false;
    const CurvePoint q = make_point(C, z, k >= 3);
    const TestFunctions f = test_functions(C, q);
    if (k >= f.values.size()) return false;
    const double fs = f.values[k];
    z_best = z;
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
  if (z_best.size() == 0) return false;
  out->at = make_point(C, z_best, o.normal_forms);
  out->accuracy = hi - lo;
  return true;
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
      *end = "parameter_bound";
      return points;
    }
    const CurvePoint b = make_point(C, zb, o.normal_forms);
    const TestFunctions fb = test_functions(C, b);
    for (size_t k = 0; k < std::min(fa.values.size(), fb.values.size()); ++k) {
      if ((fa.values[k] > 0) == (fb.values[k] > 0)) continue;
      Codim2Point c2;
      c2.type = fa.names[k];
      if (locate(C, z, t, ds, k, fa.values[k], fb.values[k], o, &c2) && genuine(c2.type, c2.at, C.lambda))
        codim2.push_back(c2);
    }
    points.push_back(b);
    // the borders follow the null vectors; the tangent keeps its orientation
    const Residual r = residual(C, zb, false);
    if (r.ok) {
      C.b = r.w / r.w.norm();
      C.c = r.v / r.v.norm();
    }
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

}  // namespace

BifurcationCurve continue_bifurcation_curve(TwoParameterMap& F, NormalFormType type, const VectorXd& x,
                                            const Eigen::Vector2d& p, const CurveOptions& o) {
  if (type == NormalFormType::kNeimarkSacker)
    throw std::invalid_argument("Neimark-Sacker curves are not implemented yet (fold and period doubling are)");
  const int n = F.dim();
  Curve C{F, type, type == NormalFormType::kFold ? 1.0 : -1.0, o.scale, VectorXd(), VectorXd()};
  BifurcationCurve curve;
  curve.type = type;
  const TwoParameterEvaluation e = F.evaluate(x, p, true);
  if (!e.ok) {
    curve.end_backward = curve.end_forward = "start_failed: " + e.outcome;
    return curve;
  }
  const MatrixXd A = e.F_x - C.lambda * MatrixXd::Identity(n, n);
  Eigen::JacobiSVD<MatrixXd> svd(A, Eigen::ComputeFullU | Eigen::ComputeFullV);
  C.c = svd.matrixV().col(n - 1);
  C.b = svd.matrixU().col(n - 1);
  VectorXd z(n + 2);
  z << x, p.cwiseQuotient(o.scale);
  int iterations = 0;
  std::string why;
  if (!correct(C, z, z, VectorXd(), 0.0, o.tolerance, &iterations, &why)) {
    curve.end_backward = curve.end_forward = "start_failed: " + why;
    return curve;
  }
  const VectorXd t0 = tangent(C, z, VectorXd::Unit(n + 2, n + 1));  // p2 increasing first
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
  if (q.normal_form.ok)
    j["normal_form"] = {{"type", normal_form_type_name(q.normal_form.type)},
                        {"coefficient", q.normal_form.coefficient},
                        {"accuracy", q.normal_form.accuracy},
                        {"criticality", q.normal_form.criticality},
                        {"theta", q.normal_form.theta}};
  else
    j["normal_form"] = nullptr;
  return j;
}

}  // namespace

nlohmann::json curve_to_json(const BifurcationCurve& c, const std::array<std::string, 2>& parameters) {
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
    j["codim2"].push_back(e);
  }
  return j;
}

std::string curve_csv(const BifurcationCurve& c, const std::array<std::string, 2>& parameters,
                      const std::vector<std::string>& coordinates) {
  std::string out = parameters[0] + "," + parameters[1];
  for (const std::string& n : coordinates) out += "," + n;
  out += ",spectral_radius,normal_form_coefficient,normal_form_accuracy,criticality\n";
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
    out += "," + (q.normal_form.ok ? q.normal_form.criticality : std::string()) + "\n";
  }
  return out;
}

}  // namespace stridemap
