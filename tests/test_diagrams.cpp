// Orbit diagrams and stability maps: the brute-force picture agrees with the multipliers, and the
// parallel stability map is bit-identical whatever the thread count.
#include <gtest/gtest.h>

#include "stridemap/diagrams/diagrams.hpp"
#include "stridemap/fixedpoint/fixed_point.hpp"
#include "stridemap/floquet/floquet.hpp"
#include "stridemap/returnmap/return_map.hpp"

using namespace stridemap;

namespace {
Config compass() {
  return Config::from_file(std::string(STRIDEMAP_DATA_DIR) + "/compass_gait.yaml");
}

// 10 slopes across the first doublings, short transients
OrbitDiagramOptions short_compass_sweep() {
  OrbitDiagramOptions o;
  o.key = "ground.slope";
  o.from = 0.07;
  o.to = 0.088;
  o.n = 10;
  o.transient = 100;
  o.record = 16;
  return o;
}

// Most negative real multiplier + 1 at the period-1 gait on a slope (warm-started).
double pd_test_function(ReturnMap& map, double slope, Eigen::VectorXd& x) {
  map.set_parameter("ground.slope", slope);
  const FixedPointResult r = find_fixed_point(map, x);
  EXPECT_TRUE(r.converged) << slope;
  x = r.x;
  const FloquetResult f = floquet_multipliers(r.at.jacobian, map.structural_zero_count(r.at));
  double most_negative = 0.0;
  for (const Multiplier& m : f.multipliers)
    if (std::abs(m.value.imag()) < 1e-12) most_negative = std::min(most_negative, m.value.real());
  return most_negative + 1.0;
}
}  // namespace

TEST(OrbitDiagram, CompassGaitPeriodDoublingMatchesTheMultiplier) {
  // the first period doubling by bisection on the multiplier through -1
  auto map = make_return_map(compass());
  Eigen::VectorXd x = guess_by_iteration(*map, map->initial_state(), 20);
  double lo = 0.07, hi = 0.08;
  Eigen::VectorXd xlo = x;
  for (double s = 0.0523598775598; s < lo; s += 0.005) pd_test_function(*map, s, xlo);
  ASSERT_GT(pd_test_function(*map, lo, xlo), 0.0);
  Eigen::VectorXd xhi = xlo;
  ASSERT_LT(pd_test_function(*map, hi, xhi), 0.0);
  while (hi - lo > 1e-7) {
    const double mid = 0.5 * (lo + hi);
    Eigen::VectorXd xm = xlo;
    if (pd_test_function(*map, mid, xm) > 0.0) {
      lo = mid;
      xlo = xm;
    } else {
      hi = mid;
    }
  }
  const double pd = 0.5 * (lo + hi);
  // the orbit diagram: period 1 below, period 2 above
  OrbitDiagramOptions o;
  o.key = "ground.slope";
  o.from = 0.070;
  o.to = 0.084;
  o.n = 15;
  o.transient = 600;
  o.record = 32;
  o.distinct_tolerance = 1e-5;
  const auto cols = orbit_diagram(compass(), o);
  ASSERT_EQ(cols.size(), 15u);
  double first_p2 = -1.0;
  for (const auto& c : cols) {
    ASSERT_FALSE(c.fell) << c.parameter;
    if (c.period == 2 && first_p2 < 0) first_p2 = c.parameter;
    if (c.parameter < pd - 0.0015) EXPECT_EQ(c.period, 1) << c.parameter;
    if (c.parameter > pd + 0.0015) EXPECT_EQ(c.period, 2) << c.parameter;
  }
  EXPECT_NEAR(first_p2, pd, 0.0015);  // within 1.5 grid spacings (slow transients near the doubling)
}

TEST(OrbitDiagram, RejectsUnknownKey) {
  OrbitDiagramOptions o;
  o.key = "ground.slop";
  o.from = 0.05;
  o.to = 0.06;
  EXPECT_THROW(orbit_diagram(compass(), o), ConfigError);
}

TEST(StabilityMap, DeterministicWhateverTheThreadCount) {
  const GridAxis x = parse_grid_axis("--x", "ground.slope:0.03:0.09:4");
  const GridAxis y = parse_grid_axis("--y", "model.hip_mass:5:15:3");
  const auto one = stability_map(compass(), x, y, 1);
  const auto two = stability_map(compass(), x, y, 2);
  ASSERT_EQ(one.size(), 12u);
  ASSERT_EQ(two.size(), one.size());
  int stable = 0, other = 0;
  for (size_t i = 0; i < one.size(); ++i) {
    EXPECT_EQ(one[i].outcome, two[i].outcome);
    EXPECT_EQ(one[i].spectral_radius, two[i].spectral_radius);  // bit-identical
    EXPECT_EQ(one[i].period, two[i].period);
    (one[i].outcome == "stable" ? stable : other)++;
  }
  EXPECT_GT(stable, 0);  // shallow slopes walk stably
  EXPECT_GT(other, 0);   // steep slopes do not
  EXPECT_EQ(one[0].outcome, "stable");
}

