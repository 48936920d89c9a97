// The report's computed figures: the accuracy estimate of analyze (a tenfold tolerance tightening)
// measured against a much tighter reference, and the walker's bodies drawn by `stridemap report`
// checked against the geometry they come from (rigid legs, the toe on the ground at heel strike, a
// stride as long as its steps; the described walkers' drawings: the rimless wheel's spokes, the kneed
// walker's segments), and the torque channels named by the controller's terms.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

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

// gait_animation of the map's limit cycle ({"ok": false} when analyze finds none).
nlohmann::json animation_of_cycle(ReturnMap& map) {
  const StabilityAnalysis a = analyze_stability(map);
  if (!a.converged) return {{"ok", false}};
  return gait_animation(map, a.fixed_point.x);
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

// The planar walkers drawn from their descriptions' drawing(): the rimless wheel as all N spokes of
// length l from the hub, 2 pi / N apart, the stance spoke on the stance foot and the next one at the
// swing contact, which touches down at heel strike where the next stance foot is; the kneed walker's
// stance leg, thigh and shank at their lengths, the shank ending at the swing foot.
TEST(GaitAnimation, DescribedWalkersDrawnAsTheirDescriptionsDefineThem) {
  for (const std::string cfg : {"rimless_wheel.yaml", "kneed_walker.yaml"}) {
    auto map = make_return_map(data(cfg));
    const nlohmann::json g = animation_of_cycle(*map);
    ASSERT_TRUE(g["ok"].get<bool>()) << cfg;
    const auto& d = g["drawing"];
    const auto& b = g["bodies"];
    const bool wheel = cfg == "rimless_wheel.yaml";
    const Config& c = map->config();
    const int spokes = wheel ? int(c.integer("model.spokes")) : 0;
    const double l = wheel ? c.number("model.spoke_length") : 0.0;
    const double shank = wheel ? 0 : c.number("model.shank_a") + c.number("model.shank_b");
    const double thigh = wheel ? 0 : c.number("model.thigh_a") + c.number("model.thigh_b");
    std::vector<std::string> parts = d["limb_parts"];
    if (wheel) {
      ASSERT_EQ(int(parts.size()), spokes);
      EXPECT_EQ(std::count(parts.begin(), parts.end(), "idle"), spokes - 2);
    } else {
      EXPECT_EQ(parts, (std::vector<std::string>{"stance", "swing", "swing"}));
    }
    int strikes = 0;
    const size_t n = g["t"].size();
    for (size_t i = 0; i < n; ++i) {
      const auto& limbs = d["limbs"][i];
      auto end = [&](size_t k, int e) {
        return Eigen::Vector3d(limbs[k][3 * e].get<double>(), limbs[k][3 * e + 1].get<double>(),
                               limbs[k][3 * e + 2].get<double>());
      };
      const Eigen::Vector3d foot = at(b["stance_foot"], i), toe = at(b["toe"], i), hub = at(d["joints"][i], 0);
      if (wheel) {
        for (int k = 0; k < spokes; ++k) {
          EXPECT_LT((end(k, 0) - hub).norm(), 1e-12) << "spoke " << k;
          EXPECT_NEAR((end(k, 1) - end(k, 0)).norm(), l, 1e-12) << "spoke " << k;
          if (k > 0)  // neighbours' tips a chord 2 l sin(pi / N) apart
            EXPECT_NEAR((end(k, 1) - end(k - 1, 1)).norm(), 2.0 * l * std::sin(M_PI / spokes), 1e-12);
        }
        EXPECT_LT((end(0, 1) - foot).norm(), 1e-12);
        EXPECT_LT((end(1, 1) - toe).norm(), 1e-12);
      } else {
        EXPECT_LT((end(0, 0) - foot).norm(), 1e-12);
        EXPECT_NEAR((end(0, 1) - end(0, 0)).norm(), shank + thigh, 1e-12);
        EXPECT_NEAR((end(1, 1) - end(1, 0)).norm(), thigh, 1e-12);
        EXPECT_NEAR((end(2, 1) - end(2, 0)).norm(), shank, 1e-12);
        EXPECT_LT((end(2, 1) - toe).norm(), 1e-12);
        EXPECT_LT((end(1, 1) - at(d["joints"][i], 1)).norm(), 1e-12);  // the knee joint
      }
      if (i + 1 < n && g["step"][i] != g["step"][i + 1]) {
        ++strikes;
        EXPECT_NEAR(toe[2], 0.0, 1e-9) << cfg;
        EXPECT_LT((toe - at(b["stance_foot"], i + 1)).norm(), 1e-12) << cfg;
      }
    }
    EXPECT_GE(strikes, 1) << cfg;  // the support changes over the drawn stride
  }
}

// The torque channels the page plots are named by the controller's terms, and they are all of it:
// their sum is the recorded total at every sample.
TEST(GaitAnimation, TorqueChannelsNamedByTheirTermsSumToTheTotal) {
  for (const std::string cfg : {"controlled_pd.yaml", "controlled_spline.yaml"}) {
    auto map = make_return_map(data(cfg));
    const nlohmann::json g = animation_of_cycle(*map);
    ASSERT_TRUE(g["ok"].get<bool>()) << cfg;
    std::map<std::string, std::vector<std::string>> terms;
    for (const auto& t : g["torques"]) terms[t["column"]] = t["terms"].get<std::vector<std::string>>();
    EXPECT_EQ(terms["tau_dcp"], std::vector<std::string>{"decoupling"}) << cfg;
    if (cfg == "controlled_pd.yaml") {
      EXPECT_EQ(terms["tau_user"], std::vector<std::string>{"pd"});
      EXPECT_EQ(terms.count("tau_roll"), 0u);
    } else {
      EXPECT_EQ(terms["tau_roll"], std::vector<std::string>{"spline_roll"});
      EXPECT_EQ(terms.count("tau_user"), 0u);
    }
    const std::vector<std::string> cols = g["columns"];
    auto col = [&](const std::string& name) { return int(std::find(cols.begin(), cols.end(), name) - cols.begin()); };
    double worst = 0.0;
    for (const auto& r : g["rows"])
      for (int j = 1; j <= 3; ++j) {
        double sum = 0.0;
        for (const auto& [c, _] : terms) sum += r[col(c + std::to_string(j))].get<double>();
        const double total = r[col("tau" + std::to_string(j))].get<double>();
        worst = std::max(worst, std::abs(sum - total) / std::max(1.0, std::abs(total)));
      }
    EXPECT_LT(worst, 1e-12) << cfg;
  }
}
