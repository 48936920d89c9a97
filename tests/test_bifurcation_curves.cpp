// Bifurcation curves over a stability map: on the compass gait over (ground.slope, model.hip_mass) the
// period-doubling curve exists, its point at hip_mass = 10 is the doubling the continuation module finds
// directly, each row's point lies between the grid's last stable and first unstable cell, and the curves
// are bit-identical for 1 and 2 threads; the linking step on synthetic rows.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "stridemap/continuation/continuation.hpp"
#include "stridemap/continuation/parametric_map.hpp"
#include "stridemap/diagrams/bifurcation_curves.hpp"
#include "stridemap/fixedpoint/fixed_point.hpp"
#include "stridemap/returnmap/return_map.hpp"

using namespace stridemap;

namespace {
Config compass() { return Config::from_file(std::string(STRIDEMAP_DATA_DIR) + "/compass_gait.yaml"); }

struct CompassMap {
  GridAxis x = parse_grid_axis("--x", "ground.slope:0.06:0.09:7");
  GridAxis y = parse_grid_axis("--y", "model.hip_mass:8:12:3");
  std::vector<StabilityCell> cells = stability_map(compass(), x, y, 2);
};

const CompassMap& compass_map() {
  static const CompassMap m;
  return m;
}

const BifurcationCurves& compass_curves(int threads) {
  static const BifurcationCurves one = bifurcation_curves(compass(), compass_map().x, compass_map().y, compass_map().cells, 1);
  static const BifurcationCurves two = bifurcation_curves(compass(), compass_map().x, compass_map().y, compass_map().cells, 2);
  return threads == 1 ? one : two;
}

const BifurcationCurve* first_of_type(const BifurcationCurves& c, BifurcationType t) {
  for (const BifurcationCurve& k : c.curves)
    if (k.type == t) return &k;
  return nullptr;
}

// The first period doubling at hip_mass = 10 by the continuation module directly, from the 3 degree gait
double direct_period_doubling_slope() {
  std::unique_ptr<ReturnMap> map = make_return_map(compass());  // hip_mass 10 in the file
  const FixedPointResult r = find_fixed_point(*map, map->initial_state());
  EXPECT_TRUE(r.converged) << r.reason;
  ReturnMapFamily family(*map, "ground.slope");
  ContinuationOptions o;
  o.target = 0.09;
  o.parameter_scale = 0.09 - map->parameter("ground.slope");
  const Branch br = isol_to_branch(family, r.x, map->parameter("ground.slope"), o);
  for (const Bifurcation& f : br.bifurcations)
    if (f.type == BifurcationType::kPeriodDoubling) return f.p;
  ADD_FAILURE() << branch_summary(br);
  return NAN;
}

BifurcationCurvePoint pt(BifurcationType t, double x, int row) {
  BifurcationCurvePoint p;
  p.type = t;
  p.x = x;
  p.y = row;
  p.row = row;
  return p;
}
}  // namespace

TEST(BifurcationCurves, CompassPeriodDoublingCurveMatchesDirectContinuation) {
  const CompassMap& m = compass_map();
  const BifurcationCurves& c = compass_curves(2);
  ASSERT_EQ(c.rows.size(), 3u);
  const BifurcationCurve* pd = first_of_type(c, BifurcationType::kPeriodDoubling);
  ASSERT_NE(pd, nullptr) << bifurcation_curves_summary(c);
  ASSERT_EQ(pd->points.size(), 3u) << bifurcation_curves_summary(c);  // one point per row, rows linked
  for (int j = 0; j < 3; ++j) {
    const BifurcationCurvePoint& q = pd->points[j];
    EXPECT_EQ(q.row, j);
    EXPECT_EQ(q.y, m.y.value(j));
    EXPECT_TRUE(q.located);
    EXPECT_NEAR(q.critical.value.real(), -1.0, 1e-7);
    EXPECT_NEAR(q.critical.value.imag(), 0.0, 1e-12);
    // one branch per row covers every cell: they are all on the period-1 gait
    ASSERT_EQ(c.rows[j].branches.size(), 1u);
    EXPECT_EQ(c.rows[j].branches[0].end_down, "reached_target");
    EXPECT_EQ(c.rows[j].branches[0].end_up, "reached_target");
    // between the grid's last stable and first unstable cell of the row
    int last_stable = -1, first_unstable = -1;
    for (int i = 0; i < m.x.n; ++i) {
      const std::string& o = m.cells[size_t(j) * m.x.n + i].outcome;
      if (o == "stable") last_stable = i;
      if (o == "unstable" && first_unstable < 0) first_unstable = i;
    }
    ASSERT_GE(last_stable, 0);
    ASSERT_EQ(first_unstable, last_stable + 1) << "row " << j;
    EXPECT_GT(q.x, m.x.value(last_stable)) << "row " << j;
    EXPECT_LT(q.x, m.x.value(first_unstable)) << "row " << j;
  }
  // heavier hips double on shallower slopes
  EXPECT_GT(pd->points[0].x, pd->points[1].x);
  EXPECT_GT(pd->points[1].x, pd->points[2].x);
  // at hip_mass = 10: the doubling the continuation module finds directly
  const BifurcationCurvePoint& mid = pd->points[1];
  ASSERT_EQ(mid.y, 10.0);
  const double direct = direct_period_doubling_slope();
  EXPECT_NEAR(mid.x, direct, 1e-8);
  EXPECT_NEAR(mid.x, 0.0766356316, 1e-8);
  // no other bifurcation in this window
  EXPECT_EQ(c.curves.size(), 1u) << bifurcation_curves_summary(c);
  std::printf("compass period-doubling curve: slope %.12f / %.12f / %.12f at hip_mass 8 / 10 / 12; direct %.12f\n",
              pd->points[0].x, mid.x, pd->points[2].x, direct);
}