TEST(StabilityMap, RejectsMalformedAxis) {
  EXPECT_THROW(parse_grid_axis("--x", "ground.slope:0.1:0.2"), ConfigError);
  EXPECT_THROW(parse_grid_axis("--x", "ground.slope:a:0.2:3"), ConfigError);
  EXPECT_THROW(parse_grid_axis("--x", "model.type:0:1:3"), ConfigError);
}

TEST(Resume, OrbitDiagramAndStabilityMapGoOnWhereTheyStopped) {
  OrbitDiagramOptions o = short_compass_sweep();
  const auto full = orbit_diagram(compass(), o);
  std::vector<OrbitDiagramColumn> part(full.begin(), full.begin() + 4);
  int called = 0;
  const auto resumed = orbit_diagram(compass(), o, {}, &part, [&](int, const OrbitDiagramColumn&) { ++called; });
  EXPECT_EQ(called, 6);
  ASSERT_EQ(resumed.size(), full.size());
  for (size_t i = 0; i < full.size(); ++i) {
    EXPECT_EQ(resumed[i].step_time, full[i].step_time);  // bit-identical
    EXPECT_EQ(resumed[i].period, full[i].period);
  }
  const GridAxis x = parse_grid_axis("--x", "ground.slope:0.03:0.09:3");
  const GridAxis y = parse_grid_axis("--y", "model.hip_mass:6:14:4");
  const auto grid = stability_map(compass(), x, y, 2);
  std::vector<StabilityCell> rows(grid.begin(), grid.begin() + 2 * 3);
  const auto again = stability_map(compass(), x, y, 1, {}, &rows);
  ASSERT_EQ(again.size(), grid.size());
  for (size_t i = 0; i < grid.size(); ++i) {
    EXPECT_EQ(again[i].outcome, grid[i].outcome);
    EXPECT_EQ(again[i].spectral_radius, grid[i].spectral_radius);
  }
}

// Chains (issue 18 part 4): the values cut into consecutive sweeps, each from the config's initial state,
// the same columns whatever the thread count; the first chain is the one sweep's start; a resumed run
// with chains finished, partly finished and not started equals the uninterrupted one.
TEST(OrbitDiagram, ChainsAreIndependentSweepsWhateverTheThreadCount) {
  OrbitDiagramOptions o = short_compass_sweep();
  const auto one_sweep = orbit_diagram(compass(), o);
  o.chains = 3;
  EXPECT_EQ(orbit_chain_range(10, 3, 0).first, 0);
  EXPECT_EQ(orbit_chain_range(10, 3, 0).last, 3);
  EXPECT_EQ(orbit_chain_range(10, 3, 2).last, 10);
  OrbitDiagramShare two_threads;
  two_threads.threads = 2;
  const auto one = orbit_diagram(compass(), o);
  const auto two = orbit_diagram(compass(), o, {}, nullptr, {}, two_threads);
  ASSERT_EQ(one.size(), 10u);
  ASSERT_EQ(two.size(), 10u);
  for (size_t i = 0; i < one.size(); ++i) {
    EXPECT_EQ(one[i].step_time, two[i].step_time) << i;  // bit-identical
    EXPECT_EQ(one[i].state, two[i].state) << i;
  }
  for (int i = 0; i < 3; ++i) EXPECT_EQ(one[size_t(i)].step_time, one_sweep[size_t(i)].step_time) << i;
  // the later chains follow the sweep's attractor (period 2 past the doubling at 0.0766, no fall; a
  // cold start from the config's state falls at 0.076..0.080)
  for (size_t i = 0; i < one.size(); ++i) {
    ASSERT_FALSE(one[i].fell) << one[i].parameter;
    if (one[i].parameter > 0.0775 && one[i].parameter < 0.085) EXPECT_EQ(one[i].period, 2) << one[i].parameter;
  }
  std::vector<OrbitDiagramColumn> part(10);
  for (int i : {0, 1, 2, 3}) part[size_t(i)] = one[size_t(i)];  // chain 0 done, chain 1 (3..5) partly
  part[5] = one[5];                                               // after a hole: computed again
  int called = 0;
  const auto resumed =
      orbit_diagram(compass(), o, {}, &part, [&](int, const OrbitDiagramColumn&) { ++called; }, two_threads);
  EXPECT_EQ(called, 2 + 4);  // 4, 5 of chain 1 and all of chain 2
  for (size_t i = 0; i < one.size(); ++i) EXPECT_EQ(resumed[i].step_time, one[i].step_time) << i;
  o.chains = 11;
  EXPECT_THROW(orbit_diagram(compass(), o), ConfigError);
}
