// Configuration: every error is a ConfigError that names the offending key (or line), and --set
// overrides reach the objects that run.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <variant>

#include "stridemap/config/config.hpp"
#include "stridemap/scenario/model_options.hpp"
#include "stridemap/scenario/scenario.hpp"

using namespace stridemap;

namespace {

// The ConfigError message of `f`, or a failure if it does not throw a ConfigError.
template <class F>
std::string config_error(F f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected ConfigError, got another exception: " << e.what();
    return "";
  }
  ADD_FAILURE() << "expected ConfigError, nothing thrown";
  return "";
}

bool contains(const std::string& s, const std::string& what) { return s.find(what) != std::string::npos; }

}  // namespace

TEST(Config, UnknownKeySuggestsNearestKey) {
  const std::string msg = config_error([] { Config::from_yaml_text("ground:\n  slop: 0.02\n"); });
  EXPECT_TRUE(contains(msg, "ground.slop")) << msg;
  EXPECT_TRUE(contains(msg, "ground.slope")) << msg;
  EXPECT_EQ(nearest_parameter("ground.slop"), "ground.slope");
}

TEST(Config, OutOfBoundsNamesTheKey) {
  const std::string msg = config_error([] { Config::from_yaml_text("ground:\n  slope: 2\n"); });
  EXPECT_TRUE(contains(msg, "ground.slope")) << msg;
  // the bounds are inclusive and hold on the boundary
  EXPECT_DOUBLE_EQ(Config::from_yaml_text("ground:\n  slope: 0.5\n").number("ground.slope"), 0.5);
  EXPECT_TRUE(contains(config_error([] { Config::from_yaml_text("ground:\n  slope: 0.5000001\n"); }), "ground.slope"));
}

TEST(Config, NaNAndInfinityAreRejected) {
  for (const char* v : {".nan", ".NaN", "nan", ".inf", "-.inf"}) {
    const std::string text = std::string("ground:\n  slope: ") + v + "\n";
    const std::string msg = config_error([&] { Config::from_yaml_text(text); });
    EXPECT_TRUE(contains(msg, "ground.slope")) << v << ": " << msg;
  }
  const std::string msg = config_error([] { Config::from_yaml_text("initial:\n  q: [0.0, .nan, 0.38]\n"); });
  EXPECT_TRUE(contains(msg, "initial.q")) << msg;
}

TEST(Config, WrongVectorLengthForModelNamesTheKey) {
  const Config c = Config::from_yaml_text("model:\n  type: biped3d\ninitial:\n  q: [0.0, -0.19]\n  qd: [-0.51, 0.86, -0.4]\n");
  const std::string msg = config_error([&] { build_scenario(c); });
  EXPECT_TRUE(contains(msg, "initial.q")) << msg;
  // the same vectors are right for a planar model... of length 2 only
  const Config p = Config::from_yaml_text("model:\n  type: compass_gait\ninitial:\n  q: [-0.2, 0.4]\n  qd: [1.0, -0.5, 0.0]\n");
  EXPECT_TRUE(contains(config_error([&] { build_scenario(p); }), "initial.qd"));
}

TEST(Config, MalformedYamlNamesTheLine) {
  const std::string text = "model:\n  type: biped3d\nground:\n  slope: [0.0\ninitial:\n  side: right\n";
  const std::string msg = config_error([&] { Config::from_yaml_text(text, "bad.yaml"); });
  EXPECT_TRUE(contains(msg, "bad.yaml")) << msg;
  EXPECT_TRUE(contains(msg, "line")) << msg;
  const std::string msg2 = config_error([] { Config::from_yaml_text("model:\n  type: biped3d\n  m1: 5\n    m2: 10\n"); });
  EXPECT_TRUE(contains(msg2, "line 4")) << msg2;
}

