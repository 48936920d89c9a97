// Return maps, fixed points and Floquet multipliers: exact (sensitivities + saltation) against finite
// differences, convergence under tighter tolerances, known gaits of the simplest walker and the compass
// gait, symmetry of the 3D gait, single against multiple shooting on unstable cycles.
#include <gtest/gtest.h>

#include "stridemap/config/config.hpp"
#include "stridemap/fixedpoint/fixed_point.hpp"
#include "stridemap/floquet/floquet.hpp"
#include "stridemap/report/stability_report.hpp"
#include "stridemap/returnmap/return_map.hpp"

using namespace stridemap;

namespace {

Config simplest(double slope, const std::vector<double>& q, const std::vector<double>& qd) {
  Config c = Config::from_yaml_text("model: {type: simplest_walker}");
  c.set_value("ground.slope", slope);
  c.set_value("initial.q", q);
  c.set_value("initial.qd", qd);
  return c;
}

Config compass(double slope) {
  Config c = Config::from_yaml_text("model: {type: compass_gait}\ninitial: {q: [-0.271, 0.542], qd: [1.092, -0.715]}");
  c.set_value("ground.slope", slope);
  return c;
}

Config data(const std::string& name) { return Config::from_file(std::string(STRIDEMAP_DATA_DIR) + "/" + name); }

FixedPointResult solve(ReturnMap& map, const std::string& method = "single") {
  FixedPointOptions o;
  o.method = method;
  return find_fixed_point(map, map.initial_state(), o);
}

// Exact multipliers against Richardson finite differences, and their change when the integrator
// tolerances are tightened tenfold.
void check_multipliers(ReturnMap& map, const Eigen::VectorXd& x) {
  const MapEvaluation ev = map.evaluate(x, true);
  ASSERT_TRUE(ev.ok) << ev.detail;
  const int z = map.structural_zero_count(ev);
  const FloquetResult exact = floquet_multipliers(ev.jacobian, z);
  EXPECT_TRUE(exact.trivial_split_ok);
  IntegratorOptions keep = map.integrator(), tight = keep;
  tight.rtol = tight.atol = 1e-12;
  map.set_integrator(tight);
  bool ok = false;
  const Eigen::MatrixXd Jfd = finite_difference_jacobian(map, x, 1e-4, &ok);
  ASSERT_TRUE(ok);
  const FloquetResult fd = floquet_multipliers(Jfd, z);
  EXPECT_LT(multiplier_distance(exact.multipliers, fd.multipliers), 1e-6);
  // convergence: the fixed point and the multipliers at rtol and at rtol / 10
  map.set_integrator(keep);
  const FixedPointResult a = find_fixed_point(map, x);
  IntegratorOptions tenfold = keep;
  tenfold.rtol /= 10;
  tenfold.atol /= 10;
  map.set_integrator(tenfold);
  const FixedPointResult b = find_fixed_point(map, x);
  map.set_integrator(keep);
  ASSERT_TRUE(a.converged && b.converged);
  const FloquetResult fa = floquet_multipliers(a.at.jacobian, z), fb = floquet_multipliers(b.at.jacobian, z);
  EXPECT_LT(multiplier_distance(fa.multipliers, fb.multipliers), 1e-7);
  EXPECT_LT((a.x - b.x).cwiseAbs().maxCoeff(), 1e-8);
}

}  // namespace