TEST(BifurcationCurves, BitIdenticalForOneAndTwoThreads) {
  const BifurcationCurves &a = compass_curves(1), &b = compass_curves(2);
  ASSERT_EQ(a.curves.size(), b.curves.size());
  for (size_t k = 0; k < a.curves.size(); ++k) {
    ASSERT_EQ(a.curves[k].points.size(), b.curves[k].points.size());
    EXPECT_EQ(a.curves[k].type, b.curves[k].type);
    for (size_t i = 0; i < a.curves[k].points.size(); ++i) {
      const BifurcationCurvePoint &p = a.curves[k].points[i], &q = b.curves[k].points[i];
      EXPECT_EQ(p.x, q.x);
      EXPECT_EQ(p.y, q.y);
      EXPECT_EQ(p.fixed_point, q.fixed_point);
      ASSERT_EQ(p.floquet.multipliers.size(), q.floquet.multipliers.size());
      for (size_t z = 0; z < p.floquet.multipliers.size(); ++z)
        EXPECT_EQ(p.floquet.multipliers[z].value, q.floquet.multipliers[z].value);
    }
  }
  EXPECT_EQ(bifurcation_curves_to_json(a).dump(), bifurcation_curves_to_json(b).dump());
  EXPECT_EQ(bifurcation_curves_csv(a), bifurcation_curves_csv(b));
  // the CSV: header and one line per curve point
  const std::string csv = bifurcation_curves_csv(a);
  EXPECT_EQ(csv.rfind("curve,type,ground.slope,model.hip_mass,", 0), 0u) << csv;
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 4);
}

TEST(BifurcationCurves, LinksNearestPointOfTheSameTypeOnConsecutiveRows) {
  using T = BifurcationType;
  std::vector<BifurcationCurveRow> rows(5);
  for (int j = 0; j < 5; ++j) rows[j].row = j;
  // row 0: two period doublings and a fold; row 1: the doublings moved (crossing order kept by distance),
  // the fold gone; row 2: only one doubling (the other curve ends); row 3: nothing (all end);
  // row 4: a new doubling
  rows[0].points = {pt(T::kPeriodDoubling, 0.10, 0), pt(T::kFold, 0.20, 0), pt(T::kPeriodDoubling, 0.50, 0)};
  rows[1].points = {pt(T::kPeriodDoubling, 0.12, 1), pt(T::kNeimarkSacker, 0.3, 1), pt(T::kPeriodDoubling, 0.45, 1)};
  rows[2].points = {pt(T::kPeriodDoubling, 0.40, 2)};
  rows[4].points = {pt(T::kPeriodDoubling, 0.40, 4)};
  const std::vector<BifurcationCurve> c = link_bifurcation_points(rows, std::numeric_limits<double>::infinity());
  ASSERT_EQ(c.size(), 5u);
  EXPECT_EQ(c[0].type, T::kPeriodDoubling);  // 0.10 -> 0.12
  ASSERT_EQ(c[0].points.size(), 2u);
  EXPECT_EQ(c[0].points[1].x, 0.12);
  EXPECT_EQ(c[1].type, T::kFold);
  EXPECT_EQ(c[1].points.size(), 1u);
  EXPECT_EQ(c[2].type, T::kPeriodDoubling);  // 0.50 -> 0.45 -> 0.40
  ASSERT_EQ(c[2].points.size(), 3u);
  EXPECT_EQ(c[2].points[2].x, 0.40);
  EXPECT_EQ(c[3].type, T::kNeimarkSacker);
  EXPECT_EQ(c[4].points.front().row, 4);  // not linked across the empty row
  for (int k = 0; k < 5; ++k) EXPECT_EQ(c[k].id, k);
  // a link distance splits curves that jump
  const auto strict = link_bifurcation_points(rows, 0.03);
  int pd_curves = 0;
  for (const BifurcationCurve& k : strict) pd_curves += k.type == T::kPeriodDoubling;
  EXPECT_EQ(pd_curves, 5);  // 0.10-0.12, then 0.50, 0.45, 0.40 (row 2), 0.40 (row 4) alone: 0.05 apart
}

