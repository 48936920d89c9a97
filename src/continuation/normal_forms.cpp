// Normal-form coefficients of fold, period doubling and Neimark-Sacker points (formulas in the header).
#include "stridemap/continuation/normal_forms.hpp"

#include <cmath>
#include <complex>
#include <cstdio>

#include "stridemap/continuation/parametric_map.hpp"
#include "stridemap/continuation/two_parameter_map.hpp"

namespace stridemap {

namespace {

using Eigen::MatrixXcd;
using Eigen::MatrixXd;
using Eigen::VectorXcd;
using Eigen::VectorXd;
using cd = std::complex<double>;

// Second and third differentials of F at (x, p) from differences of its Jacobian.
class Differentials {
 public:
  Differentials(const JacobianAt& F, const VectorXd& x, double h, const MatrixXd& A) : F_(F), x_(x), h_(h), A_(A) {}
  bool ok() const { return ok_; }
  // B(u, v) = d/dt F_x(x + t v) u at t = 0
  VectorXd B(const VectorXd& u, const VectorXd& v) {
    const double n = v.norm();
    if (n == 0.0) return VectorXd::Zero(x_.size());
    const VectorXd d = v / n;
    return n * (jacobian(x_ + h_ * d) - jacobian(x_ - h_ * d)) * u / (2.0 * h_);
  }
  // C(u, u, w) = d^2/dt^2 F_x(x + t u) w at t = 0
  VectorXd C(const VectorXd& u, const VectorXd& w) {
    const double n = u.norm();
    if (n == 0.0) return VectorXd::Zero(x_.size());
    const VectorXd d = u / n;
    return n * n * (jacobian(x_ + h_ * d) - 2.0 * A_ + jacobian(x_ - h_ * d)) * w / (h_ * h_);
  }
  // complex arguments by bilinearity (B symmetric) and polarisation of C in its first two arguments
  VectorXcd B(const VectorXcd& u, const VectorXcd& v) {
    const VectorXd a = u.real(), b = u.imag(), c = v.real(), d = v.imag();
    const VectorXd re = B(a, c) - B(b, d), im = B(a, d) + B(b, c);
    return re.cast<cd>() + cd(0, 1) * im.cast<cd>();
  }
  VectorXd Cuv(const VectorXd& u, const VectorXd& v, const VectorXd& w) {  // C(u, v, w)
    return 0.25 * (C(u + v, w) - C(u - v, w));
  }
  VectorXcd C(const VectorXcd& u, const VectorXcd& v, const VectorXcd& w) {
    const VectorXd ur = u.real(), ui = u.imag(), vr = v.real(), vi = v.imag();
    VectorXcd out = VectorXcd::Zero(x_.size());
    for (int k = 0; k < 2; ++k) {  // w = wr + i wi
      const VectorXd wk = k == 0 ? VectorXd(w.real()) : VectorXd(w.imag());
      const VectorXd re = Cuv(ur, vr, wk) - Cuv(ui, vi, wk), im = Cuv(ur, vi, wk) + Cuv(ui, vr, wk);
      const VectorXcd part = re.cast<cd>() + cd(0, 1) * im.cast<cd>();
      out += k == 0 ? part : VectorXcd(cd(0, 1) * part);
    }
    return out;
  }

