// Two-parameter bifurcation curves and normal forms on maps with closed forms.
//   Henon map (x, y) -> (1 - a x^2 + y, b x): folds on a = -(1 - b)^2 / 4, period doublings on
//   a = 3 (1 - b)^2 / 4; det F_x = -b, so the other multiplier is -b on the fold curve (1:1 resonance
//   at b = -1, a = -1) and b on the flip curve (1:2 resonance at b = -1, a = 3).
//   Normal forms: maps whose centre-manifold reduction is known by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <functional>

#include "stridemap/continuation/bifurcation_curve.hpp"
#include "stridemap/continuation/normal_forms.hpp"
#include "stridemap/continuation/branch_switching.hpp"
#include "stridemap/continuation/continuation.hpp"
#include "stridemap/fixedpoint/fixed_point.hpp"

using namespace stridemap;
using Eigen::MatrixXd;
using Eigen::Vector2d;
using Eigen::VectorXd;

namespace {

FunctionMap2 henon() {  // p = (a, b)
  return FunctionMap2(
      2, {"a", "b"},
      [](const VectorXd& x, const Vector2d& p) {
        VectorXd f(2);
        f << 1.0 - p[0] * x[0] * x[0] + x[1], p[1] * x[0];
        return f;
      },
      [](const VectorXd& x, const Vector2d& p) {
        MatrixXd J(2, 2);
        J << -2.0 * p[0] * x[0], 1.0, p[1], 0.0;
        return J;
      });
}

const Codim2Point* find(const TwoParameterCurve& c, const std::string& type) {
  for (const Codim2Point& q : c.codim2)
    if (q.type == type) return &q;
  return nullptr;
}

}  // namespace

TEST(BifurcationCurve, HenonFoldCurveIsTheClosedFormWithItsResonance) {
  FunctionMap2 F = henon();
  CurveOptions o;
  o.p_min = Vector2d(-10, -1.5);
  o.p_max = Vector2d(10, 0.5);
  VectorXd x(2);
  x << 2.0, 0.0;  // the fold at b = 0: a = -1/4, x = (b - 1) / (2 a)
  const TwoParameterCurve c = continue_bifurcation_curve(F, NormalFormType::kFold, x, Vector2d(-0.2, 0.0), o);
  ASSERT_GT(c.points.size(), 10u);
  EXPECT_EQ(c.end_backward, "parameter_bound");
  EXPECT_EQ(c.end_forward, "parameter_bound");
  double b_lo = 1, b_hi = -1;
  for (const CurvePoint& q : c.points) {
    const double a = q.p[0], b = q.p[1];
    EXPECT_NEAR(a, -(1 - b) * (1 - b) / 4, 1e-10) << "b = " << b;
    b_lo = std::min(b_lo, b);
    b_hi = std::max(b_hi, b);
    EXPECT_TRUE(q.normal_form.ok);
  }
  EXPECT_LT(b_lo, -1.4);
  EXPECT_GT(b_hi, 0.4);
  const Codim2Point* r = find(c, "resonance_1_1");
  ASSERT_NE(r, nullptr);
  EXPECT_NEAR(r->at.p[1], -1.0, 1e-8);
  EXPECT_NEAR(r->at.p[0], -1.0, 1e-8);
  for (const auto& m : r->at.multipliers) EXPECT_NEAR(std::abs(m - 1.0), 0.0, 1e-4);  // a double multiplier 1
}

TEST(BifurcationCurve, HenonFlipCurveIsTheClosedFormWithItsResonance) {
  FunctionMap2 F = henon();
  CurveOptions o;
  o.p_min = Vector2d(-10, -1.5);
  o.p_max = Vector2d(10, 0.5);
  VectorXd x(2);
  x << 2.0 / 3.0, 0.0;  // the flip at b = 0: a = 3/4, x = (1 - b) / (2 a)
  const TwoParameterCurve c = continue_bifurcation_curve(F, NormalFormType::kPeriodDoubling, x, Vector2d(0.7, 0.0), o);
  ASSERT_GT(c.points.size(), 10u);
  for (const CurvePoint& q : c.points) EXPECT_NEAR(q.p[0], 3 * (1 - q.p[1]) * (1 - q.p[1]) / 4, 1e-10);
  const Codim2Point* r = find(c, "resonance_1_2");
  ASSERT_NE(r, nullptr);
  EXPECT_NEAR(r->at.p[1], -1.0, 1e-8);
  EXPECT_NEAR(r->at.p[0], 3.0, 1e-8);
  EXPECT_EQ(find(c, "fold_flip"), nullptr);  // at b = 1 only, where the fixed point has gone to infinity
}

