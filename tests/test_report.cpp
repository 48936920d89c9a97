// The report's computed figures: the accuracy estimate of analyze (a tenfold tolerance tightening)
// measured against a much tighter reference, and the walker's bodies drawn by `stridemap report`
// checked against the geometry they come from (rigid legs, the toe on the ground at heel strike, a
// stride as long as its steps).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "stridemap/report/gait_animation.hpp"
#include "stridemap/report/stability_report.hpp"

using namespace stridemap;

namespace {

Config data(const std::string& name) { return Config::from_file(std::string(STRIDEMAP_DATA_DIR) + "/" + name); }

StabilityAnalysis analyze_at(const std::string& config, double tol, bool accuracy) {
  Config c = data(config);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%g", tol);
  c.set(std::string("integrator.rtol=") + buf);
  c.set(std::string("integrator.atol=") + buf);
  auto map = make_return_map(c);
  AnalyzeOptions o;
  o.accuracy = accuracy;
  o.finite_differences = false;
  o.fixed_point.tolerance = std::max(1e-8, 100.0 * tol);  // above the map's noise at a loose tolerance
  return analyze_stability(*map, o);
}

Eigen::Vector3d at(const nlohmann::json& points, size_t i) {
  return {points[i][0].get<double>(), points[i][1].get<double>(), points[i][2].get<double>()};
}

}  // namespace

// The estimate is the change under a tenfold tightening: at a loose tolerance it does not understate
// the true error (the distance to a fixed point at 1e-12); it may overstate it (the integration error
// is not monotone in the tolerance: the controlled gait's error at 1e-6 is 4e-9, its change 2e-7), but
// stays of the order of the tolerance, and it shrinks as the tolerance tightens.
TEST(AccuracyEstimate, TracksTheTrueErrorAndShrinksWithTheTolerance) {
  for (const std::string cfg : {"compass_gait.yaml", "controlled_spline.yaml"}) {
    const StabilityAnalysis ref = analyze_at(cfg, 1e-12, false);
    const StabilityAnalysis loose = analyze_at(cfg, 1e-6, true), tight = analyze_at(cfg, 1e-9, true);
    ASSERT_TRUE(ref.converged && loose.converged && tight.converged) << cfg;
    ASSERT_TRUE(loose.accuracy.computed && tight.accuracy.computed) << cfg << loose.accuracy.note << tight.accuracy.note;
    const double est = loose.accuracy.fixed_point_change.maxCoeff();
    const double err = (loose.fixed_point.x - ref.fixed_point.x).cwiseAbs().maxCoeff();
    EXPECT_GT(est, err / 30.0) << cfg;  // not an understatement of the error
    EXPECT_LT(est, 1e3 * 1e-6) << cfg;
    EXPECT_LT(tight.accuracy.fixed_point_change.maxCoeff(), est / 10.0) << cfg;
    double mult_err = 0.0;
    for (size_t k = 0; k < ref.exact.multipliers.size(); ++k)
      mult_err = std::max(mult_err, std::abs(loose.exact.multipliers[k].value - ref.exact.multipliers[k].value));
    double mult_est = 0.0;
    for (double d : loose.accuracy.multiplier_change) mult_est = std::max(mult_est, d);
    EXPECT_GT(mult_est, mult_err / 30.0) << cfg;
    EXPECT_LT(mult_est, 1e3 * 1e-6) << cfg;
  }
}

TEST(GaitAnimation, RigidLegsToeOnTheGroundAtHeelStrikeStrideOfTwoSteps) {
  for (const std::string cfg : {"controlled_spline.yaml", "compass_gait.yaml", "simplest_walker.yaml"}) {
    auto map = make_return_map(data(cfg));
    const StabilityAnalysis a = analyze_stability(*map);
    ASSERT_TRUE(a.converged) << cfg;
    const nlohmann::json g = gait_animation(*map, a.fixed_point.x);
    ASSERT_TRUE(g["ok"].get<bool>()) << cfg;
    const auto& b = g["bodies"];
    const size_t n = g["t"].size();
    const double leg = cfg == "compass_gait.yaml" ? map->config().number("model.a") + map->config().number("model.b")
                       : cfg == "simplest_walker.yaml" ? 1.0 : map->config().number("model.l1");
    int strikes = 0;
    for (size_t i = 0; i < n; ++i) {
      EXPECT_NEAR((at(b["hip"], i) - at(b["stance_foot"], i)).norm(), leg, 1e-12) << cfg << " sample " << i;
      EXPECT_NEAR((at(b["toe"], i) - at(b["swing_hip"], i)).norm(), leg, 1e-12) << cfg << " sample " << i;
      EXPECT_NEAR(at(b["stance_foot"], i)[2], 0.0, 1e-15);
      // the last sample of a step is its heel strike: the swing toe touches the ground where the next
      // step's stance foot is
      if (i + 1 < n && g["step"][i] != g["step"][i + 1]) {
        ++strikes;
        EXPECT_NEAR(at(b["toe"], i)[2], 0.0, 1e-9) << cfg;
        EXPECT_LT((at(b["toe"], i) - at(b["stance_foot"], i + 1)).norm(), 1e-12) << cfg;
      }
    }
    EXPECT_EQ(strikes, 1) << cfg;  // two steps: one heel strike inside the stride
    EXPECT_NEAR(at(b["toe"], n - 1)[2], 0.0, 1e-9) << cfg;
    // a symmetric gait: the stride is two step lengths forward and no drift sideways (to the integration
    // error: the sampled walk stops at every sample time, the map's evaluation does not)
    const double step = a.gait["step_length_mean"].get<double>();
    EXPECT_NEAR(g["stride"][0].get<double>(), 2.0 * step, 2e-8) << cfg;
    EXPECT_NEAR(g["stride"][1].get<double>(), 0.0, 1e-9) << cfg;
  }
}