TEST(SimplestWalker, LongPeriodGaitIsGarciasStableCycle) {
  auto map = make_return_map(simplest(0.009, {0.2, 0.4}, {-0.2, -0.016}));
  const FixedPointResult r = solve(*map);
  ASSERT_TRUE(r.converged) << r.reason;
  // Garcia et al. (1998), Table/eq. (8) for gamma = 0.009: theta* = 0.200310900, theta_dot* = -0.199832473
  EXPECT_NEAR(r.x[0], 0.200310900, 2e-8);
  EXPECT_NEAR(r.x[2], -0.199832473, 2e-8);
  EXPECT_NEAR(r.at.x_next[1], 2.0 * r.at.x_next[0], 1e-12);  // the image is on the section: phi = 2 theta
  const FloquetResult f = floquet_multipliers(r.at.jacobian, map->structural_zero_count(r.at));
  ASSERT_EQ(f.multipliers.size(), 2u);
  EXPECT_TRUE(f.stable);
  EXPECT_NEAR(f.multipliers[0].value.real(), -0.190, 5e-3);  // Garcia: -0.19 +- 0.58 i
  EXPECT_NEAR(std::abs(f.multipliers[0].value.imag()), 0.558, 5e-3);
  check_multipliers(*map, r.x);
}

TEST(SimplestWalker, ShortPeriodGaitIsUnstableAndFoundByBothShootings) {
  auto map = make_return_map(simplest(0.009, {0.1939, 0.3878}, {-0.2039, -0.01514}));
  const FixedPointResult r = solve(*map);
  ASSERT_TRUE(r.converged) << r.reason;
  EXPECT_NEAR(r.x[0], 0.193937370, 2e-8);  // Garcia's short-period gait
  const FloquetResult f = floquet_multipliers(r.at.jacobian, map->structural_zero_count(r.at));
  EXPECT_FALSE(f.stable);
  EXPECT_GT(f.spectral_radius, 1.0);
  check_multipliers(*map, r.x);
  // period-2 formulation (stride map: two nodes) with multiple shooting finds the same gait
  Config c = simplest(0.009, {0.1939, 0.3878}, {-0.2039, -0.01514});
  c.set_value("section.map", std::string("stride"));
  auto stride = make_return_map(c);
  const FixedPointResult m = solve(*stride, "multiple");
  ASSERT_TRUE(m.converged) << m.reason;
  EXPECT_EQ(m.method, "multiple");
  EXPECT_NEAR(m.x[0], r.x[0], 1e-9);
}

TEST(CompassGait, StableGaitsAcrossShallowSlopes) {
  for (double slope : {0.03, 0.0523598775598, 0.06}) {
    auto map = make_return_map(compass(slope));
    Eigen::VectorXd x = guess_by_iteration(*map, map->initial_state(), 30);
    const FixedPointResult r = find_fixed_point(*map, x);
    ASSERT_TRUE(r.converged) << "slope " << slope << ": " << r.reason;
    const FloquetResult f = floquet_multipliers(r.at.jacobian, map->structural_zero_count(r.at));
    EXPECT_EQ(f.multipliers.size(), 3u);
    EXPECT_TRUE(f.stable) << "slope " << slope;
    // the image is on the section: the legs are symmetric about the normal
    EXPECT_NEAR(r.at.x_next[1], -2.0 * r.at.x_next[0], 1e-12);
    check_multipliers(*map, r.x);
  }
}

TEST(Biped3d, ControlledSplineGaitIsStableAndSymmetric) {
  auto map = make_return_map(data("controlled_spline.yaml"));
  const FixedPointResult r = solve(*map);
  ASSERT_TRUE(r.converged) << r.reason;
  ASSERT_EQ(r.at.steps.size(), 2u);
  // symmetric: the state after the first step is the mirror image of the start
  const Eigen::VectorXd mid = r.at.steps[0].x_plus;
  Eigen::VectorXd mirrored = r.x;
  mirrored[0] = -mirrored[0];
  mirrored[3] = -mirrored[3];
  EXPECT_LT((mid - mirrored).cwiseAbs().maxCoeff(), 1e-8);
  const int z = map->structural_zero_count(r.at);
  EXPECT_EQ(z, 2);  // guard + hip lock
  const FloquetResult f = floquet_multipliers(r.at.jacobian, z);
  EXPECT_TRUE(f.stable);
  for (const Multiplier& m : f.multipliers) EXPECT_LT(m.abs(), 1.0);
  EXPECT_TRUE(f.trivial_split_ok);
  check_multipliers(*map, r.x);
}

