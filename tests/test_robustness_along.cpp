// Robustness along a continued branch, side by side on the same disturbances, and `simulate`'s
// disturbed walk: the along result at the first value is the plain measure bit for bit, at the
// others it is the plain measure of that value to the solvers' resolution (the same cycle, the push
// limit within the bisection bracket); a lost branch is a labelled record; results do not depend on
// the thread count; an interrupted along run resumes to the uninterrupted result; identical configs
// side by side give identical rows; the first config's disturbances are the ones applied.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <string>

#include <unistd.h>

#include "stridemap/config/config.hpp"
#include "stridemap/scenario/scenario.hpp"
#include "stridemap/robustness/along.hpp"
#include "stridemap/robustness/disturbance.hpp"
#include "stridemap/robustness/measures.hpp"
#include "stridemap/robustness/walker.hpp"

using namespace stridemap;
using nlohmann::json;

namespace {

Config data(const std::string& name) { return Config::from_file(std::string(STRIDEMAP_DATA_DIR) + "/" + name); }

SweepOptions threads(int n) {
  SweepOptions o;
  o.threads = n;
  return o;
}

std::string temp_dir(const std::string& name) {
  const std::string d = ::testing::TempDir() + "stridemap_along_" + name + "_" + std::to_string(::getpid());
  std::system(("rm -rf '" + d + "' && mkdir -p '" + d + "'").c_str());
  return d;
}

// compass gait, push limit forward and backward at one phase, along the slope
Config compass_push_limit_along(double from, double to, long count) {
  Config c = data("compass_gait.yaml");
  c.set_value("robustness.directions", std::vector<std::string>{"forward", "backward"});
  c.set_value("robustness.phases", std::vector<double>{0.4});
  c.set_value("robustness.steps", 10.0);
  c.set_value("robustness.along.key", std::string("ground.slope"));
  c.set_value("robustness.along.from", from);
  c.set_value("robustness.along.to", to);
  c.set_value("robustness.along.count", double(count));
  return c;
}

Eigen::VectorXd vec(const json& j) {
  const std::vector<double> v = j.get<std::vector<double>>();
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<long>(v.size()));
}

TEST(Along, FirstValueIsThePlainMeasureAndTheOthersArePlainMeasuresOfTheirValue) {
  const Config c = compass_push_limit_along(0.045, 0.065, 3);
  const MeasureTable t = run_along("push_limit", c, threads(2));
  ASSERT_EQ(t.rows.size(), 3u);
  ASSERT_TRUE(t.complete);
  for (size_t i = 0; i < 3; ++i) {
    const json& row = t.rows[i];
    ASSERT_EQ(row["status"], "ok") << row.dump();
    Config plain = data("compass_gait.yaml");
    for (const char* k : {"robustness.directions", "robustness.phases", "robustness.steps"})
      plain.set_value(k, c.value(k));
    plain.set_value("ground.slope", row["param"].get<double>());
    const MeasureResult m = run_measure("push_limit", plain, threads(1));
    if (i == 0) {  // found exactly as the plain measure finds it
      EXPECT_EQ(row["cycle"], "from initial state");
      EXPECT_EQ(json(m.records).dump(), row["records"].dump());
      EXPECT_EQ(m.summary["reference"].dump(), row["summary"]["reference"].dump());
      continue;
    }
    EXPECT_EQ(row["cycle"], "continued");
    // the same cycle (fixed-point tolerance 1e-8), the same multipliers
    const json &ra = row["summary"]["reference"], &rp = m.summary["reference"];
    EXPECT_LT((vec(ra["x"]) - vec(rp["x"])).lpNorm<Eigen::Infinity>(), 1e-7);
    EXPECT_NEAR(ra["spectral_radius"].get<double>(), rp["spectral_radius"].get<double>(), 1e-6);
    EXPECT_NEAR(row["spectral_radius"].get<double>(), row["cycle_spectral_radius"].get<double>(), 1e-6);
    // the same push limit within the bisection's bracket (fell - survived <= rtol fell)
    for (size_t k = 0; k < m.records.size(); ++k) {
      const json &a = row["records"][k], &p = m.records[k];
      const double rtol = m.summary["rtol"].get<double>();
      EXPECT_NEAR(a["survived"].get<double>(), p["survived"].get<double>(),
                  rtol * std::max(a["fell"].get<double>(), p["fell"].get<double>()))
          << a.dump() << " vs " << p.dump();
    }
    // the headline figure is the record's
    EXPECT_EQ(row["forward_min"], row["records"][0]["survived"]);
  }
  EXPECT_NE(t.rows[0]["forward_min"], t.rows[2]["forward_min"]);  // the slope matters
}

