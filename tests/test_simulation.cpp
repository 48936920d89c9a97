// Hybrid simulation: energy conservation of the passive swing, pitch-energy conservation under the
// decoupling control, left/right mirror symmetry, decoupled pitch accelerations = compass gait, and
// the known passive behaviours (3D passive walker falls; compass gait and simplest walker walk).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <random>
#include <string>

#include "stridemap/config/config.hpp"
#include "stridemap/scenario/scenario.hpp"
#include "stridemap/hybrid/biped3d_system.hpp"
#include "stridemap/hybrid/planar_systems.hpp"
#include "stridemap/hybrid/simulator.hpp"
#include "stridemap/hybrid/walk.hpp"

using namespace stridemap;

namespace {

IntegratorOptions tight() {
  IntegratorOptions o;
  o.rtol = 1e-12;
  o.atol = 1e-12;
  return o;
}

int column(const TrajectoryRecorder& rec, const std::string& name) {
  const auto it = std::find(rec.columns.begin(), rec.columns.end(), name);
  EXPECT_NE(it, rec.columns.end()) << "no column " << name;
  return static_cast<int>(it - rec.columns.begin());
}

// Largest |c(t) - c(0)| / |c(0)| over the rows of step 0.
double relative_drift(const TrajectoryRecorder& rec, const std::string& name) {
  const int k = column(rec, name), ks = column(rec, "step");
  const double c0 = rec.rows.front()[k];
  double d = 0.0;
  for (const auto& r : rec.rows)
    if (r[ks] == 0.0) d = std::max(d, std::abs(r[k] - c0) / std::abs(c0));
  return d;
}

double range(const TrajectoryRecorder& rec, const std::string& name) {
  const int k = column(rec, name);
  double lo = 1e300, hi = -1e300;
  for (const auto& r : rec.rows) {
    lo = std::min(lo, r[k]);
    hi = std::max(hi, r[k]);
  }
  return hi - lo;
}

Biped3dSystem::State paper_state() {
  Biped3dSystem::State x;
  x << 0.0, -0.19, 0.38, -0.51, 0.86, -0.4;
  return x;
}

Biped3dSystem passive3d(double slope) { return Biped3dSystem(Biped3d(Biped3dParams{}, slope), Biped3dControl{}, FallLimits{}); }

}  // namespace

// ------------------------------------------------------------ energy along the passive swing

TEST(PassiveSwing, Biped3dConservesEnergy) {
  HybridSimulator<Biped3dSystem> sim(passive3d(0.02), tight());
  TrajectoryRecorder rec;
  rec.dt = 0.01;
  const StepResult<6> s = sim.step(paper_state(), Mode{1, false, false}, false, &rec);
  ASSERT_GT(s.duration, 0.2) << outcome_name(s.outcome) << " " << s.detail;
  ASSERT_GT(rec.rows.size(), 20u);
  // the energy channel is kinetic + potential energy
  const int ke = column(rec, "energy"), kq = column(rec, "q1");
  for (const auto& r : rec.rows) {
    const Eigen::Vector3d q(r[kq], r[kq + 1], r[kq + 2]), qd(r[kq + 3], r[kq + 4], r[kq + 5]);
    const Biped3d& m = sim.system().model();
    EXPECT_NEAR(r[ke], m.kinetic_energy(q, qd, 1) + m.potential_energy(q, 1), 1e-12 * std::abs(r[ke]));
  }
  EXPECT_LT(relative_drift(rec, "energy"), 1e-9);
  EXPECT_GT(range(rec, "q1"), 1e-2);  // it really moves in 3D
}

TEST(PassiveSwing, CompassGaitConservesEnergy) {
  HybridSimulator<CompassGaitSystem> sim(CompassGaitSystem(CompassGait(CompassGaitParams{}, 0.0523598775598), FallLimits{}),
                                         tight());
  TrajectoryRecorder rec;
  rec.dt = 0.01;
  CompassGaitSystem::State x0;
  x0 << -0.271029, 0.542057, 1.092384, -0.715010;
  const StepResult<4> s = sim.step(x0, Mode{}, false, &rec);
  ASSERT_EQ(s.outcome, Outcome::kWalking) << s.detail;
  ASSERT_GT(rec.rows.size(), 20u);
  EXPECT_LT(relative_drift(rec, "energy"), 1e-9);
  // the whole step: energy conserved up to heel strike, then the reported impact loss
  const CompassGait& m = sim.system().model();
  auto E = [&](const Eigen::Vector4d& x) {
    return m.kinetic_energy<double>(x.head<2>(), x.tail<2>()) + m.potential_energy<double>(x.head<2>());
  };
  EXPECT_NEAR(E(s.x_minus), E(x0), 1e-9 * std::abs(E(x0)));
  EXPECT_NEAR(m.kinetic_energy<double>(s.x_minus.head<2>(), s.x_minus.tail<2>()) -
                  m.kinetic_energy<double>(s.x_plus.head<2>(), s.x_plus.tail<2>()),
              s.kinetic_energy_loss, 1e-12);
  EXPECT_GT(s.kinetic_energy_loss, 0.0);
  EXPECT_NEAR(m.toe_height(s.x_minus.head<2>()), 0.0, 1e-10);
}