 private:
  MatrixXd jacobian(const VectorXd& y) {
    MatrixXd J;
    if (!F_(y, &J)) {
      ok_ = false;
      return MatrixXd::Zero(x_.size(), x_.size());
    }
    return J;
  }
  const JacobianAt& F_;
  VectorXd x_;
  double h_;
  MatrixXd A_;
  bool ok_ = true;
};

// Unit null vector of M (the right singular vector of its smallest singular value), largest entry positive.
VectorXd null_vector(const MatrixXd& M) {
  Eigen::JacobiSVD<MatrixXd> svd(M, Eigen::ComputeFullV);
  VectorXd v = svd.matrixV().col(M.cols() - 1);
  Eigen::Index i;
  v.cwiseAbs().maxCoeff(&i);
  return v[i] < 0 ? VectorXd(-v) : v;
}

double coefficient(const JacobianAt& F, const VectorXd& x, NormalFormType type, double h, const MatrixXd& A,
                   double* theta, bool* ok) {
  const int n = static_cast<int>(x.size());
  const MatrixXd I = MatrixXd::Identity(n, n);
  Differentials D(F, x, h, A);
  double value = 0.0;
  if (type != NormalFormType::kNeimarkSacker) {
    const double lambda = type == NormalFormType::kFold ? 1.0 : -1.0;
    const VectorXd v = null_vector(A - lambda * I);
    VectorXd w = null_vector((A - lambda * I).transpose());
    w /= w.dot(v);
    const VectorXd bvv = D.B(v, v);
    if (type == NormalFormType::kFold) {
      value = 0.5 * w.dot(bvv);
    } else {
      const VectorXd h2 = (A - I).partialPivLu().solve(bvv);
      value = w.dot(D.C(v, v)) / 6.0 - 0.5 * w.dot(D.B(v, h2));
    }
  } else {
    Eigen::ComplexEigenSolver<MatrixXcd> es(A.cast<cd>());
    int best = -1;
    for (int i = 0; i < n; ++i) {
      const cd mu = es.eigenvalues()[i];
      if (mu.imag() <= 1e-12) continue;
      if (best < 0 || std::abs(std::abs(mu) - 1.0) < std::abs(std::abs(es.eigenvalues()[best]) - 1.0)) best = i;
    }
    if (best < 0) {
      *ok = false;
      return 0.0;
    }
    const cd mu = es.eigenvalues()[best];
    *theta = std::arg(mu);
    const cd e = std::exp(cd(0, *theta));
    const MatrixXcd Ac = A.cast<cd>(), Ic = MatrixXcd::Identity(n, n);
    VectorXcd q = es.eigenvectors().col(best);
    q /= q.norm();
    // p: A^T p = conj(e) p, the null vector of (A^T - conj(e) I)
    Eigen::JacobiSVD<MatrixXcd> svd(Ac.transpose() - std::conj(e) * Ic, Eigen::ComputeFullV);
    VectorXcd pv = svd.matrixV().col(n - 1);
    pv /= std::conj(pv.dot(q));  // Eigen's dot conjugates its first argument: pv.dot(q) = conj(pv).q
    const VectorXcd qb = q.conjugate();
    const VectorXcd bqq = D.B(q, q), bqqb = D.B(q, qb);
    const VectorXcd r1 = (Ic - Ac).partialPivLu().solve(bqqb);
    const VectorXcd r2 = (e * e * Ic - Ac).partialPivLu().solve(bqq);
    const cd sum = pv.dot(D.C(q, q, qb)) + 2.0 * pv.dot(D.B(q, r1)) + pv.dot(D.B(qb, r2));
    value = 0.5 * std::real(std::conj(e) * sum);
  }
  *ok = *ok && D.ok();
  return value;
}

}  // namespace

const char* normal_form_type_name(NormalFormType t) {
  switch (t) {
    case NormalFormType::kFold: return "fold";
    case NormalFormType::kPeriodDoubling: return "period_doubling";
    case NormalFormType::kNeimarkSacker: return "neimark_sacker";
  }
  return "unknown";
}

NormalForm normal_form(const JacobianAt& F, const Eigen::VectorXd& x, NormalFormType type, double h) {
  NormalForm out;
  out.type = type;
  MatrixXd A;
  if (!F(x, &A)) {
    out.detail = "the map cannot be evaluated at the point";
    return out;
  }
  bool ok = true;
  double theta = 0.0, theta2 = 0.0;
  const double c1 = coefficient(F, x, type, h, A, &theta, &ok);
  const double c2 = coefficient(F, x, type, 0.5 * h, A, &theta2, &ok);
  if (!ok) {
    out.detail = type == NormalFormType::kNeimarkSacker ? "no complex multiplier pair, or a failed evaluation nearby"
                                                        : "a map evaluation near the point failed";
    return out;
  }
  out.ok = true;
  out.coefficient = (4.0 * c2 - c1) / 3.0;  // Richardson: the O(h^2) truncation cancels
  out.accuracy = std::abs(c2 - c1);
  out.theta = theta;
  if (std::abs(out.coefficient) <= out.accuracy) {
    out.criticality = "degenerate";
  } else if (type == NormalFormType::kPeriodDoubling) {
    out.criticality = out.coefficient > 0 ? "supercritical" : "subcritical";
  } else if (type == NormalFormType::kNeimarkSacker) {
    out.criticality = out.coefficient < 0 ? "supercritical" : "subcritical";
  } else {
    out.criticality = "nondegenerate";
  }
  return out;
}

NormalForm normal_form(TwoParameterMap& F, const Eigen::VectorXd& x, const Eigen::Vector2d& p, NormalFormType type,
                       double h) {
  const JacobianAt J = [&](const VectorXd& y, MatrixXd* out) {
    const TwoParameterEvaluation e = F.evaluate_x(y, p, true);
    if (e.ok) *out = e.F_x;
    return e.ok;
  };
  return normal_form(J, x, type, h);
}

NormalForm normal_form(ParametricMap& F, const Eigen::VectorXd& x, double p, NormalFormType type, double h) {
  const JacobianAt J = [&](const VectorXd& y, MatrixXd* out) {
    const ParametricEvaluation e = F.evaluate_x(y, p, true);
    if (e.ok) *out = e.F_x;
    return e.ok;
  };
  return normal_form(J, x, type, h);
}

std::string normal_form_summary(const NormalForm& nf) {
  if (!nf.ok) return "normal form not computed: " + nf.detail;
  const char* symbol = nf.type == NormalFormType::kFold ? "a" : nf.type == NormalFormType::kPeriodDoubling ? "c" : "d";
  char buf[160];
  std::snprintf(buf, sizeof buf, "%s = %.6g +- %.1g %s", symbol, nf.coefficient, nf.accuracy, nf.criticality.c_str());
  std::string s = buf;
  if (nf.type == NormalFormType::kNeimarkSacker) {
    std::snprintf(buf, sizeof buf, ", rotation number %.6f", nf.rotation_number());
    s += buf;
  }
  return s;
}

nlohmann::json normal_form_to_json(const NormalForm& nf) {
  if (!nf.ok) return nullptr;
  return {{"type", normal_form_type_name(nf.type)}, {"coefficient", nf.coefficient}, {"accuracy", nf.accuracy},
          {"criticality", nf.criticality},          {"theta", nf.theta},             {"rotation_number", nf.rotation_number()}};
}

NormalForm normal_form_from_json(const nlohmann::json& j) {
  NormalForm nf;
  if (j.is_null()) return nf;
  const std::string t = j.at("type").get<std::string>();
  nf.type = t == "fold" ? NormalFormType::kFold : t == "period_doubling" ? NormalFormType::kPeriodDoubling
                                                                          : NormalFormType::kNeimarkSacker;
  nf.coefficient = j.at("coefficient").get<double>();
  nf.accuracy = j.at("accuracy").get<double>();
  nf.criticality = j.at("criticality").get<std::string>();
  nf.theta = j.at("theta").get<double>();
  nf.ok = true;
  return nf;
}

}  // namespace stridemap
