// Multiple shooting with a node per mode and per time slice: the segment derivatives (state and start
// time, through hip lock and heel strike) against central differences, their composition against the
// whole step's Jacobian (sensitivities + saltation), and fixed points of stable and unstable cycles
// found by every segmentation, equal to single shooting's.
#include <gtest/gtest.h>

#include "stridemap/config/config.hpp"
#include "stridemap/fixedpoint/fixed_point.hpp"
#include "stridemap/floquet/floquet.hpp"
#include "stridemap/returnmap/return_map.hpp"

using namespace stridemap;

namespace {

Config data(const std::string& name) { return Config::from_file(std::string(STRIDEMAP_DATA_DIR) + "/" + name); }

Config simplest_short() {
  Config c = Config::from_yaml_text("model: {type: simplest_walker}");
  c.set_value("ground.slope", 0.009);
  c.set_value("initial.q", std::vector<double>{0.1939, 0.3878});
  c.set_value("initial.qd", std::vector<double>{-0.2039, -0.01514});
  return c;
}

// Central differences of a segment's end state and end time in the start state and start time,
// Richardson-extrapolated from h = 2e-4 and 1e-4 at integrator tolerance 1e-13 (truncation O(h^4);
// the integrator's noise over h is the larger error: at 1e-12 it reaches 2e-6 for the roll rate), against the exact derivatives.
void check_segment_derivatives(ReturnMap& map, const ShootingSegment& seg, const Eigen::VectorXd& x0, double t0) {
  const SegmentEvaluation ex = map.evaluate_shooting_segment(seg, x0, t0, true);
  ASSERT_TRUE(ex.ok) << ex.detail;
  const IntegratorOptions keep = map.integrator();
  IntegratorOptions tight = keep;
  tight.rtol = tight.atol = 1e-13;
  map.set_integrator(tight);
  const int n = map.dim();
  auto central = [&](int i, double h, Eigen::VectorXd& dx, double& dt) {
    Eigen::VectorXd xp = x0, xm = x0;
    double tp = t0, tm = t0;
    if (i < n) {
      xp[i] += h;
      xm[i] -= h;
    } else {  // i = n: the start time
      tp += h;
      tm -= h;
    }
    const SegmentEvaluation a = map.evaluate_shooting_segment(seg, xp, tp, false);
    const SegmentEvaluation b = map.evaluate_shooting_segment(seg, xm, tm, false);
    ASSERT_TRUE(a.ok && b.ok);
    dx = (a.x_end - b.x_end) / (2 * h);
    dt = (a.t_end - b.t_end) / (2 * h);
  };
  double worst = 0.0;
  for (int i = 0; i <= n; ++i) {
    Eigen::VectorXd d1, d2;
    double t1 = 0, t2 = 0;
    central(i, 2e-4, d1, t1);
    central(i, 1e-4, d2, t2);
    const Eigen::VectorXd dx = (4 * d2 - d1) / 3;
    const double dt = (4 * t2 - t1) / 3;
    const Eigen::VectorXd dx_exact = i < n ? Eigen::VectorXd(ex.dx_dx0.col(i)) : ex.dx_dt0;
    const double dt_exact = i < n ? ex.dt_dx0[i] : ex.dt_dt0;
    worst = std::max(worst, (dx - dx_exact).cwiseAbs().maxCoeff());
    worst = std::max(worst, std::abs(dt - dt_exact));
  }
  map.set_integrator(keep);
  EXPECT_LT(worst, 1e-6) << "segment end " << int(seg.end);
  std::printf("segment ending %d at t0 = %.4f: exact vs differences %.2e\n", int(seg.end), t0, worst);
}

}  // namespace

TEST(MultipleShooting, ControlledGaitHasTwoModesPerStep) {
  auto map = make_return_map(data("controlled_spline.yaml"));
  const ShootingPlan plan = map->shooting_plan(map->initial_state(), "mode", 1);
  ASSERT_TRUE(plan.ok) << plan.detail;
  ASSERT_EQ(plan.segments.size(), 4u);  // stride map: 2 steps x (free swing, locked hip)
  EXPECT_EQ(plan.segments[0].end, SegmentEnd::kHipLock);
  EXPECT_EQ(plan.segments[1].end, SegmentEnd::kHeelStrike);
  EXPECT_TRUE(plan.segments[0].starts_step);
  EXPECT_FALSE(plan.segments[1].starts_step);
  EXPECT_TRUE(plan.segments[1].locked);
  EXPECT_GT(plan.times[1], 0.0);
  EXPECT_EQ(plan.states[1][5], 0.0);  // the node after the lock has qd3 = 0
}

TEST(MultipleShooting, SegmentDerivativesMatchCentralDifferences) {
  // the controlled gait: time-dependent roll controller, hip lock, heel strike; three slices per mode
  // so that every kind of segment appears (fixed duration, ending at the lock, ending at impact)
  auto map = make_return_map(data("controlled_spline.yaml"));
  const ShootingPlan plan = map->shooting_plan(map->initial_state(), "mode", 3);
  ASSERT_TRUE(plan.ok) << plan.detail;
  ASSERT_EQ(plan.segments.size(), 12u);
  for (int j : {0, 1, 2, 3, 5}) check_segment_derivatives(*map, plan.segments[j], plan.states[j], plan.times[j]);
}