TEST(NormalForms, FoldCoefficientOfAKnownMap) {
  // x -> x + p1 + 0.7 x^2 + x y, y -> 0.4 y + x^2: at the origin (p1 = 0) v = w = e1, B(v, v) = (1.4, 2)
  FunctionMap2 F(2, {"p1", "p2"}, [](const VectorXd& x, const Vector2d& p) {
    VectorXd f(2);
    f << x[0] + p[0] + 0.7 * x[0] * x[0] + x[0] * x[1], 0.4 * x[1] + x[0] * x[0];
    return f;
  });
  const NormalForm nf = normal_form(F, VectorXd::Zero(2), Vector2d(0, 0), NormalFormType::kFold, 1e-3);
  ASSERT_TRUE(nf.ok) << nf.detail;
  EXPECT_NEAR(nf.coefficient, 0.7, 1e-6);
  EXPECT_LT(nf.accuracy, 1e-6);
}

TEST(NormalForms, FlipCoefficientIncludesTheCentreManifoldsCurvature) {
  // x -> -x + x y + 0.3 x^3, y -> 0.5 y + x^2: the centre manifold y = 2 x^2 + ..., so the reduced map is
  // eta -> -eta + (2 + 0.3) eta^3: c = 2.3 (supercritical)
  FunctionMap2 F(2, {"p1", "p2"}, [](const VectorXd& x, const Vector2d&) {
    VectorXd f(2);
    f << -x[0] + x[0] * x[1] + 0.3 * x[0] * x[0] * x[0], 0.5 * x[1] + x[0] * x[0];
    return f;
  });
  const NormalForm nf = normal_form(F, VectorXd::Zero(2), Vector2d(0, 0), NormalFormType::kPeriodDoubling, 1e-3);
  ASSERT_TRUE(nf.ok) << nf.detail;
  EXPECT_NEAR(nf.coefficient, 2.3, 1e-5);
  EXPECT_EQ(nf.criticality, "supercritical");
}

TEST(NormalForms, NeimarkSackerLyapunovCoefficientOfTheNormalForm) {
  // z -> e^{i theta} z (1 + d1 |z|^2), z = x1 + i x2, d1 = -0.3 + 0.2 i. With |q| = 1 (q = (1, -i) / sqrt 2)
  // the coordinate of x = w q + conj(w q) is w = z / sqrt 2, so d = Re(2 d1) = -0.6 (supercritical).
  const double theta = 1.0, dr = -0.3, di = 0.2;
  FunctionMap2 F(2, {"p1", "p2"}, [=](const VectorXd& x, const Vector2d&) {
    const double r2 = x.squaredNorm();
    const double u = x[0] + r2 * (dr * x[0] - di * x[1]), v = x[1] + r2 * (dr * x[1] + di * x[0]);
    VectorXd f(2);
    f << std::cos(theta) * u - std::sin(theta) * v, std::sin(theta) * u + std::cos(theta) * v;
    return f;
  });
  const NormalForm nf = normal_form(F, VectorXd::Zero(2), Vector2d(0, 0), NormalFormType::kNeimarkSacker, 1e-3);
  ASSERT_TRUE(nf.ok) << nf.detail;
  EXPECT_NEAR(nf.coefficient, -0.6, 1e-5);
  EXPECT_NEAR(nf.theta, theta, 1e-12);
  EXPECT_EQ(nf.criticality, "supercritical");
}