TEST(PassiveSwing, SimplestWalkerConservesEnergy) {
  FallLimits f;
  f.max_step_time = 20.0;
  HybridSimulator<SimplestWalkerSystem> sim(SimplestWalkerSystem(SimplestWalker(0.009), f), tight());
  TrajectoryRecorder rec;
  rec.dt = 0.02;
  const SimplestWalkerSystem::State x0(0.2003109, 0.4006218, -0.1998325, -0.0158);
  const StepResult<4> s = sim.step(x0, Mode{}, false, &rec);
  ASSERT_EQ(s.outcome, Outcome::kWalking) << s.detail;
  ASSERT_GT(rec.rows.size(), 50u);
  EXPECT_LT(relative_drift(rec, "energy"), 1e-9);
  EXPECT_NEAR(s.x_minus[1] - 2.0 * s.x_minus[0], 0.0, 1e-10);  // ended on the heel-strike guard
}

// With tau_dcp + tau_g the pitch motion is the compass gait's: its energy is conserved while the
// roll is free to move.
TEST(PassiveSwing, DecouplingAndGravityConservePitchEnergy) {
  Biped3dControl ctl;
  ctl.decoupling = true;
  ctl.gravity = true;
  for (double slope : {0.0, 0.02}) {
    HybridSimulator<Biped3dSystem> sim(Biped3dSystem(Biped3d(Biped3dParams{}, slope), ctl, FallLimits{}), tight());
    TrajectoryRecorder rec;
    rec.dt = 0.01;
    const StepResult<6> s = sim.step(paper_state(), Mode{1, false, false}, false, &rec);
    ASSERT_GT(rec.rows.size(), 20u) << outcome_name(s.outcome) << " " << s.detail;
    EXPECT_LT(relative_drift(rec, "pitch_energy"), 1e-9) << "slope " << slope;
    EXPECT_GT(range(rec, "q1"), 1e-2);
    // the control does work on the roll: the full 3D energy is not conserved
    EXPECT_GT(relative_drift(rec, "energy"), 1e-6);
  }
}

// ---------------------------------------------------------------------- mirror symmetry

TEST(Simulation, LeftSupportStepIsMirrorOfRightSupportStep) {
  HybridSimulator<Biped3dSystem> sim(passive3d(0.02), tight());
  const Biped3dSystem::State x = paper_state();
  const StepResult<6> r = sim.step(x, Mode{1, false, false});
  const StepResult<6> l = sim.step(Biped3dSystem::mirror(x), Mode{-1, false, false});
  ASSERT_EQ(r.outcome, l.outcome);
  EXPECT_NEAR(r.duration, l.duration, 1e-9);
  EXPECT_LE((Biped3dSystem::mirror(l.x_minus) - r.x_minus).norm(), 1e-9);
  ASSERT_EQ(r.outcome, Outcome::kWalking) << r.detail;
  EXPECT_EQ(r.mode_plus.side, -1);
  EXPECT_EQ(l.mode_plus.side, 1);
  EXPECT_LE((Biped3dSystem::mirror(l.x_plus) - r.x_plus).norm(), 1e-9);
  EXPECT_GT(std::abs(r.x_plus[0]) + std::abs(r.x_plus[3]), 1e-3);  // the mirror is not trivial
}

// --------------------------------------------- decoupled pitch accelerations = compass gait

TEST(Simulation, DecoupledPitchAccelerationsEqualCompassGait) {
  Biped3dControl ctl;
  ctl.decoupling = true;
  ctl.gravity = true;
  std::mt19937 rng(51);
  std::uniform_real_distribution<double> q1(-0.4, 0.4), q2(-0.6, 0.6), q3(-1.2, 1.2), qd(-2.0, 2.0);
  for (double slope : {0.0, 0.05}) {
    const Biped3dSystem sys(Biped3d(Biped3dParams{}, slope), ctl, FallLimits{});
    const CompassGait cg(CompassGaitParams{}, slope);
    for (int sigma : {1, -1})
      for (int i = 0; i < 25; ++i) {
        const Eigen::Vector2d q(q2(rng), q3(rng)), v(qd(rng), qd(rng));
        const Eigen::Vector2d acc = cg.mass_matrix(q).inverse() * (-cg.coriolis(q, v) * v - cg.gravity(q));
        // roll held at zero, then any roll: the pitch motion does not see it
        for (bool roll : {false, true}) {
          Biped3dSystem::State x, xd;
          x << (roll ? q1(rng) : 0.0), q, (roll ? qd(rng) : 0.0), v;
          sys.rhs<double>(0.0, x, Mode{sigma, false, false}, xd);
          EXPECT_LE((xd.tail<2>() - acc).cwiseAbs().maxCoeff(), 1e-12 * (1.0 + acc.cwiseAbs().maxCoeff()))
              << "slope " << slope << " sigma " << sigma << " roll " << roll;
          EXPECT_LE((xd.head<3>() - x.tail<3>()).norm(), 0.0);
        }
      }
  }
}