TEST(Config, SetOverridesReachTheScenario) {
  Config c = Config::from_yaml_text("model:\n  type: biped3d\nground:\n  slope: 0.02\n");
  c.set("ground.slope=0.03");
  EXPECT_DOUBLE_EQ(c.number("ground.slope"), 0.03);
  c.set("initial.q=[0.01, -0.2, 0.4]");
  c.set("control.terms=[decoupling, gravity]");
  const Scenario s = build_scenario(c);
  const Biped3dSystem& sys = std::get<Biped3dSystem>(s.system);
  EXPECT_DOUBLE_EQ(sys.model().slope(), 0.03);
  EXPECT_DOUBLE_EQ(s.x0[0], 0.01);
  EXPECT_DOUBLE_EQ(s.x0[1], -0.2);
  EXPECT_DOUBLE_EQ(s.x0[2], 0.4);
  EXPECT_TRUE(sys.control().decoupling);
  EXPECT_TRUE(sys.control().gravity);
  EXPECT_FALSE(sys.control().energy_feedback);
  EXPECT_FALSE(sys.control().hip_lock);
  // overrides are validated like the file
  EXPECT_TRUE(contains(config_error([&] { c.set("ground.slope=2"); }), "ground.slope"));
  EXPECT_TRUE(contains(config_error([&] { c.set("ground.slop=0.01"); }), "ground.slope"));
  EXPECT_TRUE(contains(config_error([&] { c.set("ground.slope=.nan"); }), "ground.slope"));
  EXPECT_DOUBLE_EQ(c.number("ground.slope"), 0.03);  // a rejected override leaves the value alone
}

TEST(Config, UnknownControlTermIsRejected) {
  const std::string msg = config_error([] { Config::from_yaml_text("control:\n  terms: [decoupling, gravitty]\n"); });
  EXPECT_TRUE(contains(msg, "control.terms")) << msg;
  EXPECT_TRUE(contains(msg, "gravitty")) << msg;
  // the known terms are accepted, and 'lc' expands to Eq. (30)
  const Config c = Config::from_yaml_text("control:\n  terms: [lc]\n");
  const Biped3dControl ctl = build_biped3d_control(c);
  EXPECT_TRUE(ctl.decoupling && ctl.gravity && ctl.energy_feedback && ctl.hip_lock);
  EXPECT_FALSE(ctl.spline_roll || ctl.empirical_roll);
}

TEST(Config, DefaultsAndShippedFiles) {
  const Config c = Config::from_yaml_text("model:\n  type: compass_gait\n");
  EXPECT_DOUBLE_EQ(c.number("model.leg_mass"), 5.0);
  EXPECT_DOUBLE_EQ(c.number("integrator.rtol"), 1e-10);
  const Scenario s = build_scenario(Config::from_file(std::string(STRIDEMAP_SOURCE_DIR) + "/data/compass_gait.yaml"));
  EXPECT_EQ(s.model_type, "compass_gait");
  EXPECT_DOUBLE_EQ(std::get<CompassGaitSystem>(s.system).model().slope(), 0.0523598775598);
  EXPECT_EQ(s.map, "step");
}

// The registry is gathered from the layers' key groups: every key once, and docs/config.md is its table.
TEST(KeyRegistry, DocsConfigMdIsTheGeneratedTable) {
  std::ifstream in(std::string(STRIDEMAP_SOURCE_DIR) + "/docs/config.md");
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_NE(ss.str().find(parameter_table_markdown()), std::string::npos)
      << "docs/config.md is stale: regenerate it with `stridemap keys --markdown`";
}

TEST(KeyRegistry, EffectiveTextListsTheGroupsKeysWithValuesOrDefaults) {
  Config c = Config::from_yaml_text("model: {type: compass_gait, hip_mass: 12}\n");
  const std::string text = effective_text(c, {model_keys()});
  EXPECT_NE(text.find("model.hip_mass=12\n"), std::string::npos);
  EXPECT_NE(text.find("model.leg_mass=5\n"), std::string::npos);
  EXPECT_EQ(text.find("integrator."), std::string::npos);
  c.set("integrator.rtol=1e-8");
  EXPECT_EQ(effective_text(c, {model_keys()}), text);  // a key outside the groups does not change it
}

// Hostile or malformed config files: a ConfigError that names the key or the cause, never a crash,
// a hang or "the last one wins" (issue 16).
namespace {
std::string write_temp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}
}  // namespace