TEST(NormalForms, HenonFlipCriticalityPredictsThePeriodTwoOrbitsStability) {
  // b = 0.3: the flip at a0 = 3 (1 - b)^2 / 4. Beyond it the period-2 orbit is x1 + x2 = (1 - b) / a,
  // x1 x2 = (1 - b)^2 / a^2 - 1 / a, y1 = b x2: stable exactly when c > 0 (supercritical).
  FunctionMap2 F = henon();
  const double b = 0.3, a0 = 3 * (1 - b) * (1 - b) / 4;
  VectorXd x(2);
  x << (1 - b) / (2 * a0), b * (1 - b) / (2 * a0);
  const NormalForm nf = normal_form(F, x, Vector2d(a0, b), NormalFormType::kPeriodDoubling);
  ASSERT_TRUE(nf.ok);
  EXPECT_LT(nf.accuracy, 1e-6 * std::abs(nf.coefficient));
  const double a = a0 + 1e-3, s = (1 - b) / a, P = (1 - b) * (1 - b) / (a * a) - 1 / a;
  const double x1 = 0.5 * (s + std::sqrt(s * s - 4 * P)), x2 = s - x1;
  VectorXd z1(2), z2(2);
  z1 << x1, b * x2;
  z2 << x2, b * x1;
  const TwoParameterEvaluation e1 = F.evaluate(z1, Vector2d(a, b), true), e2 = F.evaluate(z2, Vector2d(a, b), true);
  ASSERT_LT((e1.value - z2).norm(), 1e-12);  // the closed form is the period-2 orbit
  ASSERT_LT((e2.value - z1).norm(), 1e-12);
  const MatrixXd J = e2.F_x * e1.F_x;
  const double rho = Eigen::EigenSolver<MatrixXd>(J).eigenvalues().cwiseAbs().maxCoeff();
  EXPECT_EQ(nf.coefficient > 0, rho < 1.0) << "c = " << nf.coefficient << ", period-2 spectral radius " << rho;
}

namespace {

Config compass_config(double slope, double hip_mass) {
  Config c = Config::from_yaml_text("model: {type: compass_gait}\ninitial: {q: [-0.271, 0.542], qd: [1.092, -0.715]}");
  c.set_value("ground.slope", slope);
  c.set_value("model.hip_mass", hip_mass);
  return c;
}

// The first period doubling in ground.slope from the 3-degree gait at this hip mass (continuation.hpp).
const Bifurcation first_doubling(double hip_mass, Branch* branch) {
  std::unique_ptr<ReturnMap> map = make_return_map(compass_config(0.0523598775598, hip_mass));
  const FixedPointResult r = find_fixed_point(*map, map->initial_state());
  EXPECT_TRUE(r.converged) << r.reason;
  ReturnMapFamily family(*map, "ground.slope");
  ContinuationOptions o;
  o.target = 0.09;
  o.ds = 0.02;
  o.ds_max = 0.1;
  o.newton.tolerance = 1e-11;
  o.locate_tolerance = 1e-10;
  *branch = isol_to_branch(family, r.x, 0.0523598775598, o);
  for (const Bifurcation& b : branch->bifurcations)
    if (b.type == BifurcationType::kPeriodDoubling) return b;
  ADD_FAILURE() << "no period doubling at hip mass " << hip_mass << ": " << branch_summary(*branch);
  return {};
}

}  // namespace

