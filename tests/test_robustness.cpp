// Robustness under disturbances: the disturbances' physics and semantics (a push changes the angular
// momentum about the stance foot by r x P, a step up lands at the given height, a slope change is the
// same walk as on the changed slope, saturation limits the applied torque), "zero disturbance changes
// nothing" bit for bit, determinism across thread counts, kill-and-resume equality of the journal,
// the push-limit bracket, the gait sensitivity norm linearised against simulated, and the mean
// first-passage time by Markov chain against Monte Carlo.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>
#include <string>

#include <unistd.h>

#include "stridemap/config/config.hpp"
#include "stridemap/scenario/scenario.hpp"
#include "stridemap/hybrid/simulator.hpp"
#include "stridemap/hybrid/walk.hpp"
#include "stridemap/robustness/disturbance.hpp"
#include "stridemap/robustness/measures.hpp"
#include "stridemap/robustness/sweep.hpp"
#include "stridemap/robustness/walker.hpp"

using namespace stridemap;
using nlohmann::json;

namespace {

Config data(const std::string& name) { return Config::from_file(std::string(STRIDEMAP_DATA_DIR) + "/" + name); }

std::string temp_dir(const std::string& name) {
  const std::string d = ::testing::TempDir() + "stridemap_rob_" + name + "_" + std::to_string(::getpid());
  std::system(("rm -rf '" + d + "' && mkdir -p '" + d + "'").c_str());
  return d;
}

SweepOptions threads(int n) {
  SweepOptions o;
  o.threads = n;
  return o;
}

std::string dump_records(const MeasureResult& r) { return json(r.records).dump(); }

// ---- disturbances: physics and semantics ----

TEST(Disturbance, Biped3dPushChangesAnkleAngularMomentumByRCrossP) {
  const Scenario sc = build_scenario(data("controlled_spline.yaml"));
  const auto& sys = std::get<Biped3dSystem>(sc.system);
  const Biped3d& m = sys.model();
  Biped3dSystem::State x = sc.x0;
  x[0] = 0.05;  // a rolled state, so that the roll and pitch axes differ from the ground's
  const Eigen::Vector3d P(3.0, -7.0, 2.0);
  for (int side : {1, -1}) {
    Mode mode;
    mode.side = side;
    const Eigen::Vector3d q = x.head<3>(), qd = x.tail<3>();
    const Eigen::Vector3d dqd = sys.push_velocity_change(x, mode, P);
    const Eigen::Vector3d dL = m.angular_momentum(q, qd + dqd, side, Eigen::Vector3d::Zero()) -
                               m.angular_momentum(q, qd, side, Eigen::Vector3d::Zero());
    const Eigen::Vector3d r = m.points<double>(q, side).pelvis;
    const Eigen::Vector3d moment = r.cross(P);
    const Eigen::Vector3d roll_axis = Eigen::Vector3d::UnitX(), pitch_axis(0.0, std::cos(q[0]), -std::sin(q[0]));
    // the ankle's two joints transmit no impulsive moment about their axes; yaw is held by the foot
    EXPECT_NEAR(dL.dot(roll_axis), moment.dot(roll_axis), 1e-12);
    EXPECT_NEAR(dL.dot(pitch_axis), moment.dot(pitch_axis), 1e-12);
    // with the hip locked the hip rate keeps its value
    mode.locked = true;
    EXPECT_EQ(sys.push_velocity_change(x, mode, P)[2], 0.0);
  }
}

TEST(Disturbance, CompassPushChangesFootAngularMomentumAndKeepsSwingLegsAboutHip) {
  const Scenario sc = build_scenario(data("compass_gait.yaml"));
  const auto& sys = std::get<CompassGaitSystem>(sc.system);
  const CompassGait& m = sys.model();
  const CompassGaitSystem::State x = sc.x0;
  const Eigen::Vector2d q = x.head<2>(), qd = x.tail<2>();
  const Eigen::Vector3d P(2.0, 0.0, -1.5);
  const Eigen::Vector2d dqd = sys.push_velocity_change(x, Mode{}, P);
  const Eigen::Vector2d hip = m.kinematics<double>(q).hip;
  const double moment = planar_cross<double>(hip, Eigen::Vector2d(P[0], P[2]));
  EXPECT_NEAR(m.angular_momentum(q, qd + dqd, Eigen::Vector2d::Zero()) - m.angular_momentum(q, qd, Eigen::Vector2d::Zero()),
              moment, 1e-12);
  EXPECT_NEAR(m.swing_leg_angular_momentum_about_hip(q, qd + dqd), m.swing_leg_angular_momentum_about_hip(q, qd), 1e-12);
}

// A default StepDisturbance, a zero push magnitude and an all-zero disturbance config change nothing.
TEST(Disturbance, ZeroDisturbanceChangesNothingBitForBit) {
  for (const char* file : {"controlled_spline.yaml", "compass_gait.yaml", "simplest_walker.yaml"}) {
    Config c = data(file);
    auto plain = make_walker(c);
    Config z = c;
    z.set_value("disturbance.push.magnitude", 0.0);
    z.set_value("disturbance.height.change", 0.0);
    z.set_value("disturbance.slope.change", 0.0);
    z.set_value("disturbance.terrain.height_sd", 0.0);
    z.set_value("disturbance.terrain.slope_sd", 0.0);
    if (c.string("model.type") == "biped3d") {
      z.set_value("disturbance.plant.mass_scale", std::vector<double>{1, 1, 1});
      z.set_value("disturbance.plant.length_scale", std::vector<double>{1, 1, 1});
      z.set_value("disturbance.torque.noise_sd", std::vector<double>{0, 0, 0});
      z.set_value("disturbance.sensor.q_sd", std::vector<double>{0, 0, 0});
      z.set_value("disturbance.sensor.qd_sd", std::vector<double>{0, 0, 0});
    }
    auto zero = make_walker(z);
    const StepDisturbance none;
    Eigen::VectorXd a = plain->initial_state(), b = a;
    int side = plain->initial_side();
    for (int k = 0; k < 6; ++k) {
      const StepSummary sa = plain->step(a, side, nullptr), sb = zero->step(b, side, &none);
      ASSERT_EQ(sa.outcome, Outcome::kWalking) << file;
      ASSERT_EQ(sa.x_plus.size(), sb.x_plus.size());
      for (int i = 0; i < sa.x_plus.size(); ++i) EXPECT_EQ(sa.x_plus[i], sb.x_plus[i]) << file << " step " << k;
      EXPECT_EQ(sa.duration, sb.duration);
      a = sa.x_plus;
      b = sb.x_plus;
      if (c.string("model.type") == "biped3d") side = -side;
    }
    // the measure's records too
    z.set_value("robustness.steps", 8.0);
    c.set_value("robustness.steps", 8.0);
    EXPECT_EQ(dump_records(run_measure("recovery", c, threads(1))), dump_records(run_measure("recovery", z, threads(1))))
        << file;
  }
}

TEST(Disturbance, StepUpLandsAtTheGivenHeight) {
  for (const char* file : {"compass_gait.yaml", "controlled_spline.yaml", "simplest_walker.yaml"}) {
    const Config c = data(file);
    auto w = make_walker(c);
    const Scenario sc = build_scenario(c);
    for (double dh : {0.01, -0.01}) {
      const double h = std::string(file) == "simplest_walker.yaml" ? dh * 0.1 : dh;
      StepDisturbance d;
      d.ground_height = h;
      const StepSummary s = w->step(w->initial_state(), w->initial_side(), &d);
      ASSERT_EQ(s.outcome, Outcome::kWalking) << file << " " << h;
      double toe = 0.0;
      if (const auto* b = std::get_if<Biped3dSystem>(&sc.system)) {
        toe = b->model().toe_height<double>(s.x_minus.head<3>(), w->initial_side());
      } else if (const auto* cg = std::get_if<CompassGaitSystem>(&sc.system)) {
        toe = cg->model().toe_height(s.x_minus.head<2>());
      } else {
        toe = std::get<SimplestWalkerSystem>(sc.system).model().toe_height(s.x_minus.head<2>());
      }
      EXPECT_NEAR(toe, h, 1e-9) << file;
    }
  }
}

// Walking onto a slope change at step 0 is walking on the changed slope from the rotated state.
TEST(Disturbance, SlopeChangeEqualsWalkingOnTheChangedSlope) {
  const double delta = 0.01;
  Config a = data("compass_gait.yaml");
  a.set_value("disturbance.slope.change", delta);
  a.set_value("robustness.steps", 6.0);
  Config b = data("compass_gait.yaml");
  b.set_value("ground.slope", a.number("ground.slope") + delta);
  auto wa = make_walker(a), wb = make_walker(b);
  SampleDisturbances sd(disturbance_spec(a), 0);
  Eigen::VectorXd xa = wa->initial_state(), xb = xa;
  xb[0] -= delta;  // compass: the stance pitch from the new ground normal
  for (long k = 0; k < 6; ++k) {
    const StepSummary sa = wa->step(xa, 1, &sd.step(k)), sb = wb->step(xb, 1, nullptr);
    ASSERT_EQ(sa.outcome, Outcome::kWalking);
    EXPECT_NEAR((sa.x_plus - sb.x_plus).lpNorm<Eigen::Infinity>(), 0.0, 1e-13) << "step " << k;
    xa = sa.x_plus;
    xb = sb.x_plus;
  }
}

// Torque limits: the perturbed field with limits no torque reaches equals the nominal one, and with a
// tight limit the applied torque M qdd + C qd + g never exceeds it.
TEST(Disturbance, TorqueSaturationLimitsAppliedTorque) {
  Config c = data("controlled_spline.yaml");
  const Scenario nominal = build_scenario(c);
  c.set_value("disturbance.torque.limit", std::vector<double>{1e6, 1e6, 1e6});
  const Scenario loose = build_scenario(c);
  c.set_value("disturbance.torque.limit", std::vector<double>{20.0, 20.0, 20.0});
  const Scenario tight = build_scenario(c);
  const auto& sn = std::get<Biped3dSystem>(nominal.system);
  const auto& sl = std::get<Biped3dSystem>(loose.system);
  const auto& st = std::get<Biped3dSystem>(tight.system);
  ASSERT_TRUE(sl.perturbed());
  Biped3dSystem::State x = nominal.x0, xn, xl, xt;
  int clipped = 0;
  for (double t : {0.05, 0.2, 0.4, 0.6}) {
    Mode m;
    sn.rhs<double>(t, x, m, xn);
    sl.rhs<double>(t, x, m, xl);
    EXPECT_LT((xn - xl).lpNorm<Eigen::Infinity>(), 1e-9 * (1 + xn.lpNorm<Eigen::Infinity>()));
    st.rhs<double>(t, x, m, xt);
    const Eigen::Vector3d q = x.head<3>(), qd = x.tail<3>(), qdd = xt.tail<3>();
    const Biped3d& b = st.model();
    const Eigen::Vector3d tau = b.mass_matrix(q, 1) * qdd + b.coriolis(q, qd, 1) * qd + b.gravity(q, 1);
    EXPECT_LE(tau.lpNorm<Eigen::Infinity>(), 20.0 + 1e-9);
    const Eigen::Vector3d tau_n = b.mass_matrix(q, 1) * xn.tail<3>() + b.coriolis(q, qd, 1) * qd + b.gravity(q, 1);
    clipped += tau_n.lpNorm<Eigen::Infinity>() > 20.0;
  }
  EXPECT_GT(clipped, 0);  // the limit is active in this test
}

TEST(Disturbance, ModelMismatchChangesThePlantNotTheController) {
  Config c = data("controlled_spline.yaml");
  c.set_value("disturbance.plant.mass_scale", std::vector<double>{1.0, 1.1, 1.0});
  const Scenario sc = build_scenario(c);
  const auto& sys = std::get<Biped3dSystem>(sc.system);
  EXPECT_TRUE(sys.perturbed());
  EXPECT_DOUBLE_EQ(sys.model().params().m2, 11.0);
  EXPECT_DOUBLE_EQ(sys.controller_model().params().m2, 10.0);
  // a controller model equal to the plant gives the nominal field (different code path)
  const Scenario nom = build_scenario(data("controlled_spline.yaml"));
  Biped3dSystem same = std::get<Biped3dSystem>(nom.system);
  same.set_controller_model(same.model());
  Biped3dSystem::State xa, xb;
  for (bool locked : {false, true}) {
    Mode m;
    m.locked = locked;
    std::get<Biped3dSystem>(nom.system).rhs<double>(0.3, nom.x0, m, xa);
    same.rhs<double>(0.3, nom.x0, m, xb);
    EXPECT_LT((xa - xb).lpNorm<Eigen::Infinity>(), 1e-10);
  }
}

TEST(Disturbance, RandomStreamsDependOnTheSampleOnly) {
  DisturbanceSpec s;
  s.terrain_height_sd = 0.01;
  s.torque_noise_sd = Eigen::Vector3d(1, 1, 1);
  SampleDisturbances a(s, 7), b(s, 7), c(s, 8);
  for (long k = 0; k < 5; ++k) {
    const StepDisturbance da = a.step(k), db = b.step(k), dc = c.step(k);
    EXPECT_EQ(da.ground_height, db.ground_height);
    EXPECT_EQ(da.torque_offset, db.torque_offset);
    EXPECT_NE(da.ground_height, dc.ground_height);
  }
  // turning the noise off leaves the terrain draws as they were
  DisturbanceSpec t = s;
  t.torque_noise_sd.setZero();
  SampleDisturbances e(t, 7), f(s, 7);
  for (long k = 0; k < 5; ++k) EXPECT_EQ(e.step(k).ground_height, f.step(k).ground_height);
}

TEST(Disturbance, BadInputNamesTheKey) {
  auto expect_key = [](Config c, const std::string& measure, const std::string& key) {
    try {
      run_measure(measure, c, threads(1));
      ADD_FAILURE() << "no error for " << key;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  };
  Config lateral = data("compass_gait.yaml");
  lateral.set_value("disturbance.push.direction", std::vector<double>{0, 1, 0});
  lateral.set_value("disturbance.push.magnitude", 1.0);
  expect_key(lateral, "survival", "disturbance.push.direction");
  Config sw = data("simplest_walker.yaml");
  sw.set_value("disturbance.push.magnitude", 1.0);
  expect_key(sw, "survival", "disturbance.push.magnitude");
  Config axes = data("compass_gait.yaml");
  axes.set_value("robustness.basin.axes", std::vector<std::string>{"q_stance", "q2"});
  expect_key(axes, "basin", "robustness.basin.axes");
  Config planar_noise = data("compass_gait.yaml");
  planar_noise.set_value("disturbance.torque.noise_sd", std::vector<double>{1, 0, 0});
  expect_key(planar_noise, "survival", "disturbance.torque.noise_sd");
  Config legs = data("controlled_spline.yaml");
  legs.set_value("disturbance.plant.length_scale", std::vector<double>{1.1, 1.0, 1.0});
  expect_key(legs, "survival", "disturbance.plant.length_scale");
  expect_key(data("compass_gait.yaml"), "nonsense", "--measure");
}

// walk() of hybrid/walk.hpp with a sample's disturbances is the robustness walker's walk, bit for bit.
TEST(DisturbedSimulation, WalkWithDisturbancesIsTheRobustnessWalkersWalk) {
  Config c = data("compass_gait.yaml");
  c.set_value("disturbance.terrain.height_sd", 0.004);
  c.set_value("disturbance.push.magnitude", 3.0);
  c.set_value("disturbance.push.step", 2.0);
  c.set_value("disturbance.push.nominal_step_time", 0.7);
  const Scenario sc = build_scenario(c);
  const DisturbanceSpec spec = disturbance_spec(c);
  const auto& sys = std::get<CompassGaitSystem>(sc.system);
  HybridSimulator<CompassGaitSystem> sim(sys, sc.integrator);
  SampleDisturbances a(spec, 0), b(spec, 0);
  const WalkResult<4> w = walk(sim, CompassGaitSystem::State(sc.x0), sc.mode0, 8, nullptr,
                               [&](long k) { return &a.step(k); });
  auto walker = make_walker(c);
  std::vector<Eigen::VectorXd> xs;
  walker->walk(sc.x0, 1, 8, [&](long k) { return &b.step(k); }, [&](long, const StepSummary& s) {
    xs.push_back(s.x_plus);
    return true;
  });
  ASSERT_EQ(w.steps.size(), xs.size());
  EXPECT_TRUE(w.steps[2].push_applied);
  for (size_t k = 0; k < xs.size(); ++k) {
    if (w.steps[k].outcome != Outcome::kWalking) break;
    for (int i = 0; i < 4; ++i) EXPECT_EQ(w.steps[k].x_plus[i], xs[k][i]) << "step " << k;
  }
  // without the callback: the undisturbed walk
  const WalkResult<4> plain = walk(sim, CompassGaitSystem::State(sc.x0), sc.mode0, 3);
  EXPECT_NE(plain.steps[0].x_plus[0], w.steps[0].x_plus[0]);
}

// ---- sweeps: determinism, journal, resume ----

Config noisy_terrain() {
  Config c = data("compass_gait.yaml");
  c.set_value("disturbance.terrain.height_sd", 0.002);
  c.set_value("robustness.samples", 12.0);
  c.set_value("robustness.steps", 15.0);
  return c;
}

TEST(Sweep, BitIdenticalForOneAndTwoThreads) {
  const Config c = noisy_terrain();
  const MeasureResult one = run_measure("survival", c, threads(1)), two = run_measure("survival", c, threads(2));
  EXPECT_EQ(dump_records(one), dump_records(two));
  EXPECT_EQ(measure_csv(one), measure_csv(two));
  // and the samples are not all alike (the terrain differs per sample)
  std::set<std::string> distinct;
  for (const json& r : one.records) distinct.insert(r.dump());
  EXPECT_GT(distinct.size(), 3u);
  // controller noise on biped3d too
  Config b = data("controlled_spline.yaml");
  b.set_value("disturbance.torque.noise_sd", std::vector<double>{2.0, 2.0, 2.0});
  b.set_value("disturbance.sensor.qd_sd", std::vector<double>{0.01, 0.01, 0.01});
  b.set_value("robustness.samples", 4.0);
  b.set_value("robustness.steps", 4.0);
  EXPECT_EQ(dump_records(run_measure("recovery", b, threads(1))), dump_records(run_measure("recovery", b, threads(2))));
}

TEST(Sweep, KillAndResumeEndsWithTheUninterruptedOutput) {
  const Config c = noisy_terrain();
  const MeasureResult full = run_measure("survival", c, threads(2));
  const std::string dir = temp_dir("resume");
  SweepOptions o = threads(2);
  o.journal = dir + "/survival";
  o.stop_after = 5;  // as if killed after 5 samples
  const MeasureResult part = run_measure("survival", c, o);
  EXPECT_FALSE(part.complete);
  EXPECT_EQ(part.computed, 5);
  // a torn last line, as a kill in the middle of a write leaves it
  const std::string journal = dir + "/survival.survival.journal";
  { std::ofstream(journal, std::ios::app) << "7 0123456789abcdef {\"outco"; }
  o.stop_after = 3;
  const MeasureResult part2 = run_measure("survival", c, o);
  EXPECT_EQ(part2.resumed, 5);
  EXPECT_EQ(part2.computed, 3);
  o.stop_after = -1;
  o.threads = 1;  // another thread count on resume
  const MeasureResult done = run_measure("survival", c, o);
  EXPECT_TRUE(done.complete);
  EXPECT_EQ(done.resumed, 8);
  EXPECT_EQ(done.computed, 4);
  EXPECT_EQ(dump_records(done), dump_records(full));
  EXPECT_EQ(measure_csv(done), measure_csv(full));
  // everything journaled: a rerun computes nothing
  const MeasureResult again = run_measure("survival", c, o);
  EXPECT_EQ(again.computed, 0);
  EXPECT_EQ(dump_records(again), dump_records(full));
  // another command on the same journal is refused
  Config other = c;
  other.set_value("disturbance.seed", 2.0);
  EXPECT_THROW(run_measure("survival", other, o), ConfigError);
}

// ---- measures ----

TEST(Measures, PushLimitBracketIsSurvivedAndOnePercentMoreIsNot) {
  Config c = data("compass_gait.yaml");
  c.set_value("robustness.directions", std::vector<std::string>{"forward", "backward"});
  c.set_value("robustness.phases", std::vector<double>{0.4});
  c.set_value("robustness.push_limit.rtol", 0.002);
  c.set_value("robustness.steps", 15.0);
  const MeasureResult r = run_measure("push_limit", c, threads(2));
  ASSERT_EQ(r.records.size(), 2u);
  auto w = make_walker(c);
  for (const json& rec : r.records) {
    const double lo = rec["survived"].get<double>(), hi = rec["fell"].get<double>();
    EXPECT_GT(lo, 0.1);
    EXPECT_LE(hi - lo, 0.002 * hi);
    auto walk_with = [&](double m) {
      Config p = c;
      p.set_value("disturbance.push.magnitude", m);
      p.set_value("disturbance.push.direction", rec["vector"].get<std::vector<double>>());
      p.set_value("disturbance.push.phase", 0.4);
      return run_measure("survival", p, threads(1)).records[0];
    };
    EXPECT_TRUE(walk_with(lo)["survived"].get<bool>()) << rec.dump();
    EXPECT_FALSE(walk_with(hi)["survived"].get<bool>()) << rec.dump();
    EXPECT_FALSE(walk_with(1.01 * lo)["survived"].get<bool>()) << rec.dump();
  }
}

// Recovery: no push never leaves the tolerance; a larger push stays out longer; the count follows
// the spectral radius (deviation ~ rho^k: steps ~ log(tol / d0) / log(rho) within a few steps).
TEST(Measures, RecoveryStepsGrowWithThePushAndFollowTheSpectralRadius) {
  Config c = data("compass_gait.yaml");
  c.set_value("robustness.steps", 60.0);
  c.set_value("robustness.recovery.tolerance", 1e-6);
  c.set_value("disturbance.push.phase", 0.4);
  const json none = run_measure("recovery", c, threads(1)).records[0];
  EXPECT_TRUE(none["recovered"].get<bool>());
  EXPECT_EQ(none["left_tolerance_at"].get<long>(), -1);
  EXPECT_EQ(none["steps_to_recover"].get<long>(), 0);
  long previous = 0;
  for (double m : {0.01, 0.1, 1.0}) {
    c.set_value("disturbance.push.magnitude", m);
    const MeasureResult r = run_measure("recovery", c, threads(1));
    const json& rec = r.records[0];
    ASSERT_TRUE(rec["recovered"].get<bool>()) << m;
    const long steps = rec["steps_to_recover"].get<long>();
    EXPECT_GT(steps, previous) << m;
    previous = steps;
    const std::vector<double> dev = rec["deviations"].get<std::vector<double>>();
    const double rho = r.summary["reference"]["spectral_radius"].get<double>();
    const double predicted = std::log(1e-6 / dev[0]) / std::log(rho);
    EXPECT_NEAR(double(steps), predicted, 4.0) << m;
  }
}

TEST(Measures, GaitSensitivityNormLinearisedMatchesSimulation) {
  Config compass = data("compass_gait.yaml");
  compass.set_value("disturbance.push.phase", 0.3);
  Config biped = data("controlled_spline.yaml");
  biped.set_value("disturbance.push.direction", std::vector<double>{0, 1, 0});
  biped.set_value("robustness.gsn.steps", 20.0);
  Config height = data("compass_gait.yaml");
  height.set_value("robustness.gsn.disturbance", std::string("height"));
  height.set_value("robustness.gsn.epsilon", 1e-6);
  for (const Config& c : {compass, biped, height}) {
    const MeasureResult r = run_measure("gsn", c, threads(1));
    const double lin = r.summary["gsn_linear"].get<double>(), sim = r.summary["gsn_simulated"].get<double>();
    EXPECT_GT(lin, 0.0);
    EXPECT_LT(std::abs(lin - sim), 0.02 * lin) << r.summary.dump();
  }
}

TEST(Measures, BasinSliceContainsTheCycleAndLosesFarCorners) {
  Config c = data("compass_gait.yaml");
  c.set_value("robustness.basin.axes", std::vector<std::string>{"q_stance", "qd_stance"});
  c.set_value("robustness.basin.range", std::vector<double>{-0.3, 0.3, -1.5, 1.5});
  c.set_value("robustness.basin.cells", 5.0);
  c.set_value("robustness.steps", 15.0);
  const MeasureResult r = run_measure("basin", c, threads(2));
  ASSERT_EQ(r.records.size(), 25u);
  EXPECT_TRUE(r.records[12]["converged"].get<bool>());  // the centre: the cycle itself
  long fell = 0;
  for (const json& rec : r.records) fell += !rec["survived"].get<bool>();
  EXPECT_GT(fell, 0);
}

// A config for the first-passage time on random ground of height sd, with that many terrain nodes
// and Monte Carlo walks.
Config mfpt_config(const std::string& file, double sd, double nodes, double samples) {
  Config c = data(file);
  c.set_value("disturbance.terrain.height_sd", sd);
  c.set_value("robustness.mfpt.terrain_nodes", nodes);
  c.set_value("robustness.mfpt.samples", samples);
  return c;
}

// mfpt on config c is refused with a ConfigError whose message names key.
void expect_mfpt_error_naming(const Config& c, const std::string& key) {
  try {
    run_measure("mfpt", c, threads(2));
    ADD_FAILURE() << "accepted; expected an error naming " << key;
  } catch (const ConfigError& err) {
    EXPECT_NE(std::string(err.what()).find(key), std::string::npos) << err.what();
  }
}

// The chain on sampled true states (robustness.mfpt.chain = sampled, the default) is the chain of a
// walker on its Q-valued terrain (the terrain nodes: 21, tails split, 27 heights), whose exact figure
// is the Monte Carlo on the same terrain (mc_terrain = nodes, each draw replaced by its bin's node).
// On the simplest walker (3e-4) the explored chain (spacing 0.3, no minimum node count) is low, and
// the refinement rounds, which make nodes of the end states whose snaps carry the largest
// first-order share of its error, bring it inside the interval of 16000 walks on the nodes. Every snap
// moves the next state by at most the spacing, and the chain's walks end at the walker's falls, not
// at the edge of its sampled states.
TEST(Measures, MfptSampledChainAgreesWithTheMonteCarloOnItsTerrain) {
  Config c = data("simplest_walker.yaml");
  c.set_value("disturbance.terrain.height_sd", 3e-4);
  c.set_value("robustness.mfpt.mc_terrain", std::string("nodes"));
  c.set_value("robustness.mfpt.samples", 16000.0);
  c.set_value("robustness.mfpt.max_steps", 5000.0);
  c.set_value("robustness.mfpt.terrain_nodes", 21.0);
  c.set_value("robustness.mfpt.spacing", 0.3);
  c.set_value("robustness.mfpt.spacing_own_weight", 0.3);
  c.set_value("robustness.mfpt.min_nodes", 0.0);
  c.set_value("robustness.mfpt.refine_rounds", 4.0);
  const MeasureResult r = run_measure("mfpt", c, threads(2));
  EXPECT_EQ(r.summary["chain"].get<std::string>(), "sampled");
  EXPECT_EQ(r.summary["terrain_bins"].get<std::string>(), "split_tails");
  const json& e = r.summary["results"][0];
  EXPECT_EQ(e["mc_censored"].get<long>(), 0) << e.dump();
  EXPECT_TRUE(e["markov_within_ci"].get<bool>()) << e.dump();
  const json& rounds = e["sampled_rounds"];
  ASSERT_EQ(rounds.size(), 5u) << e.dump();
  EXPECT_LT(rounds[0]["markov"].get<double>(), e["ci"][0].get<double>()) << e.dump();  // explored only: low
  EXPECT_EQ(rounds[4]["markov"].get<double>(), e["markov"].get<double>());
  for (size_t k = 1; k < rounds.size(); ++k)
    EXPECT_GT(rounds[k]["nodes"].get<long>(), rounds[k - 1]["nodes"].get<long>());
  EXPECT_FALSE(e["sampled_budget_reached"].get<bool>());
  EXPECT_GT(e["markov_states"].get<long>(), 1000);
  EXPECT_LE(e["sampled_snap_max"].get<double>(), c.number("robustness.mfpt.spacing"));
  EXPECT_LT(e["markov_exit_probability"].get<double>(), 0.1) << e.dump();
  EXPECT_GE(e["markov_exit_probability"].get<double>(), 0.0);
}

// Too few nodes at the spacing asked for (robustness.mfpt.min_nodes): the spacing shrinks until
// there are enough, and the summary says to what.
TEST(Measures, MfptSampledChainShrinksItsSpacingToItsMinimumNodes) {
  Config c = mfpt_config("compass_gait.yaml", 0.004, 7.0, 10.0);
  c.set_value("robustness.mfpt.spacing", 1.0);
  c.set_value("robustness.mfpt.max_steps", 100.0);
  c.set_value("robustness.mfpt.refine_rounds", 0.0);
  c.set_value("robustness.mfpt.min_nodes", 0.0);
  const json coarse = run_measure("mfpt", c, threads(2)).summary["results"][0];
  const long few = coarse["markov_states"].get<long>();
  EXPECT_EQ(coarse["sampled_spacing"].get<double>(), 1.0);
  c.set_value("robustness.mfpt.min_nodes", double(4 * few));
  const json fine = run_measure("mfpt", c, threads(2)).summary["results"][0];
  EXPECT_GE(fine["markov_states"].get<long>(), 4 * few) << fine.dump();
  EXPECT_LT(fine["sampled_spacing"].get<double>(), 1.0);
  EXPECT_LE(fine["sampled_snap_max"].get<double>(), fine["sampled_spacing"].get<double>());
}

// Split tails (terrain_bins = split_tails): each outer equal-probability bin of 21 cut into 4, out to
// 4 sd and beyond: 27 nodes whose probabilities add up to 1 and whose variance is the terrain's, the
// outermost beyond 4 sd (the equal-probability outer node lies at about 2.1 sd); equal_probability
// keeps the 21.
TEST(Measures, MfptSplitTailsReachTheTails) {
  const double sd = 0.004;
  Config c = mfpt_config("compass_gait.yaml", sd, 21.0, 10.0);
  c.set_value("robustness.mfpt.spacing", 1.0);
  c.set_value("robustness.mfpt.min_nodes", 0.0);
  c.set_value("robustness.mfpt.refine_rounds", 0.0);
  c.set_value("robustness.mfpt.max_steps", 100.0);
  c.set_value("robustness.mfpt.terrain_bins", std::string("split_tails"));
  const json e = run_measure("mfpt", c, threads(2)).summary["results"][0];
  const std::vector<double> h = e["terrain_heights"].get<std::vector<double>>();
  const std::vector<double> p = e["terrain_probabilities"].get<std::vector<double>>();
  ASSERT_EQ(h.size(), 27u);
  ASSERT_EQ(p.size(), 27u);
  double total = 0.0, mean = 0.0, second = 0.0;
  for (size_t q = 0; q < h.size(); ++q) {
    total += p[q];
    mean += p[q] * h[q];
    second += p[q] * h[q] * h[q];
    if (q > 0) EXPECT_GT(h[q], h[q - 1]);
  }
  EXPECT_NEAR(total, 1.0, 1e-12);
  EXPECT_NEAR(mean, 0.0, 1e-12 * sd);
  EXPECT_NEAR(std::sqrt(second), sd, 1e-12 * sd);
  EXPECT_GT(h.back(), 4.0 * sd);
  EXPECT_LT(h.front(), -4.0 * sd);
  c.set_value("robustness.mfpt.terrain_bins", std::string("equal_probability"));
  const json equal = run_measure("mfpt", c, threads(2)).summary;
  EXPECT_EQ(equal["terrain_bins"].get<std::string>(), "equal_probability");
  EXPECT_EQ(equal["results"][0]["terrain_heights"].size(), 21u);
}

// The mesh chain is retired (docs/mfpt.md; git tag mfpt-mesh-chain): a config naming one of its keys
// is refused with an error that names the key. A disturbance the chain cannot represent (terrain
// slopes: a step's slope offset depends on the previous one's) is refused before anything is walked.
TEST(Measures, MfptRefusesRetiredKeysAndSlopedTerrain) {
  Config c = mfpt_config("compass_gait.yaml", 0.004, 7.0, 10.0);
  for (const char* key :
       {"robustness.mfpt.chain", "robustness.mfpt.mesh_dims", "robustness.mfpt.mesh", "robustness.mfpt.mesh_minor",
        "robustness.mfpt.mesh_sigmas", "robustness.mfpt.mesh_sigmas_minor", "robustness.mfpt.interpolation",
        "robustness.mfpt.projected_samples", "robustness.mfpt.reduction", "robustness.mfpt.fall_probability"}) {
    try {
      Config retired = c;
      retired.set_value(key, 1.0);
      ADD_FAILURE() << "accepted " << key;
    } catch (const ConfigError& err) {
      EXPECT_NE(std::string(err.what()).find(key), std::string::npos) << err.what();
    }
  }
  c.set_value("disturbance.terrain.slope_sd", 0.001);
  expect_mfpt_error_naming(c, "disturbance.terrain.slope_sd");
}

// The sampled chain's nodes come from a breadth-first exploration and refinement rounds, one sweep
// per generation: the same figure for any thread count, and a run stopped anywhere (as a kill would)
// and started again ends with the uninterrupted run's output.
TEST(Measures, MfptSampledChainIsDeterministicAndResumes) {
  Config c = mfpt_config("compass_gait.yaml", 0.004, 7.0, 20.0);
  c.set_value("robustness.mfpt.spacing", 0.5);
  c.set_value("robustness.mfpt.min_nodes", 0.0);
  c.set_value("robustness.mfpt.refine_rounds", 2.0);
  c.set_value("robustness.mfpt.max_steps", 200.0);
  const MeasureResult one = run_measure("mfpt", c, threads(1)), two = run_measure("mfpt", c, threads(2));
  const json& e = two.summary["results"][0];
  ASSERT_TRUE(e.contains("markov")) << e.dump();
  EXPECT_GT(e["sampled_generations"].get<long>(), 2);
  EXPECT_EQ(e["sampled_rounds"].size(), 3u);
  EXPECT_EQ(one.summary["results"].dump(), two.summary["results"].dump());
  const std::string dir = temp_dir("mfpt_sampled_resume");
  SweepOptions o = threads(2);
  o.journal = dir + "/mfpt";
  o.stop_after = 200;
  MeasureResult part = run_measure("mfpt", c, o);
  int runs = 1;
  for (; !part.complete && runs < 2000; ++runs) part = run_measure("mfpt", c, o);
  EXPECT_GT(runs, 2);  // it was stopped, more than once
  ASSERT_TRUE(part.complete);
  EXPECT_EQ(part.summary["results"].dump(), two.summary["results"].dump());
  EXPECT_EQ(dump_records(part), dump_records(two));
}

}  // namespace