TEST(Along, BitIdenticalForOneAndTwoThreadsAndResumesToTheUninterruptedResult) {
  Config c = data("compass_gait.yaml");
  c.set_value("disturbance.terrain.height_sd", 0.003);
  c.set_value("robustness.samples", 8.0);
  c.set_value("robustness.steps", 12.0);
  c.set_value("robustness.along.key", std::string("ground.slope"));
  c.set_value("robustness.along.to", 0.06);
  c.set_value("robustness.along.count", 2.0);
  const MeasureTable one = run_along("survival", c, threads(1)), two = run_along("survival", c, threads(2));
  EXPECT_EQ(json(one.rows).dump(), json(two.rows).dump());
  EXPECT_EQ(table_csv(one), table_csv(two));
  // interrupted: each value's sweep stops after 3 samples, as a kill would leave it
  const std::string dir = temp_dir("resume");
  SweepOptions o = threads(2);
  o.journal = dir + "/survival";
  o.stop_after = 3;
  const MeasureTable part = run_along("survival", c, o);
  EXPECT_FALSE(part.complete);
  EXPECT_EQ(part.computed, 6);
  o.stop_after = -1;
  o.threads = 1;
  const MeasureTable done = run_along("survival", c, o);
  EXPECT_TRUE(done.complete);
  EXPECT_EQ(done.resumed, 6);
  EXPECT_EQ(done.computed, 10);
  EXPECT_EQ(json(done.rows).dump(), json(one.rows).dump());
  EXPECT_EQ(table_csv(done), table_csv(one));
}

// A hip-height fall threshold above the gait's hip height at heel strike (cos 0.27 = 0.96 leg
// lengths): the gait falls there, the branch ends at the fall boundary before it, the restart from the
// initial state finds no cycle either, and the row says so; the values before it are measured.
TEST(Along, NoCycleIsALabelledRecord) {
  Config c = data("compass_gait.yaml");
  c.set_value("robustness.steps", 5.0);
  c.set_value("robustness.along.key", std::string("falls.min_hip_height"));
  c.set_value("robustness.along.from", 0.5);
  c.set_value("robustness.along.to", 0.99);
  c.set_value("robustness.along.count", 3.0);
  const MeasureTable t = run_along("survival", c, threads(1));
  ASSERT_EQ(t.rows.size(), 3u);
  for (int i : {0, 1}) {
    EXPECT_EQ(t.rows[i]["status"], "ok") << t.rows[i].dump();
    EXPECT_EQ(t.rows[i]["survival_fraction"].get<double>(), 1.0);
  }
  EXPECT_EQ(t.rows[1]["cycle"], "continued");
  const json& lost = t.rows[2];
  EXPECT_EQ(lost["status"], "no_cycle") << lost.dump();
  EXPECT_NE(lost["branch_lost"].get<std::string>().find("fall_boundary"), std::string::npos) << lost.dump();
  EXPECT_EQ(lost["cycle"], "none");
  EXPECT_TRUE(lost["cycle_spectral_radius"].is_null());
  EXPECT_FALSE(lost.contains("survival_fraction"));
  EXPECT_NE(table_csv(t).find("no_cycle"), std::string::npos);
}

