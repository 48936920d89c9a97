// The rimless wheel through the walker interface against its closed form (model/rimless_wheel.hpp,
// docs/conventions.md section 11): the fixed point, the multiplier and the slope below which it stops
// rolling, each from the tool (Newton on the derived return map, its exact Jacobian, walks) and from
// energy conservation plus the cos(2 alpha) impact, to integrator precision.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "stridemap/fixedpoint/fixed_point.hpp"
#include "stridemap/floquet/floquet.hpp"
#include "stridemap/returnmap/return_map.hpp"
#include "stridemap/scenario/scenario.hpp"

using namespace stridemap;

namespace {

Config wheel(int spokes, double slope) {
  Config c = Config::from_file(std::string(STRIDEMAP_DATA_DIR) + "/rimless_wheel.yaml");
  c.set_value("model.spokes", double(spokes));
  c.set_value("ground.slope", slope);
  return c;
}

// Closed form (g = 9.81, l = 1): post-impact rate w* and the multiplier of the step map.
double alpha(int spokes) { return M_PI / spokes; }
double rate(int spokes, double slope, double g = 9.81, double l = 1.0) {
  const double c = std::cos(2.0 * alpha(spokes));
  return std::sqrt(c * c * 4.0 * (g / l) * std::sin(alpha(spokes)) * std::sin(slope) / (1.0 - c * c));
}
// The gait rolls on while its hub clears the top of the arc: w*^2 / 2 >= (g/l) (1 - cos(slope - alpha)).
double rolling_margin(int spokes, double slope, double g = 9.81, double l = 1.0) {
  const double w = rate(spokes, slope, g, l);
  return 0.5 * w * w - (g / l) * (1.0 - std::cos(slope - alpha(spokes)));
}
double closed_form_critical_slope(int spokes) {
  double lo = 1e-6, hi = 0.5;
  for (int i = 0; i < 200; ++i) {
    const double m = 0.5 * (lo + hi);
    (rolling_margin(spokes, m) > 0.0 ? hi : lo) = m;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

TEST(RimlessWheel, FixedPointAndMultiplierAreTheClosedForms) {
  for (int spokes : {8, 10, 12})  // each rolls at both slopes (6 spokes need more than 0.17 rad)
    for (double slope : {0.1, 0.15}) {
      SCOPED_TRACE(std::to_string(spokes) + " spokes, slope " + std::to_string(slope));
      auto map = make_return_map(wheel(spokes, slope));
      ASSERT_EQ(map->dim(), 2);
      Eigen::VectorXd guess(2);
      guess << -alpha(spokes), 1.1 * rate(spokes, slope);  // 10% off in the rate
      const FixedPointResult fp = find_fixed_point(*map, guess);
      ASSERT_TRUE(fp.converged) << fp.reason;
      EXPECT_NEAR(fp.x[0], -alpha(spokes), 1e-9);
      EXPECT_NEAR(fp.x[1], rate(spokes, slope), 1e-8);
      // one structural zero (the image lies on the guard theta = -alpha), one multiplier cos^2(2 alpha)
      ASSERT_EQ(map->structural_zero_count(fp.at), 1);
      const FloquetResult fl = floquet_multipliers(fp.at.jacobian, 1);
      const double c = std::cos(2.0 * alpha(spokes));
      EXPECT_NEAR(fl.spectral_radius, c * c, 1e-8);
      // the step time from the tool, against the quadrature of the swing
      // t = int_{-alpha}^{alpha} dtheta / sqrt(w*^2 + 2 (g/l)(cos(-alpha + slope) - cos(theta + slope)))
      const double w = rate(spokes, slope);
      double t = 0.0;
      const int n = 20000;
      for (int k = 0; k < n; ++k) {  // midpoint rule in theta (the integrand is smooth, w* > 0 at the top)
        const double th = -alpha(spokes) + (k + 0.5) * 2.0 * alpha(spokes) / n;
        t += (2.0 * alpha(spokes) / n) /
             std::sqrt(w * w + 2.0 * 9.81 * (std::cos(slope - alpha(spokes)) - std::cos(th + slope)));
      }
      EXPECT_NEAR(fp.at.time, t, 1e-6);
      EXPECT_NEAR(fp.at.length, 2.0 * std::sin(alpha(spokes)), 1e-12);
    }
}

// Bisection on the slope with the tool alone: at each slope Newton from the closed-form guess, and the
// gait counts as rolling when the map converges there (below the critical slope the wheel, started on
// the would-be cycle, rolls back and falls). The boundary agrees with the closed form's.
TEST(RimlessWheel, StopsRollingBelowTheClosedFormSlope) {
  const int spokes = 8;
  const double expected = closed_form_critical_slope(spokes);
  EXPECT_NEAR(expected, 0.068229452452, 1e-9);
  auto rolls = [&](double slope) {
    Config c = wheel(spokes, slope);
    c.set_value("falls.max_step_time", 60.0);  // near the boundary the hub creeps over the top
    auto map = make_return_map(c);
    Eigen::VectorXd guess(2);
    guess << -alpha(spokes), rate(spokes, slope);
    const FixedPointResult fp = find_fixed_point(*map, guess);
    return fp.converged && map->evaluate(fp.x, false).ok;
  };
  double lo = 0.05, hi = 0.1;
  ASSERT_FALSE(rolls(lo));
  ASSERT_TRUE(rolls(hi));
  while (hi - lo > 1e-9) {
    const double m = 0.5 * (lo + hi);
    (rolls(m) ? hi : lo) = m;
  }
  RecordProperty("critical_slope_tool", std::to_string(0.5 * (lo + hi)));
  EXPECT_NEAR(0.5 * (lo + hi), expected, 1e-8);  // measured: 3e-10
}