// Without the decoupling, a rolling biped3d's pitch accelerations differ from the compass gait's
// (the coupling the control removes is real).
TEST(Simulation, PassivePitchAccelerationsFeelTheRoll) {
  const Biped3dSystem sys = passive3d(0.0);
  const CompassGait cg(CompassGaitParams{}, 0.0);
  Biped3dSystem::State x, xd;
  x << 0.2, 0.15, -0.3, -0.5, 0.9, -0.4;
  sys.rhs<double>(0.0, x, Mode{1, false, false}, xd);
  const Eigen::Vector2d q = x.segment<2>(1), v = x.tail<2>();
  const Eigen::Vector2d acc = cg.mass_matrix(q).inverse() * (-cg.coriolis(q, v) * v - cg.gravity(q));
  EXPECT_GT((xd.tail<2>() - acc).cwiseAbs().maxCoeff(), 1e-2);
}

// ---------------------------------------------------------------------- known passive gaits

TEST(Simulation, Passive3dWalkerFallsWithin20Steps) {
  Biped3dSystem sys = passive3d(0.02);
  Biped3dSystem::State x0 = paper_state();
  Mode m0{1, false, false};
  std::ifstream probe(std::string(STRIDEMAP_SOURCE_DIR) + "/data/passive_3d.yaml");
  if (probe) {
    const Scenario sc = build_scenario(Config::from_file(std::string(STRIDEMAP_SOURCE_DIR) + "/data/passive_3d.yaml"));
    ASSERT_EQ(sc.model_type, "biped3d");
    sys = std::get<Biped3dSystem>(sc.system);
    x0 = sc.x0;
    m0 = sc.mode0;
    EXPECT_FALSE(sys.control().any());
  }
  HybridSimulator<Biped3dSystem> sim(sys, IntegratorOptions{});
  const WalkResult<6> w = walk(sim, x0, m0, 20);
  EXPECT_NE(w.outcome, Outcome::kWalking);
  EXPECT_LT(w.steps_completed, 20);
  EXPECT_TRUE(w.outcome == Outcome::kHipTooLow || w.outcome == Outcome::kRollLimit ||
              w.outcome == Outcome::kNoHeelStrike || w.outcome == Outcome::kInvalidImpact)
      << outcome_name(w.outcome) << ": " << w.detail;
  EXPECT_FALSE(w.detail.empty());
}

TEST(Simulation, CompassGaitWalksAStablePeriodOneGait) {
  HybridSimulator<CompassGaitSystem> sim(CompassGaitSystem(CompassGait(CompassGaitParams{}, 0.0523598775598), FallLimits{}),
                                         IntegratorOptions{});
  CompassGaitSystem::State x0;
  x0 << -0.271029, 0.542057, 1.092384, -0.715010;
  const WalkResult<4> w = walk(sim, x0, Mode{}, 30);
  ASSERT_EQ(w.outcome, Outcome::kWalking) << w.detail;
  ASSERT_EQ(w.steps_completed, 30);
  EXPECT_LT((w.steps[29].x_plus - w.steps[28].x_plus).norm(), 1e-5);
  // each step is a real step: heel strike ahead, energy lost at impact, same duration
  for (const auto& s : w.steps) {
    EXPECT_GT(s.step_length, 0.3);
    EXPECT_GT(s.kinetic_energy_loss, 0.0);
  }
  EXPECT_NEAR(w.steps[29].duration, w.steps[28].duration, 1e-5);
}

TEST(Simulation, SimplestWalkerWalksFromGarciasFixedPoint) {
  FallLimits f;
  f.max_step_time = 20.0;
  HybridSimulator<SimplestWalkerSystem> sim(SimplestWalkerSystem(SimplestWalker(0.009), f), IntegratorOptions{});
  const SimplestWalkerSystem::State x0(0.2003109, 0.4006218, -0.1998325, -0.0158);
  const WalkResult<4> w = walk(sim, x0, Mode{}, 20);
  ASSERT_EQ(w.outcome, Outcome::kWalking) << w.detail;
  EXPECT_EQ(w.steps_completed, 20);
  // it is (close to) a fixed point: the first step returns near the start (7 printed digits)
  EXPECT_LT((w.steps[0].x_plus - x0).norm(), 1e-4);
  EXPECT_GT(w.steps[0].duration, 3.0);  // Garcia's period ~ 3.8 sqrt(l/g)
  EXPECT_LT(w.steps[0].duration, 4.5);
}
