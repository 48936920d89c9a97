// Continuation and bifurcations, first on maps whose bifurcations are known in closed form, then on the
// compass gait:
//   Henon map (x, y) -> (1 - a x^2 + y, b x), b = 0.3: fold of fixed points at a = -(1-b)^2/4, period
//     doubling at a = 3(1-b)^2/4; its period-2 orbit doubles at a = (1-b)^2 + (1+b)^2/4 (= 0.9125), from
//     trace(J2) = 4((1-b)^2 - a) + 2b = -(1 + b^2) with det(J2) = b^2;
//   delayed logistic map (x, y) -> (r x (1 - y), x): Neimark-Sacker at r = 2 (|lambda|^2 = r - 1);
//   compass gait in ground.slope: first period doubling by continuation against a bisection on the
//     multiplier with warm-started find_fixed_point; the period-2 branch from it; a branch cut short and
//     resumed (through JSON) equals the uninterrupted one; the fall boundary is a labelled end.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>

#include "stridemap/config/config.hpp"
#include "stridemap/continuation/branch_switching.hpp"
#include "stridemap/continuation/continuation.hpp"
#include "stridemap/fixedpoint/fixed_point.hpp"
#include "stridemap/floquet/floquet.hpp"

using namespace stridemap;

namespace {

constexpr double kB = 0.3;

std::shared_ptr<FunctionMap> henon() {
  return std::make_shared<FunctionMap>(
      2, "a",
      [](const Eigen::VectorXd& x, double a) {
        return Eigen::Vector2d(1.0 - a * x[0] * x[0] + x[1], kB * x[0]).eval();
      },
      [](const Eigen::VectorXd& x, double a) {
        Eigen::Matrix2d J;
        J << -2.0 * a * x[0], 1.0, kB, 0.0;
        return Eigen::MatrixXd(J);
      },
      [](const Eigen::VectorXd& x, double) { return Eigen::Vector2d(-x[0] * x[0], 0.0).eval(); });
}

// The fixed point of the Henon map that exists for all a > -(1-b)^2/4 and tends to 1/(1-b) at a = 0.
Eigen::VectorXd henon_fixed_point(double a) {
  const double x = a == 0.0 ? 1.0 / (1.0 - kB)
                            : (-(1.0 - kB) + std::sqrt((1.0 - kB) * (1.0 - kB) + 4.0 * a)) / (2.0 * a);
  return Eigen::Vector2d(x, kB * x);
}

std::shared_ptr<FunctionMap> delayed_logistic() {
  return std::make_shared<FunctionMap>(
      2, "r", [](const Eigen::VectorXd& x, double r) { return Eigen::Vector2d(r * x[0] * (1.0 - x[1]), x[0]).eval(); },
      [](const Eigen::VectorXd& x, double r) {
        Eigen::Matrix2d J;
        J << r * (1.0 - x[1]), -r * x[0], 1.0, 0.0;
        return Eigen::MatrixXd(J);
      },
      [](const Eigen::VectorXd& x, double) { return Eigen::Vector2d(x[0] * (1.0 - x[1]), 0.0).eval(); });
}

ContinuationOptions exact_options(double target) {
  ContinuationOptions o;
  o.target = target;
  o.ds = 0.02;
  o.ds_max = 0.1;
  o.newton.tolerance = 1e-13;
  o.newton.noise_tolerance = 1e-13;  // exact maps: no noise floor
  o.locate_tolerance = 1e-12;
  return o;
}

std::vector<const Bifurcation*> of_type(const Branch& b, BifurcationType t) {
  std::vector<const Bifurcation*> out;
  for (const Bifurcation& f : b.bifurcations)
    if (f.type == t) out.push_back(&f);
  return out;
}

// The squares of a multiplier set (the multipliers of F o F at a fixed point of F).
std::vector<Multiplier> squared(const std::vector<Multiplier>& m) {
  std::vector<Multiplier> s = m;
  for (Multiplier& x : s) x.value *= x.value;
  return s;
}

double max_consecutive_multiplier_jump(const Branch& b, size_t first, size_t last) {
  double worst = 0.0;
  for (size_t i = first; i + 1 <= last && i + 1 < b.points.size(); ++i)
    worst = std::max(worst, multiplier_distance(b.points[i].floquet.multipliers, b.points[i + 1].floquet.multipliers));
  return worst;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

Config compass(double slope) {
  Config c = Config::from_yaml_text("model: {type: compass_gait}\ninitial: {q: [-0.271, 0.542], qd: [1.092, -0.715]}");
  c.set_value("ground.slope", slope);
  return c;
}
constexpr double kCompassSlope0 = 0.0523598775598;

// A compass-gait branch in ground.slope from the 3 degree gait.
struct CompassFamily {
  std::unique_ptr<ReturnMap> map = make_return_map(compass(kCompassSlope0));
  ReturnMapFamily family{*map, "ground.slope"};
  Eigen::VectorXd x0;
  CompassFamily() {
    const FixedPointResult r = find_fixed_point(*map, map->initial_state());
    EXPECT_TRUE(r.converged) << r.reason;
    x0 = r.x;
  }
};

ContinuationOptions compass_options(double target) {
  ContinuationOptions o;
  o.target = target;
  o.ds = 0.02;
  o.ds_max = 0.1;
  o.newton.tolerance = 1e-11;
  o.locate_tolerance = 1e-10;
  return o;
}

void expect_same_branch(const Branch& a, const Branch& b) {
  ASSERT_EQ(a.points.size(), b.points.size());
  EXPECT_EQ(a.end, b.end);
  for (size_t i = 0; i < a.points.size(); ++i) {
    const BranchPoint &p = a.points[i], &q = b.points[i];
    EXPECT_EQ(p.p, q.p) << "point " << i;
    EXPECT_EQ(p.x, q.x) << "point " << i;
    EXPECT_EQ(p.tangent, q.tangent) << "point " << i;
    EXPECT_EQ(p.ds_next, q.ds_next) << "point " << i;
    ASSERT_EQ(p.floquet.multipliers.size(), q.floquet.multipliers.size());
    for (size_t k = 0; k < p.floquet.multipliers.size(); ++k)
      EXPECT_EQ(p.floquet.multipliers[k].value, q.floquet.multipliers[k].value) << "point " << i;
  }
  ASSERT_EQ(a.bifurcations.size(), b.bifurcations.size());
  for (size_t i = 0; i < a.bifurcations.size(); ++i) {
    EXPECT_EQ(a.bifurcations[i].type, b.bifurcations[i].type);
    EXPECT_EQ(a.bifurcations[i].p, b.bifurcations[i].p);
    EXPECT_EQ(a.bifurcations[i].x, b.bifurcations[i].x);
  }
}

}  // namespace

// ---------------------------------------------------------------------------------------------------
// Closed-form maps

TEST(ContinuationHenon, FoldOfFixedPointsLocatedAndFollowed) {
  auto F = henon();
  // from a = -0.06 downward: around the fold at a = -(1-b)^2/4 and back up the other branch to a = -0.05
  ContinuationOptions o = exact_options(-0.05);
  o.direction = -1;
  const Branch br = isol_to_branch(*F, henon_fixed_point(-0.06), -0.06, o);
  ASSERT_EQ(br.end, BranchEnd::kReachedTarget) << branch_summary(br);
  const auto folds = of_type(br, BifurcationType::kFold);
  ASSERT_EQ(folds.size(), 1u) << branch_summary(br);
  const double exact = -(1.0 - kB) * (1.0 - kB) / 4.0;
  EXPECT_LT(std::abs(folds[0]->p - exact), 1e-8 * std::abs(exact)) << folds[0]->p;
  std::printf("Henon fold: a = %.15f, exact %.15f, relative error %.1e\n", folds[0]->p, exact,
              std::abs(folds[0]->p / exact - 1.0));
  EXPECT_NEAR(folds[0]->critical.value.real(), 1.0, 1e-6);
  EXPECT_NEAR(folds[0]->x[0], (1.0 - kB) / (-2.0 * exact), 1e-5);  // x = -(1-b)/(2a) at the fold
  EXPECT_TRUE(of_type(br, BifurcationType::kPeriodDoubling).empty());
  EXPECT_TRUE(of_type(br, BifurcationType::kNeimarkSacker).empty());
  // the branch followed the fold: it ends exactly at the target, on the other fixed point
  const BranchPoint& last = br.points.back();
  EXPECT_EQ(last.p, -0.05);
  const double x_other = (-(1.0 - kB) - std::sqrt((1.0 - kB) * (1.0 - kB) - 0.2)) / (-0.1);
  EXPECT_NEAR(last.x[0], x_other, 1e-10);
  double p_min = 0.0;
  for (const BranchPoint& p : br.points) p_min = std::min(p_min, p.p);
  EXPECT_GE(p_min, exact - 1e-12);  // never beyond the fold
}

TEST(ContinuationHenon, PeriodDoublingLocated) {
  auto F = henon();
  const Branch br = isol_to_branch(*F, henon_fixed_point(0.0), 0.0, exact_options(0.5));
  ASSERT_EQ(br.end, BranchEnd::kReachedTarget) << branch_summary(br);
  const auto pds = of_type(br, BifurcationType::kPeriodDoubling);
  ASSERT_EQ(pds.size(), 1u) << branch_summary(br);
  const double exact = 3.0 * (1.0 - kB) * (1.0 - kB) / 4.0;
  EXPECT_LT(std::abs(pds[0]->p - exact), 1e-8 * exact) << pds[0]->p;
  std::printf("Henon period doubling: a = %.15f, exact %.15f, relative error %.1e\n", pds[0]->p, exact,
              std::abs(pds[0]->p / exact - 1.0));
  EXPECT_NEAR(pds[0]->critical.value.real(), -1.0, 1e-8);
  EXPECT_NEAR(pds[0]->critical.value.imag(), 0.0, 1e-12);
  // the critical eigenvector: F_x v = -v at the located point
  const ParametricEvaluation ev = F->evaluate(pds[0]->x, pds[0]->p, true);
  const Eigen::VectorXd v = pds[0]->critical.vector.real();
  EXPECT_LT((ev.F_x * v + v).norm(), 1e-7);
  EXPECT_TRUE(of_type(br, BifurcationType::kFold).empty());
  // stable before, unstable after
  EXPECT_TRUE(br.points.front().floquet.stable);
  EXPECT_FALSE(br.points.back().floquet.stable);
}

TEST(ContinuationDelayedLogistic, NeimarkSackerLocated) {
  auto F = delayed_logistic();
  const Branch br = isol_to_branch(*F, Eigen::Vector2d(1.0 / 3.0, 1.0 / 3.0), 1.5, exact_options(2.5));
  ASSERT_EQ(br.end, BranchEnd::kReachedTarget) << branch_summary(br);
  const auto ns = of_type(br, BifurcationType::kNeimarkSacker);
  ASSERT_EQ(ns.size(), 1u) << branch_summary(br);
  EXPECT_LT(std::abs(ns[0]->p - 2.0), 1e-8 * 2.0) << ns[0]->p;
  std::printf("delayed logistic Neimark-Sacker: r = %.15f, exact 2, relative error %.1e\n", ns[0]->p,
              std::abs(ns[0]->p / 2.0 - 1.0));
  EXPECT_NEAR(ns[0]->critical.abs(), 1.0, 1e-8);
  EXPECT_NEAR(ns[0]->critical.angle(), M_PI / 3.0, 1e-7);  // lambda^2 - lambda + 1 = 0 at r = 2
  EXPECT_NEAR(ns[0]->x[0], 0.5, 1e-8);                     // x = 1 - 1/r
  EXPECT_TRUE(of_type(br, BifurcationType::kPeriodDoubling).empty());
  EXPECT_TRUE(of_type(br, BifurcationType::kFold).empty());
}

TEST(ContinuationHenon, PeriodTwoBranchFromDoublingAndItsDoubling) {
  auto F = henon();
  const Branch br1 = isol_to_branch(*F, henon_fixed_point(0.0), 0.0, exact_options(0.5));
  const auto pds = of_type(br1, BifurcationType::kPeriodDoubling);
  ASSERT_EQ(pds.size(), 1u);
  std::unique_ptr<ParametricMap> F2 = F->doubled();
  ASSERT_EQ(F2->iterates(), 2);
  ContinuationOptions o = exact_options(1.0);
  o.ds = 0.01;
  const Branch br2 = pd_to_doubled_branch(*F2, *pds[0], o);
  ASSERT_EQ(br2.end, BranchEnd::kReachedTarget) << branch_summary(br2);
  ASSERT_GE(br2.points.size(), 5u);
  // at the switch point the period-2 multipliers are the squares of the period-1 ones, one of them +1
  const BranchPoint& p0 = br2.points.front();
  EXPECT_EQ(p0.label, "pd_switch");
  EXPECT_LT(multiplier_distance(p0.floquet.multipliers, squared(pds[0]->floquet.multipliers)), 1e-10);
  EXPECT_NEAR(p0.floquet.multipliers.front().value.real(), 1.0, 1e-8);
  // continuous: the first steps change the multipliers by O(ds), and a is O(ds^2) from the switch point
  EXPECT_LT(multiplier_distance(p0.floquet.multipliers, br2.points[1].floquet.multipliers), 0.05);
  EXPECT_LT(max_consecutive_multiplier_jump(br2, 0, 4), 0.1);
  EXPECT_LT(std::abs(br2.points[1].p - p0.p), 1e-2);
  // genuinely period 2 beyond the switch: F(x) != x, F(F(x)) = x
  const BranchPoint& mid = br2.points[br2.points.size() / 2];
  EXPECT_GT((F->evaluate(mid.x, mid.p, false).value - mid.x).norm(), 1e-2);
  EXPECT_LT((F2->evaluate(mid.x, mid.p, false).value - mid.x).norm(), 1e-12);
  // the next doubling, against the closed form and a bisection on the period-2 multiplier
  const auto pd2 = of_type(br2, BifurcationType::kPeriodDoubling);
  ASSERT_EQ(pd2.size(), 1u) << branch_summary(br2);
  const double closed_form = (1.0 - kB) * (1.0 - kB) + (1.0 + kB) * (1.0 + kB) / 4.0;
  EXPECT_LT(std::abs(pd2[0]->p - closed_form), 1e-8 * closed_form) << pd2[0]->p;
  // bisection: the period-2 orbit at each a by Newton on F o F (warm-started), its multiplier + 1
  const BranchPoint& before = br2.points[pd2[0]->after_point];
  const BranchPoint& after = br2.points[pd2[0]->after_point + 1];
  Eigen::VectorXd x = before.x;
  auto most_negative_plus_one = [&](double a) {
    const CorrectedPoint c = correct_at_parameter(*F2, x, a, NewtonOptions{20, 1e-14, 1.0});
    EXPECT_TRUE(c.ok) << c.detail;
    x = c.x;
    const FloquetResult f = floquet_multipliers(c.at.F_x, 0);
    double m = 1e300;
    for (const Multiplier& z : f.multipliers) m = std::min(m, z.value.real());
    return m + 1.0;
  };
  double lo = before.p, hi = after.p;
  ASSERT_LT(most_negative_plus_one(hi), 0.0);
  ASSERT_GT(most_negative_plus_one(lo), 0.0);
  while (hi - lo > 1e-13) {
    const double m = 0.5 * (lo + hi);
    (most_negative_plus_one(m) > 0 ? lo : hi) = m;
  }
  EXPECT_LT(std::abs(pd2[0]->p - 0.5 * (lo + hi)), 1e-8 * closed_form);
  EXPECT_LT(std::abs(0.5 * (lo + hi) - closed_form), 1e-10);
  std::printf("Henon period-2 doubling: continuation a = %.15f, bisection %.15f, closed form %.15f\n", pd2[0]->p,
              0.5 * (lo + hi), closed_form);
}

TEST(Continuation, TargetBoundsAndMaxPoints) {
  auto F = henon();
  ContinuationOptions o = exact_options(0.5);
  o.p_max = 0.2;  // a bound before the target is hit exactly, labelled
  Branch br = isol_to_branch(*F, henon_fixed_point(0.0), 0.0, o);
  EXPECT_EQ(br.end, BranchEnd::kParameterBound);
  EXPECT_EQ(br.points.back().p, 0.2);
  o = exact_options(0.5);
  o.max_points = 3;
  br = isol_to_branch(*F, henon_fixed_point(0.0), 0.0, o);
  EXPECT_EQ(br.end, BranchEnd::kMaxPoints);
  EXPECT_EQ(br.points.size(), 3u);
  // downward when the target is below
  br = isol_to_branch(*F, henon_fixed_point(0.0), 0.0, exact_options(-0.1));
  EXPECT_EQ(br.end, BranchEnd::kReachedTarget);
  EXPECT_EQ(br.points.back().p, -0.1);
  EXPECT_TRUE(br.bifurcations.empty());
  // JSON round trip is exact
  const Branch back = branch_from_json(nlohmann::json::parse(branch_to_json(br).dump()));
  expect_same_branch(br, back);
}

TEST(Continuation, ClosedBranchEndsWhenBackAtItsStart) {
  // x -> x - 2 (x^2 + p^2 - 1): the fixed points are the unit circle, multiplier 1 - 4x: folds at p = +-1
  // (x = 0), period doublings at x = 1/2, p = +-sqrt(3)/2
  FunctionMap F(
      1, "p",
      [](const Eigen::VectorXd& x, double p) { return Eigen::VectorXd::Constant(1, x[0] - 2.0 * (x[0] * x[0] + p * p - 1.0)); },
      [](const Eigen::VectorXd& x, double) { return Eigen::MatrixXd::Constant(1, 1, 1.0 - 4.0 * x[0]); },
      [](const Eigen::VectorXd&, double p) { return Eigen::VectorXd::Constant(1, -4.0 * p); });
  ContinuationOptions o = exact_options(2.0);  // never reached
  o.ds = 0.05;
  o.ds_max = 0.2;
  const Branch br = isol_to_branch(F, Eigen::VectorXd::Constant(1, 0.6), 0.8, o);
  ASSERT_EQ(br.end, BranchEnd::kClosedLoop) << branch_summary(br);
  const auto folds = of_type(br, BifurcationType::kFold);
  const auto pds = of_type(br, BifurcationType::kPeriodDoubling);
  ASSERT_EQ(folds.size(), 2u) << branch_summary(br);
  ASSERT_EQ(pds.size(), 2u) << branch_summary(br);
  EXPECT_NEAR(folds[0]->p, 1.0, 1e-10);
  EXPECT_NEAR(folds[1]->p, -1.0, 1e-10);
  EXPECT_NEAR(pds[0]->p, std::sqrt(0.75), 1e-10);
  EXPECT_NEAR(pds[1]->p, -std::sqrt(0.75), 1e-10);
  EXPECT_NEAR(pds[0]->x[0], 0.5, 1e-10);
  EXPECT_LT(br.points.size(), 80u);
}

// ---------------------------------------------------------------------------------------------------
// Compass gait

TEST(ContinuationCompass, FirstPeriodDoublingAgreesWithBisectionOnTheMultiplier) {
  const auto t0 = std::chrono::steady_clock::now();
  CompassFamily cf;
  const Branch br = isol_to_branch(cf.family, cf.x0, kCompassSlope0, compass_options(0.09));
  ASSERT_EQ(br.end, BranchEnd::kReachedTarget) << branch_summary(br);
  const auto pds = of_type(br, BifurcationType::kPeriodDoubling);
  ASSERT_EQ(pds.size(), 1u) << branch_summary(br);
  const double continued = pds[0]->p;
  EXPECT_NEAR(pds[0]->critical.value.real(), -1.0, 1e-7);
  EXPECT_TRUE(pds[0]->located);
  EXPECT_TRUE(br.points.front().floquet.stable);
  EXPECT_FALSE(br.points.back().floquet.stable);
  for (const BranchPoint& p : br.points) {
    EXPECT_EQ(p.events, "H");
    EXPECT_EQ(p.floquet.trivial.size(), 1u);
    EXPECT_GT(p.period, 0.7);
    EXPECT_GT(p.step_length, 0.0);
  }
  const double t_cont = seconds_since(t0);

  // Directly: the slope where the most negative real multiplier is -1, by bisection, each slope's fixed
  // point by find_fixed_point warm-started from the previous one.
  const auto t1 = std::chrono::steady_clock::now();
  std::unique_ptr<ReturnMap> map = make_return_map(compass(kCompassSlope0));
  FixedPointOptions fo;  // default tolerance 1e-8: Levenberg-Marquardt stalls at residuals ~1e-9 here
  Eigen::VectorXd x = cf.x0;
  auto g = [&](double slope) {
    map->set_parameter("ground.slope", slope);
    const FixedPointResult r = find_fixed_point(*map, x, fo);
    EXPECT_TRUE(r.converged) << r.reason << " residual " << r.residual << " at slope " << slope;
    x = r.x;
    const FloquetResult f = floquet_multipliers(r.at.jacobian, map->structural_zero_count(r.at));
    double m = 1e300;
    for (const Multiplier& z : f.multipliers)
      if (std::abs(z.value.imag()) < 1e-12) m = std::min(m, z.value.real());
    return m + 1.0;
  };
  double lo = 0.0724, hi = 0.0774;  // -0.69 and -1.04 (real pair) at these slopes
  ASSERT_GT(g(lo), 0.0);
  ASSERT_LT(g(hi), 0.0);
  while (hi - lo > 1e-11) {
    const double m = 0.5 * (lo + hi);
    (g(m) > 0 ? lo : hi) = m;
  }
  const double bisected = 0.5 * (lo + hi);
  EXPECT_NEAR(continued, bisected, 1e-7);
  std::printf("compass gait first period doubling: continuation %.12f, bisection %.12f, |diff| %.2e "
              "(%.2f s, %.2f s; %zu points, %ld corrections)\n",
              continued, bisected, std::abs(continued - bisected), t_cont, seconds_since(t1), br.points.size(),
              br.corrections);
}

TEST(ContinuationCompass, PeriodTwoBranchStartsAtTheDoublingWithContinuousMultipliers) {
  CompassFamily cf;
  const Branch br1 = isol_to_branch(cf.family, cf.x0, kCompassSlope0, compass_options(0.08));
  const auto pds = of_type(br1, BifurcationType::kPeriodDoubling);
  ASSERT_EQ(pds.size(), 1u) << branch_summary(br1);
  std::unique_ptr<ParametricMap> F2 = cf.family.doubled();
  EXPECT_EQ(F2->iterates(), 2);
  ContinuationOptions o = compass_options(0.09);
  o.ds = 0.005;
  o.max_points = 60;
  const Branch br2 = pd_to_doubled_branch(*F2, *pds[0], o);
  ASSERT_EQ(br2.end, BranchEnd::kReachedTarget) << branch_summary(br2);
  const BranchPoint& p0 = br2.points.front();
  EXPECT_LT(multiplier_distance(p0.floquet.multipliers, squared(pds[0]->floquet.multipliers)), 1e-7);
  EXPECT_NEAR(p0.floquet.multipliers.front().value.real(), 1.0, 1e-6);
  EXPECT_LT(multiplier_distance(p0.floquet.multipliers, br2.points[1].floquet.multipliers), 0.05);
  EXPECT_LT(max_consecutive_multiplier_jump(br2, 0, 4), 0.1);
  // the period-2 gait exists on the unstable side of the period-1 one, has two different steps, and is
  // stable up to its own period doubling (to period 4)
  const auto pd2 = of_type(br2, BifurcationType::kPeriodDoubling);
  ASSERT_EQ(pd2.size(), 1u) << branch_summary(br2);
  EXPECT_GT(pd2[0]->p, pds[0]->p);
  for (size_t i = 1; i < br2.points.size(); ++i) {
    const BranchPoint& p = br2.points[i];
    EXPECT_GT(p.p, pds[0]->p);
    EXPECT_EQ(p.events, "HH");
    EXPECT_EQ(p.floquet.stable, p.p < pd2[0]->p) << "point " << i << " at slope " << p.p;
  }
  const BranchPoint& mid = br2.points[pd2[0]->after_point];
  const ParametricEvaluation one_step = cf.family.evaluate(mid.x, mid.p, false);
  ASSERT_TRUE(one_step.ok);
  EXPECT_GT((one_step.value - mid.x).norm(), 1e-3);
  // the doubling to period 4 against a bisection on the period-2 map's multiplier (find_fixed_point on
  // the config with section.period = 2, warm-started)
  Config c2 = compass(kCompassSlope0);
  c2.set_value("section.period", 2.0);
  std::unique_ptr<ReturnMap> map2 = make_return_map(c2);
  Eigen::VectorXd x = mid.x;
  auto g = [&](double slope) {
    map2->set_parameter("ground.slope", slope);
    const FixedPointResult r = find_fixed_point(*map2, x);
    EXPECT_TRUE(r.converged) << r.reason;
    x = r.x;
    const FloquetResult f = floquet_multipliers(r.at.jacobian, map2->structural_zero_count(r.at));
    double m = 1e300;
    for (const Multiplier& z : f.multipliers)
      if (std::abs(z.value.imag()) < 1e-12) m = std::min(m, z.value.real());
    return m + 1.0;
  };
  double lo = mid.p, hi = br2.points[pd2[0]->after_point + 1].p;
  ASSERT_GT(g(lo), 0.0);
  ASSERT_LT(g(hi), 0.0);
  while (hi - lo > 1e-11) {
    const double m = 0.5 * (lo + hi);
    (g(m) > 0 ? lo : hi) = m;
  }
  EXPECT_NEAR(pd2[0]->p, 0.5 * (lo + hi), 1e-7);
  std::printf("compass gait period 2 -> 4: continuation %.12f, bisection %.12f (period 1 -> 2 at %.12f)\n",
              pd2[0]->p, 0.5 * (lo + hi), pds[0]->p);
}

// The corrector's first iterates start from dF/dp extrapolated along the branch (continuation.hpp,
// Derivatives) instead of their own (two more maps each): the same doubling and the same gait at the
// target to the corrector's tolerance, with fewer dF/dp evaluations.
TEST(ContinuationCompass, ExtrapolatedParameterDerivativeMovesNoResult) {
  CompassFamily cf;
  ContinuationOptions own = compass_options(0.09);
  own.extrapolate_parameter_derivative = false;
  const Branch a = isol_to_branch(cf.family, cf.x0, kCompassSlope0, compass_options(0.09));
  const Branch b = isol_to_branch(cf.family, cf.x0, kCompassSlope0, own);
  ASSERT_EQ(a.end, BranchEnd::kReachedTarget) << branch_summary(a);
  ASSERT_EQ(b.end, BranchEnd::kReachedTarget) << branch_summary(b);
  const auto pa = of_type(a, BifurcationType::kPeriodDoubling), pb = of_type(b, BifurcationType::kPeriodDoubling);
  ASSERT_EQ(pa.size(), 1u);
  ASSERT_EQ(pb.size(), 1u);
  EXPECT_NEAR(pa[0]->p, pb[0]->p, 1e-10);  // the location tolerance, compass_options
  const BranchPoint &ea = a.points.back(), &eb = b.points.back();
  EXPECT_EQ(ea.p, eb.p);
  EXPECT_LT((ea.x - eb.x).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_LT(multiplier_distance(ea.floquet.multipliers, eb.floquet.multipliers), 1e-9);
  EXPECT_LT(a.parameter_derivatives, b.parameter_derivatives);
  std::printf("dF/dp evaluations %ld extrapolated, %ld own (F_x evaluations %ld, %ld); doubling moved %.1e, "
              "the target's gait %.1e\n",
              a.parameter_derivatives, b.parameter_derivatives, a.map_evaluations, b.map_evaluations,
              std::abs(pa[0]->p - pb[0]->p), (ea.x - eb.x).cwiseAbs().maxCoeff());
}

TEST(ContinuationCompass, InterruptedAndResumedEqualsUninterrupted) {
  CompassFamily cf;
  ContinuationOptions o = compass_options(0.09);
  o.parameter_scale = 0.09 - kCompassSlope0;  // as the command line does
  o.ds = 0.01;
  const Branch whole = isol_to_branch(cf.family, cf.x0, kCompassSlope0, o);
  ASSERT_EQ(whole.end, BranchEnd::kReachedTarget);
  ASSERT_GE(whole.points.size(), 6u);
  ASSERT_FALSE(whole.bifurcations.empty());

  // interrupted after 3 points (as by Ctrl-C), written to JSON and read back, then resumed
  ContinuationOptions stop = o;
  stop.on_point = [](const Branch& b) { return b.points.size() < 3; };
  const Branch part = isol_to_branch(cf.family, cf.x0, kCompassSlope0, stop);
  ASSERT_EQ(part.end, BranchEnd::kInterrupted);
  ASSERT_EQ(part.points.size(), 3u);
  // a fresh map, as a new process would have
  CompassFamily fresh;
  const Branch stored = branch_from_json(nlohmann::json::parse(branch_to_json(part).dump()));
  const Branch resumed = extend_branch(fresh.family, stored, o);
  expect_same_branch(whole, resumed);

  // cut by max_points past the doubling, resumed with a larger budget
  ContinuationOptions few = o;
  few.max_points = static_cast<int>(whole.points.size()) - 1;
  const Branch cut = isol_to_branch(cf.family, cf.x0, kCompassSlope0, few);
  ASSERT_EQ(cut.end, BranchEnd::kMaxPoints);
  expect_same_branch(whole, extend_branch(cf.family, cut, o));
}

TEST(ContinuationCompass, FallBoundaryIsALabelledEnd) {
  CompassFamily cf;
  ContinuationOptions o = compass_options(0.4);
  o.detect_bifurcations = false;
  o.ds_max = 0.3;
  o.ds_min = 1e-4;
  const Branch br = isol_to_branch(cf.family, cf.x0, kCompassSlope0, o);
  ASSERT_EQ(br.end, BranchEnd::kFallBoundary) << branch_summary(br);
  EXPECT_EQ(br.end_outcome, "invalid_impact");
  std::printf("%s", branch_summary(br).c_str());
  // the gait exists up to the last point and not a little beyond it
  const BranchPoint& last = br.points.back();
  EXPECT_GT(last.p, 0.19);
  EXPECT_LT(last.p, 0.25);
  const CorrectedPoint beyond = correct_at_parameter(cf.family, last.x, last.p + 1e-3, NewtonOptions{});
  EXPECT_FALSE(beyond.ok);
}

TEST(ContinuationBiped3d, HipLockLostBeforeHeelStrikeIsLocated) {
  // the controlled 3D gait (hip lock before each heel strike, events LL) on a smaller virtual slope: the
  // lock stops happening before heel strike
  std::unique_ptr<ReturnMap> map = make_return_map(Config::from_file(std::string(STRIDEMAP_DATA_DIR) + "/controlled_spline.yaml"));
  const std::string key = "control.energy_feedback.virtual_slope";
  ReturnMapFamily family(*map, key);
  const FixedPointResult r = find_fixed_point(*map, map->initial_state());
  ASSERT_TRUE(r.converged) << r.reason;
  ContinuationOptions o;
  o.target = -0.032;
  o.parameter_scale = 0.052;
  const Branch br = isol_to_branch(family, r.x, map->parameter(key), o);
  ASSERT_EQ(br.end, BranchEnd::kReachedTarget) << branch_summary(br);
  EXPECT_EQ(br.points.front().events, "LL");
  EXPECT_EQ(br.points.back().events, "HH");
  const auto changes = of_type(br, BifurcationType::kEventSequenceChanged);
  ASSERT_EQ(changes.size(), 1u) << branch_summary(br);
  const Bifurcation& e = *changes[0];
  EXPECT_TRUE(e.located);
  EXPECT_LT(e.accuracy, 1e-8 * std::abs(e.p));
  // on either side of the located value: 1e-9 away (3.5e-8 relative), since closer than ~1e-10 the event
  // sequence at fixed p depends on where within the Newton tolerance (1e-10) the corrector stops
  const double h = std::max(10.0 * e.accuracy, 1e-9);
  const CorrectedPoint above = correct_at_parameter(family, e.x, e.p + h, NewtonOptions{});
  const CorrectedPoint below = correct_at_parameter(family, e.x, e.p - h, NewtonOptions{});
  ASSERT_TRUE(above.ok && below.ok);
  EXPECT_EQ(above.at.events, "LL");
  EXPECT_NE(below.at.events, "LL");
  std::printf("controlled biped3d: hip lock lost before heel strike at virtual slope %.12f (+- %.1e), %s\n", e.p,
              e.accuracy, e.detail.c_str());
}

TEST(ContinuationCompass, KeysAreChecked) {
  auto map = make_return_map(compass(kCompassSlope0));
  try {
    ReturnMapFamily f(*map, "ground.slop");
    FAIL() << "no error for an unknown key";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("ground.slope"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ReturnMapFamily(*map, "section.period"), ConfigError);
  EXPECT_THROW(ReturnMapFamily(*map, "model.type"), ConfigError);
  EXPECT_THROW(ReturnMapFamily(*map, "initial.q"), ConfigError);
  ReturnMapFamily f(*map, "ground.slope");
  const ParametricEvaluation ev = f.evaluate(map->initial_state(), 0.7, false);  // outside [-0.5, 0.5]
  EXPECT_FALSE(ev.ok);
  EXPECT_EQ(ev.outcome, "parameter_out_of_bounds");
}