TEST(BifurcationCurveWalker, CompassGaitFlipCurveInSlopeAndHipMassMeetsTheOneParameterDoublings) {
  Branch br;
  const Bifurcation pd = first_doubling(10.0, &br);
  ReturnMapFamily2 F(make_return_map(compass_config(pd.p, 10.0)), {"ground.slope", "model.hip_mass"});
  CurveOptions o;
  o.scale = Vector2d(0.01, 1.0);
  o.ds = 0.5;
  o.ds_max = 1.0;
  o.max_points = 4;
  o.tolerance = 1e-10;
  o.p_min = Vector2d(0.0, 8.0);
  o.p_max = Vector2d(0.2, 12.0);
  const TwoParameterCurve c = continue_bifurcation_curve(F, NormalFormType::kPeriodDoubling, pd.x, Vector2d(pd.p, 10.0), o);
  ASSERT_GE(c.points.size(), 5u) << c.end_backward << " / " << c.end_forward;
  for (const CurvePoint& q : c.points) {
    double most_negative = 1e300;
    for (const auto& m : q.multipliers)
      if (std::abs(m.imag()) < 1e-9) most_negative = std::min(most_negative, m.real());
    EXPECT_NEAR(most_negative, -1.0, 1e-7) << "slope " << q.p[0] << ", hip mass " << q.p[1];
  }
  // a point of the curve away from the start is where one-parameter continuation at its hip mass doubles
  const CurvePoint& far = c.points.front();
  ASSERT_GT(std::abs(far.p[1] - 10.0), 0.3);
  Branch br2;
  const Bifurcation pd2 = first_doubling(far.p[1], &br2);
  EXPECT_NEAR(pd2.p, far.p[0], 1e-7) << "hip mass " << far.p[1];
  // the flip's criticality and the period-2 branch born there (branch_switching.hpp) agree
  const CurvePoint& mid = c.points[c.points.size() / 2];
  ASSERT_TRUE(mid.normal_form.ok) << mid.normal_form.detail;
  std::unique_ptr<ReturnMap> map = make_return_map(compass_config(0.0523598775598, 10.0));
  ReturnMapFamily family(*map, "ground.slope");
  ContinuationOptions po;
  po.target = 0.09;
  po.ds = 0.01;
  po.max_points = 4;
  const Branch twice = pd_to_doubled_branch(*family.doubled(), pd, po);
  ASSERT_GE(twice.points.size(), 3u) << branch_summary(twice);
  EXPECT_EQ(mid.normal_form.coefficient > 0, twice.points[2].floquet.stable)
      << "c = " << mid.normal_form.coefficient << " +- " << mid.normal_form.accuracy;
  std::printf("compass gait flip curve: %zu points, hip mass %.3f..%.3f, slope %.6f..%.6f; c = %.6g +- %.1g (%s)\n",
              c.points.size(), c.points.front().p[1], c.points.back().p[1], c.points.front().p[0],
              c.points.back().p[0], mid.normal_form.coefficient, mid.normal_form.accuracy,
              mid.normal_form.criticality.c_str());
}

// ---- Neimark-Sacker curves
namespace {

// x -> a x (1 - y), y -> (1 - c) x + c y, p = (a, c): c = 0 is the delayed logistic map. The fixed point
// x = y = 1 - 1/a has F_x = [1, 1 - a; 1 - c, c], det = c + (a - 1)(1 - c) and trace 1 + c, so the
// Neimark-Sacker curve is a = 2 for every c < 1, with kappa = cos theta = (1 + c) / 2: 1:4 at c = -1,
// 1:3 at c = -2, 1:2 at c = -3.
FunctionMap2 delayed_logistic() {
  return FunctionMap2(
      2, {"a", "c"},
      [](const VectorXd& x, const Vector2d& p) {
        VectorXd f(2);
        f << p[0] * x[0] * (1 - x[1]), (1 - p[1]) * x[0] + p[1] * x[1];
        return f;
      },
      [](const VectorXd& x, const Vector2d& p) {
        MatrixXd J(2, 2);
        J << p[0] * (1 - x[1]), -p[0] * x[0], 1 - p[1], p[1];
        return J;
      });
}

// A map in Neimark-Sacker normal-form coordinates, seen through a fixed linear change T and a moving
// origin x0(p): x = T xi + x0(p), z = xi1 + i xi2,
//   z -> e^{i theta(p2)} z (1 + beta + c |z|^2 + e |z|^4),  beta = p1 - p2^2, c = (p2 - 0.3) + 0.4 i, e = -0.5 + 0.1 i.
// Multipliers (1 + beta) e^{+-i theta}: the Neimark-Sacker curve is p1 = p2^2. With |q| = 1 in x,
// x = w q + conj(w q) gives w = z / (sqrt 2 |T q_xi|), q_xi = (1, -i) / sqrt 2, so the first Lyapunov
// coefficient is d = 2 Re c / |T q_xi|^2 = 2 (p2 - 0.3) / (|T|_F^2 / 2): Chenciner at p2 = 0.3 (the
// second Lyapunov coefficient Re e != 0).
struct NormalFormMap {
  Eigen::Matrix2d T = (Eigen::Matrix2d() << 1.0, 0.5, 0.2, 1.3).finished();
  std::function<double(double)> theta;
  std::function<double(double)> re_c = [](double p2) { return p2 - 0.3; };  // Re c
  Eigen::Vector2d x0(const Vector2d& p) const { return Eigen::Vector2d(p[0], 0.5 * p[0] * p[1]); }
  // g(z) and its Wirtinger derivatives g_z, g_zbar
  void g(std::complex<double> z, const Vector2d& p, std::complex<double>* v, std::complex<double>* gz,
         std::complex<double>* gzb) const {
    const std::complex<double> c(re_c(p[1]), 0.4), e(-0.5, 0.1), rot = std::polar(1.0, theta(p[1]));
    const double beta = p[0] - p[1] * p[1], r2 = std::norm(z);
    *v = rot * z * (1.0 + beta + c * r2 + e * r2 * r2);
    *gz = rot * (1.0 + beta + 2.0 * c * r2 + 3.0 * e * r2 * r2);
    *gzb = rot * (c * z * z + 2.0 * e * r2 * z * z);
  }
  FunctionMap2 family() const {
    const NormalFormMap m = *this;
    return FunctionMap2(
        2, {"p1", "p2"},
        [m](const VectorXd& x, const Vector2d& p) {
          const Eigen::Vector2d xi = m.T.inverse() * (Eigen::Vector2d(x) - m.x0(p));
          std::complex<double> v, gz, gzb;
          m.g({xi[0], xi[1]}, p, &v, &gz, &gzb);
          return VectorXd(m.T * Eigen::Vector2d(v.real(), v.imag()) + m.x0(p));
        },
        [m](const VectorXd& x, const Vector2d& p) {
          const Eigen::Vector2d xi = m.T.inverse() * (Eigen::Vector2d(x) - m.x0(p));
          std::complex<double> v, gz, gzb;
          m.g({xi[0], xi[1]}, p, &v, &gz, &gzb);
          const std::complex<double> c1 = gz + gzb, c2 = std::complex<double>(0, 1) * (gz - gzb);
          Eigen::Matrix2d Jxi;
          Jxi << c1.real(), c2.real(), c1.imag(), c2.imag();
          return MatrixXd(m.T * Jxi * m.T.inverse());
        });
  }
  double d(double p2) const { return 2.0 * (p2 - 0.3) / (0.5 * T.squaredNorm()); }
};

double m_x0(const Vector2d& p) { return p[0]; }  // NormalFormMap::x0(p)[0]

// The root of theta(p2) = target for theta = 1 + p2 / 2 + p2^2
double theta_root(double target) { return 0.5 * (-0.5 + std::sqrt(0.25 + 4.0 * (target - 1.0))); }

}  // namespace