TEST(BifurcationCurves, RejectsInputThatCannotBeTraced) {
  const CompassMap& m = compass_map();
  std::vector<StabilityCell> fewer(m.cells.begin(), m.cells.end() - 1);
  EXPECT_THROW(bifurcation_curves(compass(), m.x, m.y, fewer, 1), ConfigError);
  const GridAxis point = parse_grid_axis("--x", "ground.slope:0.06:0.06:1");
  std::vector<StabilityCell> three(3);
  EXPECT_THROW(bifurcation_curves(compass(), point, m.y, three, 1), ConfigError);
}

// Two processes (issue 18 part 4), played here in one: each traces every other row, the rows cross
// over as JSON text (bifurcation_row_to_json, as the ranks' allgather sends them), and the curves of
// the process that continues them equal the single process's, bit for bit (their JSON is equal).
TEST(BifurcationCurves, RowsSharedByTwoProcessesGiveTheSameCurves) {
  const CompassMap& m = compass_map();
  std::vector<BifurcationCurveRow> of_rank1;
  BifurcationRowShare r1;
  r1.rank = 1;
  r1.ranks = 2;
  r1.curves = false;
  r1.merge = [&](std::vector<BifurcationCurveRow>& rows) { of_rank1 = rows; };
  const BifurcationCurves alone1 = bifurcation_curves(compass(), m.x, m.y, m.cells, 1, {}, {}, r1);
  EXPECT_TRUE(alone1.curves.empty());
  int traced_by_1 = 0;
  for (const BifurcationCurveRow& r : of_rank1) traced_by_1 += r.row >= 0 ? 1 : 0;
  EXPECT_EQ(traced_by_1, 1);  // of the 3 rows, row 1
  BifurcationRowShare r0;
  r0.ranks = 2;
  r0.merge = [&](std::vector<BifurcationCurveRow>& rows) {
    for (size_t j = 0; j < rows.size(); ++j)
      if (rows[j].row < 0) {
        ASSERT_GE(of_rank1[j].row, 0) << j;
        rows[j] = bifurcation_row_from_json(nlohmann::json::parse(bifurcation_row_to_json(of_rank1[j]).dump()));
      }
  };
  const BifurcationCurves shared = bifurcation_curves(compass(), m.x, m.y, m.cells, 2, {}, {}, r0);
  const BifurcationCurves& alone = compass_curves(1);
  ASSERT_FALSE(alone.curves.empty());
  EXPECT_EQ(bifurcation_curves_to_json(shared).dump(), bifurcation_curves_to_json(alone).dump());
  for (size_t j = 0; j < alone.rows.size(); ++j)  // the exchange loses nothing, non-finite numbers included
    EXPECT_EQ(bifurcation_row_to_json(shared.rows[j]).dump(), bifurcation_row_to_json(alone.rows[j]).dump()) << j;
  BifurcationCurveRow odd;
  odd.row = 4;
  odd.y = std::numeric_limits<double>::quiet_NaN();
  odd.points.push_back({});
  odd.points[0].accuracy = -std::numeric_limits<double>::infinity();
  const BifurcationCurveRow back = bifurcation_row_from_json(nlohmann::json::parse(bifurcation_row_to_json(odd).dump()));
  EXPECT_TRUE(std::isnan(back.y));
  EXPECT_EQ(back.points.at(0).accuracy, -std::numeric_limits<double>::infinity());
}