TEST(MultipleShooting, SegmentsComposeToTheStepJacobian) {
  // chain rule through the hip-lock node, with its time: d x+/d x0 = A_x + a_t b^T, where (A_x, a_t)
  // are the locked segment's state and start-time derivatives and b^T the lock time's gradient. It
  // must equal the whole step's Jacobian, which uses the saltation matrix at the lock instead.
  Config c = data("controlled_spline.yaml");
  c.set_value("section.map", std::string("step"));
  auto map = make_return_map(c);
  const Eigen::VectorXd x0 = map->initial_state();
  const ShootingPlan plan = map->shooting_plan(x0, "mode", 1);
  ASSERT_TRUE(plan.ok);
  ASSERT_EQ(plan.segments.size(), 2u);
  const SegmentEvaluation s0 = map->evaluate_shooting_segment(plan.segments[0], x0, 0.0, true);
  ASSERT_TRUE(s0.ok);
  const SegmentEvaluation s1 = map->evaluate_shooting_segment(plan.segments[1], s0.x_end, s0.t_end, true);
  ASSERT_TRUE(s1.ok);
  const Eigen::MatrixXd composed = s1.dx_dx0 * s0.dx_dx0 + s1.dx_dt0 * s0.dt_dx0;
  const MapEvaluation whole = map->evaluate(x0, true);
  ASSERT_TRUE(whole.ok);
  EXPECT_LT((s1.x_end - whole.x_next).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_LT((composed - whole.jacobian).cwiseAbs().maxCoeff(), 1e-6 * (1.0 + whole.jacobian.cwiseAbs().maxCoeff()));
}

TEST(MultipleShooting, EverySegmentationFindsTheSameCycles) {
  struct Case {
    std::string name;
    Config config;
  };
  std::vector<Case> cases = {{"controlled", data("controlled_spline.yaml")},
                             {"passive_3d (unstable)", data("passive_3d.yaml")},
                             {"simplest walker short gait (unstable)", simplest_short()}};
  for (Case& k : cases) {
    auto map = make_return_map(k.config);
    FixedPointOptions single;
    const FixedPointResult s = find_fixed_point(*map, map->initial_state(), single);
    ASSERT_TRUE(s.converged) << k.name << ": " << s.reason;
    for (auto [per, slices] : std::vector<std::pair<std::string, int>>{{"step", 1}, {"mode", 1}, {"mode", 3}}) {
      FixedPointOptions o;
      o.method = "multiple";
      o.segments = per;
      o.slices = slices;
      const FixedPointResult m = find_fixed_point(*map, map->initial_state(), o);
      ASSERT_TRUE(m.converged) << k.name << " per " << per << " x" << slices << ": " << m.reason;
      EXPECT_EQ(m.segmentation, per) << k.name;
      EXPECT_LT((m.x - s.x).cwiseAbs().maxCoeff(), 1e-8) << k.name << " per " << per << " x" << slices;
      const FloquetResult fs = floquet_multipliers(s.at.jacobian, map->structural_zero_count(s.at));
      const FloquetResult fm = floquet_multipliers(m.at.jacobian, map->structural_zero_count(m.at));
      EXPECT_LT(multiplier_distance(fs.multipliers, fm.multipliers), 1e-7) << k.name;
    }
  }
}

TEST(MultipleShooting, PassiveModelHasSeveralUnstableGaits) {
  // Started 5% off in the roll rate, the solvers land on other period-1 gaits of the passive 3D
  // walker, every one unstable: the passive model's gaits are not one isolated cycle. Each solution
  // is checked as a fixed point of the whole map (finish() evaluates it), the time-sliced one too.
  auto map = make_return_map(data("passive_3d.yaml"));
  FixedPointOptions single;
  const FixedPointResult ref = find_fixed_point(*map, map->initial_state(), single);
  ASSERT_TRUE(ref.converged);
  Eigen::VectorXd guess = ref.x;
  guess[3] *= 1.05;
  for (int slices : {1, 4}) {
    FixedPointOptions o;
    o.method = "multiple";
    o.slices = slices;
    const FixedPointResult m = find_fixed_point(*map, guess, o);
    ASSERT_TRUE(m.converged) << m.reason;
    EXPECT_LT((m.at.x_next - m.x).cwiseAbs().maxCoeff(), 1e-8);
    EXPECT_GT(floquet_multipliers(m.at.jacobian, map->structural_zero_count(m.at)).spectral_radius, 1.0);
    // symmetric: the state after the first step is the mirror image of the start
    EXPECT_LT(std::abs(m.at.steps[0].x_plus[0] + m.x[0]) + std::abs(m.at.steps[0].x_plus[3] + m.x[3]), 1e-8);
  }
}