TEST(NeimarkSackerCurve, DelayedLogisticCurveWithItsLyapunovCoefficientAndStrongResonances) {
  FunctionMap2 F = delayed_logistic();
  CurveOptions o;
  o.p_min = Vector2d(0.0, -2.5);
  o.p_max = Vector2d(10.0, 0.8);
  o.ds = 0.05;
  VectorXd x(2);
  x << 0.5, 0.5;
  const TwoParameterCurve c = continue_bifurcation_curve(F, NormalFormType::kNeimarkSacker, x, Vector2d(2.01, 0.0), o);
  EXPECT_EQ(c.end_backward, "parameter_bound");
  EXPECT_EQ(c.end_forward, "parameter_bound");
  ASSERT_GT(c.points.size(), 20u);
  double c_lo = 1, c_hi = -1;
  const CurvePoint* logistic = nullptr;
  for (const CurvePoint& q : c.points) {
    EXPECT_NEAR(q.p[0], 2.0, 1e-10) << "c = " << q.p[1];
    EXPECT_NEAR(q.kappa, 0.5 * (1 + q.p[1]), 1e-10);
    EXPECT_NEAR(q.x[0], 0.5, 1e-10);
    for (const auto& m : q.multipliers) EXPECT_NEAR(std::abs(m), 1.0, 1e-9);
    c_lo = std::min(c_lo, q.p[1]);
    c_hi = std::max(c_hi, q.p[1]);
    if (std::abs(q.p[1]) < 1e-12) logistic = &q;
  }
  EXPECT_LT(c_lo, -2.3);
  EXPECT_GT(c_hi, 0.7);
  // The delayed logistic map itself (c = 0, the corrected start): theta = pi / 3 and, with |q| = 1,
  // d = -1 (supercritical; -2 with Kuznetsov's q = (e^{i pi/3}, 1), d scaling with |q|^2). Derived
  // independently of normal_forms.cpp's projection formula, by the Taylor-coefficient formula for c1 in
  // the complex coordinate w (Kuznetsov, Elements, 3rd ed., Sec. 4.7: x = x* + w q + conj(w q), c1 from
  // g20, g11, g02, g21; g21 = 0 as F is quadratic), exactly in sympy: docs/results.md holds the script.
  ASSERT_NE(logistic, nullptr);
  ASSERT_TRUE(logistic->normal_form.ok);
  EXPECT_NEAR(logistic->normal_form.theta, M_PI / 3, 1e-10);
  EXPECT_NEAR(logistic->normal_form.coefficient, -1.0, 1e-6);
  EXPECT_LT(logistic->normal_form.accuracy, 1e-6);
  EXPECT_EQ(logistic->normal_form.criticality, "supercritical");
  const Codim2Point* r4 = find(c, "resonance_1_4");
  const Codim2Point* r3 = find(c, "resonance_1_3");
  ASSERT_NE(r4, nullptr);
  ASSERT_NE(r3, nullptr);
  EXPECT_NEAR(r4->at.p[0], 2.0, 1e-8);
  EXPECT_NEAR(r4->at.p[1], -1.0, 1e-8);
  EXPECT_NEAR(r3->at.p[0], 2.0, 1e-8);
  EXPECT_NEAR(r3->at.p[1], -2.0, 1e-8);
  for (const auto& m : r4->at.multipliers) EXPECT_NEAR(std::abs(std::pow(m, 4) - 1.0), 0.0, 1e-7);
  for (const auto& m : r3->at.multipliers) EXPECT_NEAR(std::abs(std::pow(m, 3) - 1.0), 0.0, 1e-7);
  // d has a pole at 1:3 ((e^{2 i theta} - A) is singular there); a sign change through it is no Chenciner point
  for (const Codim2Point& q : c.codim2)
    if (q.type == "chenciner") EXPECT_LT(std::abs(q.at.normal_form.coefficient), 1e-6) << "at c = " << q.at.p[1];
  EXPECT_EQ(find(c, "resonance_1_2"), nullptr);  // at c = -3, beyond the bound
}