TEST(Along, BadInputNamesTheKey) {
  auto expect_key = [](const Config& c, const std::string& key) {
    try {
      run_along("survival", c, threads(1));
      ADD_FAILURE() << "no error for " << key;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  };
  Config base = data("compass_gait.yaml");
  base.set_value("robustness.along.key", std::string("ground.slope"));
  base.set_value("robustness.along.to", 0.06);
  Config typo = base;
  typo.set_value("robustness.along.key", std::string("ground.slop"));
  expect_key(typo, "robustness.along.key");
  Config integer = base;
  integer.set_value("robustness.along.key", std::string("simulate.steps"));
  expect_key(integer, "robustness.along.key");
  Config no_to = data("compass_gait.yaml");
  no_to.set_value("robustness.along.key", std::string("ground.slope"));
  expect_key(no_to, "robustness.along.to");
  Config far = base;
  far.set_value("robustness.along.to", 0.9);  // ground.slope is within [-0.5, 0.5]
  expect_key(far, "robustness.along.to");
  Config from = base;
  from.set_value("robustness.along.from", -0.7);
  expect_key(from, "robustness.along.from");
  Config same = base;
  same.set_value("robustness.along.from", 0.06);
  expect_key(same, "robustness.along.to");
  // a value whose disturbances are invalid is refused before anything is computed
  Config push = data("simplest_walker.yaml");
  push.set_value("robustness.along.key", std::string("disturbance.push.magnitude"));
  push.set_value("robustness.along.from", 0.0);
  push.set_value("robustness.along.to", 1.0);
  push.set_value("robustness.along.count", 2.0);
  expect_key(push, "disturbance.push.magnitude");
}

// ---- side by side ----

TEST(Compare, IdenticalConfigsGiveIdenticalRows) {
  Config c = data("compass_gait.yaml");
  c.set_value("disturbance.terrain.height_sd", 0.003);
  c.set_value("robustness.samples", 6.0);
  c.set_value("robustness.steps", 12.0);
  const MeasureTable t = run_compare("survival", {{"a", c}, {"b", data("compass_gait.yaml")}}, threads(2));
  ASSERT_EQ(t.rows.size(), 2u);
  json a = t.rows[0], b = t.rows[1];
  EXPECT_EQ(a["status"], "ok");
  for (json* r : {&a, &b}) {
    r->erase("index");
    r->erase("config");
  }
  EXPECT_EQ(a.dump(), b.dump());  // b walked on a's terrain
  // and the samples differ from one another (the terrain is random)
  EXPECT_NE(t.rows[0]["records"][0].dump(), t.rows[0]["records"][1].dump());
  // each row is the plain measure of its config
  EXPECT_EQ(t.rows[0]["records"].dump(), json(run_measure("survival", c, threads(1)).records).dump());
}

TEST(Compare, TheFirstConfigsDisturbancesAreAppliedAndEachKeepsItsStart) {
  Config first = data("compass_gait.yaml");
  first.set_value("disturbance.push.magnitude", 2.0);
  first.set_value("robustness.steps", 8.0);
  Config second = data("simplest_walker.yaml");
  second.set_value("disturbance.terrain.height_sd", 0.01);
  second.set_value("robustness.samples", 3.0);
  second.set_value("robustness.start", std::string("initial"));
  const Config merged = with_sections_of(second, first);
  EXPECT_EQ(merged.number("disturbance.push.magnitude"), 2.0);
  EXPECT_FALSE(merged.has("disturbance.terrain.height_sd"));  // back to its default (0)
  EXPECT_EQ(merged.integer("robustness.samples"), 1);
  EXPECT_EQ(merged.integer("robustness.steps"), 8);
  EXPECT_EQ(merged.string("robustness.start"), "initial");
  EXPECT_EQ(merged.string("model.type"), "simplest_walker");
  // the simplest walker cannot be pushed: the error names the key and both configs
  try {
    run_compare("survival", {{"compass", first}, {"simplest", second}}, threads(1));
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("disturbance.push.magnitude"), std::string::npos) << m;
    EXPECT_NE(m.find("simplest"), std::string::npos) << m;
  }
}

// Passive 3D has no stable cycle: from its initial state it falls at the third step, the controlled
// gait walks on; each row names its reference.
TEST(Compare, PassiveBesideControlled) {
  Config controlled = data("controlled_spline.yaml");
  controlled.set_value("robustness.steps", 6.0);
  Config passive = data("passive_3d.yaml");
  passive.set_value("robustness.start", std::string("initial"));
  const MeasureTable t = run_compare("survival", {{"controlled", controlled}, {"passive", passive}}, threads(2));
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.rows[0]["reference"], "cycle");
  EXPECT_TRUE(t.rows[0]["stable"].get<bool>());
  EXPECT_EQ(t.rows[0]["survival_fraction"].get<double>(), 1.0);
  EXPECT_EQ(t.rows[1]["reference"], "initial");
  EXPECT_EQ(t.rows[1]["survival_fraction"].get<double>(), 0.0);
  EXPECT_EQ(t.rows[1]["records"][0]["steps"].get<long>(), 2);  // fell in the third step
}

}  // namespace