TEST(ConfigFile, SelfReferencingAliasIsAnErrorNotAStackOverflow) {
  const std::string msg = config_error([] { Config::from_yaml_text("a: &x\n  b: *x\n"); });
  EXPECT_TRUE(contains(msg, "alias")) << msg;
}

TEST(ConfigFile, KeysGivenTwiceAreNamed) {
  EXPECT_TRUE(contains(config_error([] { Config::from_yaml_text("ground:\n  slope: 0.01\n  slope: 0.02\n"); }),
                       "ground.slope: given twice"));
  EXPECT_TRUE(contains(config_error([] { Config::from_yaml_text("model: {type: compass_gait}\nmodel: {a: 0.4}\n"); }),
                       "model: given twice"));
  EXPECT_TRUE(contains(config_error([] { Config::from_yaml_text("ground.slope: 0.01\nground:\n  slope: 0.02\n"); }),
                       "ground.slope: given twice"));
  EXPECT_TRUE(contains(config_error([] { Config::from_yaml_text("model: {type: compass_gait}\n---\nground: {slope: 0}\n"); }),
                       "second YAML document"));
}

TEST(ConfigFile, KeyOfAnotherModelIsNamed) {
  const Config c = Config::from_yaml_text("model: {type: compass_gait, m1: 5}\n");
  const std::string msg = config_error([&] { build_scenario(c); });
  EXPECT_TRUE(contains(msg, "model.m1: does not apply to model.type compass_gait")) << msg;
  EXPECT_TRUE(contains(msg, "model.leg_mass")) << msg;
  const Config d = Config::from_yaml_text("model: {type: simplest_walker}\ncontrol: {energy_feedback: {zeta: 3}}\n");
  EXPECT_TRUE(contains(config_error([&] { build_scenario(d); }), "control.energy_feedback.zeta"));
}

TEST(ConfigFile, EmptyDirectoryDeviceAndHugeFilesAreRefusedBeforeAnyWork) {
  EXPECT_TRUE(contains(config_error([] { Config::from_file(write_temp("empty.yaml", "")); }), "model.type: required"));
  EXPECT_TRUE(contains(config_error([] { Config::from_file(write_temp("comments.yaml", "# nothing\n")); }),
                       "model.type: required"));
  EXPECT_TRUE(contains(config_error([] { Config::from_file(::testing::TempDir()); }), "a directory"));
  EXPECT_TRUE(contains(config_error([] { Config::from_file("/dev/zero"); }), "not a regular file"));
  EXPECT_TRUE(contains(config_error([] { Config::from_file(write_temp("big.yaml", std::string(2 << 20, '#'))); }),
                       "bytes (at most"));
}

TEST(ConfigFile, NonScalarLongKeysAndHugeListsAreNamed) {
  EXPECT_TRUE(contains(config_error([] { Config::from_yaml_text("? [a, b]\n: 1\n"); }), "is not a name"));
  EXPECT_TRUE(contains(config_error([] { Config::from_yaml_text(std::string(300, 'k') + ": 1\n"); }),
                       "300 characters long"));
  std::string list = "initial:\n  q: [";
  for (int i = 0; i < 20000; ++i) list += i ? ",0" : "0";
  list += "]\n";
  EXPECT_TRUE(contains(config_error([&] { Config::from_yaml_text(list); }), "initial.q: a list of 20000 values"));
}

// yaml-cpp 0.7's LoadAll looped forever on this input (found by tests/fuzz/fuzz_config); the loader
// must end on it, with a result or a ConfigError.
TEST(ConfigFile, InputThatHungYamlLoadAllEnds) {
  std::ifstream in(std::string(STRIDEMAP_SOURCE_DIR) + "/tests/fuzz/corpus_config/loadall_hang.yaml");
  std::stringstream ss;
  ss << in.rdbuf();
  ASSERT_GT(ss.str().size(), 500u);
  try {
    Config::from_yaml_text(ss.str());
  } catch (const ConfigError&) {
  }
  EXPECT_TRUE(contains(config_error([] { Config::from_yaml_text("model: {type: compass_gait}\n...\nground: {slope: 0}\n"); }),
                       "second YAML document"));
  EXPECT_NO_THROW(Config::from_yaml_text("---\nmodel: {type: compass_gait}\n...\n# done\n"));
}