TEST(NeimarkSackerCurve, NormalFormMapChencinerAndResonancesAtTheirClosedForms) {
  NormalFormMap m;
  m.theta = [](double p2) { return 1.0 + 0.5 * p2 + p2 * p2; };
  FunctionMap2 F = m.family();
  CurveOptions o;
  o.p_min = Vector2d(-10.0, -0.2);
  o.p_max = Vector2d(10.0, 1.0);
  o.ds = 0.05;
  const Vector2d p0(0.1 * 0.1 + 0.003, 0.1);
  const TwoParameterCurve c =
      continue_bifurcation_curve(F, NormalFormType::kNeimarkSacker, VectorXd(m.x0(p0)), p0, o);
  EXPECT_EQ(c.end_backward, "parameter_bound");
  EXPECT_EQ(c.end_forward, "parameter_bound");
  ASSERT_GT(c.points.size(), 10u);
  for (const CurvePoint& q : c.points) {
    EXPECT_NEAR(q.p[0], q.p[1] * q.p[1], 1e-10) << "p2 = " << q.p[1];
    EXPECT_NEAR(q.kappa, std::cos(m.theta(q.p[1])), 1e-10);
    ASSERT_TRUE(q.normal_form.ok);
    EXPECT_NEAR(q.normal_form.coefficient, m.d(q.p[1]), 1e-6) << "p2 = " << q.p[1];
    if (std::abs(q.p[1] - 0.3) > 1e-4) EXPECT_EQ(q.normal_form.criticality, q.p[1] < 0.3 ? "supercritical" : "subcritical");
  }
  const Codim2Point* ch = find(c, "chenciner");
  ASSERT_NE(ch, nullptr);
  EXPECT_NEAR(ch->at.p[1], 0.3, 1e-8);
  EXPECT_NEAR(ch->at.p[0], 0.09, 1e-8);
  for (const auto& mu : ch->at.multipliers) EXPECT_NEAR(std::abs(mu), 1.0, 1e-9);
  const struct {
    const char* type;
    double theta;
  } resonances[] = {{"resonance_1_4", M_PI / 2}, {"resonance_1_3", 2 * M_PI / 3}};
  for (const auto& r : resonances) {
    const Codim2Point* q = find(c, r.type);
    ASSERT_NE(q, nullptr) << r.type;
    const double p2 = theta_root(r.theta);
    EXPECT_NEAR(q->at.p[1], p2, 1e-8) << r.type;
    EXPECT_NEAR(q->at.p[0], p2 * p2, 1e-8) << r.type;
    for (const auto& mu : q->at.multipliers) EXPECT_NEAR(std::abs(std::arg(mu)), r.theta, 1e-7) << r.type;
  }
  EXPECT_EQ(c.codim2.size(), 3u);  // nothing else: no real multiplier, no second pair
}