TEST(Biped3d, StepMapOfTheSymmetricGaitSquaresToTheStrideMap) {
  Config c = data("controlled_spline.yaml");
  auto stride = make_return_map(c);
  const FixedPointResult s = solve(*stride);
  ASSERT_TRUE(s.converged);
  c.set_value("section.map", std::string("step"));
  auto step = make_return_map(c);
  const FixedPointResult h = find_fixed_point(*step, s.x);
  ASSERT_TRUE(h.converged) << h.reason;
  EXPECT_LT((h.x - s.x).cwiseAbs().maxCoeff(), 1e-8);
  // eigenvalues of the stride map are the squares of the step map's
  const FloquetResult fs = floquet_multipliers(s.at.jacobian, 2), fh = floquet_multipliers(h.at.jacobian, 2);
  std::vector<Multiplier> squared = fh.multipliers;
  for (Multiplier& m : squared) m.value *= m.value;
  EXPECT_LT(multiplier_distance(squared, fs.multipliers), 1e-7);
}

TEST(Biped3d, PassiveGaitOnSlopeExistsButIsUnstable) {
  auto map = make_return_map(data("passive_3d.yaml"));
  const StabilityAnalysis a = analyze_stability(*map);
  ASSERT_TRUE(a.converged) << a.explanation;
  EXPECT_EQ(a.verdict, "unstable");
  EXPECT_GT(a.exact.spectral_radius, 1.0);
  EXPECT_LT(a.exact_vs_finite, 1e-6);
}

TEST(FixedPoint, FailureIsLabelledNotThrown) {
  // a compass gait started far from any gait on a steep slope: the map falls; the solver says so
  Config c = compass(0.3);
  c.set_value("initial.qd", std::vector<double>{3.0, 2.0});
  auto map = make_return_map(c);
  const FixedPointResult r = find_fixed_point(*map, map->initial_state());
  EXPECT_FALSE(r.converged);
  EXPECT_FALSE(r.reason.empty());
}

TEST(Biped3d, PassiveUnstableGaitFoundByMultipleShooting) {
  auto map = make_return_map(data("passive_3d.yaml"));
  const FixedPointResult s = solve(*map, "single");
  const FixedPointResult m = solve(*map, "multiple");
  ASSERT_TRUE(s.converged) << s.reason;
  ASSERT_TRUE(m.converged) << m.reason;
  EXPECT_LT((s.x - m.x).cwiseAbs().maxCoeff(), 1e-8);
  const FloquetResult f = floquet_multipliers(m.at.jacobian, map->structural_zero_count(m.at));
  EXPECT_GT(f.spectral_radius, 1.0);
}

TEST(Falls, EachIsALabelledOutcome) {
  // no heel strike within the time limit
  Config c = data("compass_gait.yaml");
  c.set_value("falls.max_step_time", 0.2);
  EXPECT_EQ(make_return_map(c)->evaluate(make_return_map(c)->initial_state(), false).outcome,
            Outcome::kNoHeelStrike);
  // the hip falls below its limit: start the compass gait far too slowly
  Config d = data("compass_gait.yaml");
  d.set_value("initial.qd", std::vector<double>{0.1, 0.0});
  auto md = make_return_map(d);
  EXPECT_EQ(md->evaluate(md->initial_state(), false).outcome, Outcome::kHipTooLow);
  // roll beyond its limit: passive 3D
  Config e = data("passive_3d.yaml");
  e.set_value("falls.max_roll", 0.05);
  auto me = make_return_map(e);
  const MapEvaluation ev = me->evaluate(me->initial_state(), false);
  EXPECT_FALSE(ev.ok);
  EXPECT_EQ(ev.outcome, Outcome::kRollLimit);
  EXPECT_FALSE(ev.detail.empty());
}