// d changing sign by a jump (Re c = -0.2 below p2 = 0.3, +0.2 above: as a hybrid map's third derivatives
// jump where an event moves inside the difference step) is located but labelled uncertain, a jump and
// not a zero; the true zero crossing of the test above carries no such note.
TEST(NeimarkSackerCurve, ACoefficientThatJumpsInSignIsNotAChencinerPoint) {
  NormalFormMap m;
  m.theta = [](double p2) { return 1.0 + 0.5 * p2 + p2 * p2; };
  m.re_c = [](double p2) { return p2 < 0.3 ? -0.2 : 0.2; };
  FunctionMap2 F = m.family();
  CurveOptions o;
  o.p_min = Vector2d(-10.0, -0.2);
  o.p_max = Vector2d(10.0, 0.5);
  o.ds = 0.05;
  const Vector2d p0(0.1 * 0.1 + 0.003, 0.1);
  const TwoParameterCurve c = continue_bifurcation_curve(F, NormalFormType::kNeimarkSacker, VectorXd(m.x0(p0)), p0, o);
  const Codim2Point* ch = find(c, "chenciner");
  ASSERT_NE(ch, nullptr);
  EXPECT_NEAR(ch->at.p[1], 0.3, 1e-6);
  EXPECT_NE(ch->note.find("jump"), std::string::npos) << ch->note;

  NormalFormMap smooth;
  smooth.theta = m.theta;
  FunctionMap2 Fs = smooth.family();
  const TwoParameterCurve cs = continue_bifurcation_curve(Fs, NormalFormType::kNeimarkSacker, VectorXd(smooth.x0(p0)), p0, o);
  const Codim2Point* genuine_point = find(cs, "chenciner");
  ASSERT_NE(genuine_point, nullptr);
  EXPECT_TRUE(genuine_point->note.empty()) << genuine_point->note;
}

TEST(NeimarkSackerCurve, LyapunovCoefficientIsContinuousThroughTheStrongResonanceInThreeDimensions) {
  // The delayed logistic family with a third, stable direction coupled both ways (quadratic and cubic
  // terms through it): d has no pole at 1:4 (only (I - A) and (e^{2 i theta} - A) are inverted), so it
  // must vary smoothly along the curve through c = -1.
  FunctionMap2 F(3, {"a", "c"}, [](const VectorXd& x, const Vector2d& p) {
    VectorXd f(3);
    f << p[0] * x[0] * (1 - x[1]) + 0.4 * (x[0] - 0.5) * x[2] + 0.2 * x[2] * x[2] * x[2],
        (1 - p[1]) * x[0] + p[1] * x[1], 0.3 * x[2] + (x[0] - x[1]) * (x[0] - x[1]);
    return f;
  }, [](const VectorXd& x, const Vector2d& p) {
    MatrixXd J(3, 3);
    J << p[0] * (1 - x[1]) + 0.4 * x[2], -p[0] * x[0], 0.4 * (x[0] - 0.5) + 0.6 * x[2] * x[2],
        1 - p[1], p[1], 0.0,
        2 * (x[0] - x[1]), -2 * (x[0] - x[1]), 0.3;
    return J;
  });
  CurveOptions o;
  o.p_min = Vector2d(0.0, -1.6);
  o.p_max = Vector2d(10.0, -0.4);
  o.ds = 0.02;
  o.ds_max = 0.02;
  VectorXd x(3);
  x << 0.5, 0.5, 0.0;
  const TwoParameterCurve c = continue_bifurcation_curve(F, NormalFormType::kNeimarkSacker, x, Vector2d(2.0, -0.5), o);
  ASSERT_GT(c.points.size(), 20u) << c.end_backward << " / " << c.end_forward;
  for (size_t k = 0; k + 1 < c.points.size(); ++k) {
    const NormalForm &a = c.points[k].normal_form, &b = c.points[k + 1].normal_form;
    ASSERT_TRUE(a.ok && b.ok);
    EXPECT_LT(std::abs(a.coefficient - b.coefficient), 0.1 * std::abs(a.coefficient)) << "c = " << c.points[k].p[1];
  }
  EXPECT_NE(find(c, "resonance_1_4"), nullptr);
  EXPECT_EQ(find(c, "chenciner"), nullptr);
}

TEST(NeimarkSackerCurve, FoldFlipAndDoubleNeimarkSackerPointsWhereAnotherMultiplierCrosses) {
  // The normal-form map's NS block (curve p1 = p2^2, theta = 1 + p2/2 + p2^2) with a decoupled block
  // whose multipliers reach the unit circle at p2 = 0.5, p1 = 0.25: mu = 0.5 + p2 (fold-NS), mu = -(0.5 + p2)
  // (flip-NS), or (0.5 + p2) e^{+-2i} (double NS).
  NormalFormMap m;
  m.theta = [](double p2) { return 1.0 + 0.5 * p2 + p2 * p2; };
  const FunctionMap2 ns = m.family();
  const struct {
    const char* type;
    int extra;
    double sign;
  } cases[] = {{"fold_neimark_sacker", 1, 1.0}, {"flip_neimark_sacker", 1, -1.0}, {"double_neimark_sacker", 2, 1.0}};
  for (const auto& k : cases) {
    const int n = 2 + k.extra;
    auto extra = [k](const Vector2d& p) {  // the decoupled block's linear map
      const double r = 0.5 + p[1];
      Eigen::Matrix2d E;
      if (k.extra == 1)
        E << k.sign * r, 0, 0, 0;
      else
        E << r * std::cos(2.0), -r * std::sin(2.0), r * std::sin(2.0), r * std::cos(2.0);
      return MatrixXd(E.topLeftCorner(k.extra, k.extra));
    };
    FunctionMap2 base = ns;
    FunctionMap2 F(
        n, {"p1", "p2"},
        [base, extra, n](const VectorXd& x, const Vector2d& p) mutable {
          VectorXd f(n);
          f.head(2) = base.evaluate(x.head(2), p, false).value;
          f.tail(n - 2) = extra(p) * x.tail(n - 2);
          f[2] += (x[0] - m_x0(p)) * (x[0] - m_x0(p));  // a quadratic coupling, zero at the fixed point
          return f;
        },
        [base, extra, n](const VectorXd& x, const Vector2d& p) mutable {
          MatrixXd J = MatrixXd::Zero(n, n);
          J.topLeftCorner(2, 2) = base.evaluate(x.head(2), p, true).F_x;
          J.bottomRightCorner(n - 2, n - 2) = extra(p);
          J(2, 0) += 2 * (x[0] - m_x0(p));
          return J;
        });
    CurveOptions o;
    o.p_min = Vector2d(-10.0, 0.0);
    o.p_max = Vector2d(10.0, 0.8);
    o.ds = 0.05;
    const Vector2d p0(0.2 * 0.2, 0.2);
    VectorXd x = VectorXd::Zero(n);
    x.head(2) = m.x0(p0);
    const TwoParameterCurve c = continue_bifurcation_curve(F, NormalFormType::kNeimarkSacker, x, p0, o);
    const Codim2Point* q = find(c, k.type);
    ASSERT_NE(q, nullptr) << k.type << ": " << c.end_backward << " / " << c.end_forward;
    EXPECT_NEAR(q->at.p[1], 0.5, 1e-8) << k.type;
    EXPECT_NEAR(q->at.p[0], 0.25, 1e-8) << k.type;
    int on_circle = 0;
    for (const auto& mu : q->at.multipliers) on_circle += std::abs(std::abs(mu) - 1.0) < 1e-7;
    EXPECT_EQ(on_circle, k.extra == 1 ? 3 : 4) << k.type;
    for (const Codim2Point& r : c.codim2)  // the other multiplier tests stay silent
      if (r.type.find("neimark_sacker") != std::string::npos) EXPECT_EQ(r.type, k.type);
  }
}