TEST(FiniteDifferences, SameBitsOnOneAndTwoThreads) {
  // each perturbed evaluation is a pure function of its point: a copy of the map on another thread
  // gives the same bits, so the Jacobian does not depend on the thread count
  auto map = make_return_map(data("controlled_spline.yaml"));
  const Eigen::VectorXd x = map->initial_state();
  bool ok1 = false, ok2 = false;
  const Eigen::MatrixXd J1 = finite_difference_jacobian(*map, x, 1e-4, &ok1, 1);
  const Eigen::MatrixXd J2 = finite_difference_jacobian(*map, x, 1e-4, &ok2, 2);
  ASSERT_TRUE(ok1 && ok2);
  EXPECT_EQ((J1 - J2).cwiseAbs().maxCoeff(), 0.0);
  auto copy = map->clone();
  EXPECT_EQ((copy->evaluate(x, false).x_next - map->evaluate(x, false).x_next).cwiseAbs().maxCoeff(), 0.0);
}

TEST(Biped3d, SmallestMultiplierIsTheEnergyFeedbacksExponentialDecay) {
  // Eq. (14): with tau_ef the pitch energy error decays as exp(-zeta t), but only while the hip is
  // free (tau_ef acts at the hip; the lock overrides it). So the multiplier along the energy direction
  // is C exp(-zeta T_free), T_free = stride time minus the locked time: d ln|lambda_min| / d zeta =
  // -T_free (up to the slow change of C and T with zeta). Measured by central differences in zeta.
  auto at = [](double zeta, double* t_free) {
    Config c = data("controlled_spline.yaml");
    c.set_value("control.energy_feedback.zeta", zeta);
    auto map = make_return_map(c);
    const FixedPointResult r = find_fixed_point(*map, map->initial_state());
    EXPECT_TRUE(r.converged) << r.reason;
    *t_free = 0.0;
    for (const StepSummary& s : r.at.steps) *t_free += s.lock_time;  // free swing: [0, lock)
    const FloquetResult f = floquet_multipliers(r.at.jacobian, map->structural_zero_count(r.at));
    return f.multipliers.back().abs();
  };
  double t_lo = 0, t_hi = 0, t_mid = 0;
  const double lo = at(9.5, &t_lo), hi = at(10.5, &t_hi);
  at(10.0, &t_mid);
  const double slope = (std::log(hi) - std::log(lo)) / 1.0;
  EXPECT_NEAR(slope, -t_mid, 0.03 * t_mid) << "T_free = " << t_mid;
  std::printf("d ln lambda_min / d zeta = %.4f s, free-swing time per stride %.4f s\n", slope, t_mid);
}

TEST(Biped3d, ControlledGaitDoesNotDependOnTheEq17RegularisationAwayFromACrossing) {
  // the shipped controlled gait keeps mu qd2 + qd3 far from zero, where the regularisation is exactly
  // Eq. (17): the default eps and eps -> 0 give the same cycle, step times and multipliers
  auto at = [](double eps) {
    Config c = data("controlled_spline.yaml");
    if (eps > 0) c.set_value("control.energy_feedback.eps", eps);  // else the default
    auto map = make_return_map(c);
    FixedPointResult r = find_fixed_point(*map, map->initial_state());
    EXPECT_TRUE(r.converged) << r.reason;
    return std::make_pair(r, floquet_multipliers(r.at.jacobian, map->structural_zero_count(r.at)));
  };
  const auto [r0, f0] = at(1e-9);
  const auto [r1, f1] = at(0.0);
  EXPECT_LT((r0.x - r1.x).cwiseAbs().maxCoeff(), 1e-12);
  ASSERT_EQ(r0.at.steps.size(), r1.at.steps.size());
  for (size_t i = 0; i < r0.at.steps.size(); ++i)
    EXPECT_NEAR(r0.at.steps[i].duration, r1.at.steps[i].duration, 1e-12);
  ASSERT_EQ(f0.multipliers.size(), f1.multipliers.size());
  for (size_t i = 0; i < f0.multipliers.size(); ++i)
    EXPECT_LT(std::abs(f0.multipliers[i].value - f1.multipliers[i].value), 1e-12) << i;
}
