// Heel strike: biped3d_impact, CompassGait::impact and SimplestWalker::impact checked against the
// mechanics of a perfectly inelastic impulsive contact at the swing toe: angular momentum about the
// impact point (in the directions the model can rotate), the trailing leg's angular momentum about
// the hip, Carnot's kinetic energy loss, the relabelling geometry, the inverse map, and validity.
#include <gtest/gtest.h>

#include <ceres/jet.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>
#include <vector>

#include "stridemap/hybrid/biped3d_system.hpp"
#include "stridemap/hybrid/planar_systems.hpp"
#include "stridemap/model/biped3d.hpp"
#include "stridemap/model/biped3d_impact.hpp"
#include "stridemap/model/compass_gait.hpp"
#include "stridemap/model/simplest_walker.hpp"

using namespace stridemap;

namespace {

// Pre-impact configuration on the heel-strike guard: given roll q1 and stance pitch q2, the hip angle
// q3 that puts the swing toe on the ground ahead of the stance foot.
Eigen::Vector3d on_guard(const Biped3d& model, double q1, double q2, int sigma) {
  const Biped3dParams& p = model.params();
  const double C1 = std::cos(q1), S1 = std::sin(q1);
  // toe z = -S1 sigma l2 + C1 (l1 C2 - l3 C23) = 0
  const double C23 = (C1 * p.l1 * std::cos(q2) - S1 * sigma * p.l2) / (C1 * p.l3);
  const double q23 = -std::acos(C23);  // swing leg ahead of the hip: toe ahead
  return Eigen::Vector3d(q1, q2, q23 - q2);
}

struct PreImpact {
  Eigen::Vector3d q, qd;
  int sigma;
};

std::vector<PreImpact> guard_states(const Biped3d& model, unsigned seed, int n) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> q1(-0.15, 0.15), q2(0.12, 0.35), qd1(-0.8, 0.8), qd2(0.4, 1.5),
      qd3(-1.5, 1.0);
  std::vector<PreImpact> v;
  for (int i = 0; i < n; ++i) {
    const int sigma = (i % 2) ? -1 : 1;
    Eigen::Vector3d q;
    do {  // redraw when the rolled pelvis lifts the swing hip too high for the toe to reach ahead
      const double a = q1(rng), b = q2(rng);
      q = on_guard(model, a, b, sigma);
    } while (!(model.toe_forward(q, sigma) > 0.1));
    v.push_back({q, Eigen::Vector3d(qd1(rng), qd2(rng), qd3(rng)), sigma});
  }
  return v;
}

Biped3d table1(double slope = 0.0) { return Biped3d(Biped3dParams{}, slope); }

}  // namespace

// ------------------------------------------------------------------------------- biped3d

TEST(Biped3dImpact, GuardStatesHaveTheToeOnTheGroundAhead) {
  const Biped3d model = table1();
  for (const PreImpact& s : guard_states(model, 31, 20)) {
    EXPECT_NEAR(model.toe_height(s.q, s.sigma), 0.0, 1e-15);
    EXPECT_GT(model.toe_forward(s.q, s.sigma), 0.1);
  }
}

TEST(Biped3dImpact, AngularMomentumAboutImpactPointConservedInRollAndPitch) {
  for (double slope : {0.0, 0.05}) {
    const Biped3d model = table1(slope);
    for (const PreImpact& s : guard_states(model, 32, 30)) {
      const Biped3dImpactResult<double> r = biped3d_impact<double>(model, s.q, s.qd, s.sigma);
      EXPECT_EQ(r.side_plus, -s.sigma);
      const Eigen::Vector3d toe = model.points(s.q, s.sigma).toe;
      const Eigen::Vector3d Lm = model.angular_momentum(s.q, s.qd, s.sigma, toe);
      // after impact the positions are measured from the new stance foot (the old toe)
      const Eigen::Vector3d Lp =
          model.angular_momentum(r.q_plus, r.qd_plus, r.side_plus, Eigen::Vector3d::Zero());
      const Eigen::Vector3d ay(0.0, std::cos(s.q[0]), -std::sin(s.q[0]));  // rolled pitch axis
      EXPECT_NEAR(r.q_plus[0], s.q[0], 0.0);  // roll shared: the pitch axis is the same after impact
      const double scale = 1e-12 * Lm.norm();
      EXPECT_NEAR(Lp[0], Lm[0], scale) << "roll component";
      EXPECT_NEAR(Lp.dot(ay), Lm.dot(ay), scale) << "pitch component";
    }
  }
}

// The old stance leg receives impulses only at the hip, through a pitch joint about a_y: its angular
// momentum about the hip along a_y is unchanged (the 3D analogue of the compass gait's second law).
TEST(Biped3dImpact, TrailingLegAngularMomentumAboutHipConserved) {
  const Biped3dParams p;
  const Biped3d model = table1(0.02);
  for (const PreImpact& s : guard_states(model, 33, 30)) {
    const Biped3dImpactResult<double> r = biped3d_impact<double>(model, s.q, s.qd, s.sigma);
    const Biped3dPoints<double> bm = model.points(s.q, s.sigma), bp = model.points(r.q_plus, r.side_plus);
    const Eigen::Vector3d vm = model.point_jacobian(s.q, s.sigma, 0) * s.qd;                // old stance leg
    const Eigen::Vector3d vp = model.point_jacobian(r.q_plus, r.side_plus, 4) * r.qd_plus;  // = new swing leg
    const Eigen::Vector3d Lm = p.m1 * (bm.stance_leg - bm.hip).cross(vm);
    const Eigen::Vector3d Lp = p.m3 * (bp.swing_leg - bp.swing_hip).cross(vp);
    const Eigen::Vector3d ay(0.0, std::cos(s.q[0]), -std::sin(s.q[0]));
    EXPECT_NEAR(Lp.dot(ay), Lm.dot(ay), 1e-12 * (1.0 + Lm.norm()));
  }
}

// The relabelled configuration is the same body: positions from the new foot are the old ones
// shifted by the old toe, with the links swapped; the new swing toe is the old stance foot, on the
// ground.
TEST(Biped3dImpact, RelabellingDescribesTheSameBody) {
  const Biped3d model = table1(0.02);
  for (const PreImpact& s : guard_states(model, 34, 20)) {
    const Biped3dImpactResult<double> r = biped3d_impact<double>(model, s.q, s.qd, s.sigma);
    const Biped3dPoints<double> o = model.points(s.q, s.sigma), n = model.points(r.q_plus, r.side_plus);
    const Eigen::Vector3d t = o.toe;
    EXPECT_LE((n.stance_leg + t - o.swing_leg).norm(), 1e-14);
    EXPECT_LE((n.hip + t - o.swing_hip).norm(), 1e-14);
    EXPECT_LE((n.pelvis + t - o.pelvis).norm(), 1e-14);
    EXPECT_LE((n.swing_hip + t - o.hip).norm(), 1e-14);
    EXPECT_LE((n.swing_leg + t - o.stance_leg).norm(), 1e-14);
    EXPECT_LE((n.toe + t).norm(), 1e-14);
    EXPECT_NEAR(model.toe_height(r.q_plus, r.side_plus), 0.0, 1e-14);

    // Velocities just after impact: old labelling (foot velocity + J qd) = new labelling (J+ qd+).
    const Eigen::Vector3d pd = r.trailing_foot_velocity, qdo = r.qd_minus_old_stance;
    const int pairs[][2] = {{4, 0}, {3, 1}, {2, 2}, {1, 3}, {0, 4}};  // old point -> new point
    for (const auto& pr : pairs) {
      const Eigen::Vector3d vo = pd + model.point_jacobian(s.q, s.sigma, pr[0]) * qdo;
      const Eigen::Vector3d vn = model.point_jacobian(r.q_plus, r.side_plus, pr[1]) * r.qd_plus;
      EXPECT_LE((vo - vn).norm(), 1e-12 * (1.0 + vo.norm())) << "old point " << pr[0];
    }
    // the new stance foot (old toe) is at rest after impact
    EXPECT_LE((pd + model.point_jacobian(s.q, s.sigma, 5) * qdo).norm(), 1e-12);
    // and the old stance foot moves with the new swing toe
    EXPECT_LE((pd - model.point_jacobian(r.q_plus, r.side_plus, 5) * r.qd_plus).norm(), 1e-12);
  }
}

// Kinetic energy is lost, never gained, and the loss is Carnot's: the kinetic energy of the jump of
// the velocities. The impulse equals the jump of the linear momentum.
TEST(Biped3dImpact, KineticEnergyLossIsCarnotsAndImpulseIsMomentumJump) {
  const Biped3dParams p;
  for (double slope : {0.0, 0.05}) {
    const Biped3d model = table1(slope);
    for (const PreImpact& s : guard_states(model, 35, 30)) {
      const Biped3dImpactResult<double> r = biped3d_impact<double>(model, s.q, s.qd, s.sigma);
      const double Tm = model.kinetic_energy(s.q, s.qd, s.sigma);
      const double Tp = model.kinetic_energy(r.q_plus, r.qd_plus, r.side_plus);
      EXPECT_GT(Tm - Tp, 0.0);
      const Eigen::Vector3d dqd = r.qd_minus_old_stance - s.qd;
      double carnot = 0.0;
      const double masses[] = {p.m1, p.m2, p.m3};
      const int which[] = {0, 2, 4};
      for (int i = 0; i < 3; ++i) {
        const Eigen::Vector3d dv = r.trailing_foot_velocity + model.point_jacobian(s.q, s.sigma, which[i]) * dqd;
        carnot += 0.5 * masses[i] * dv.squaredNorm();
      }
      EXPECT_NEAR(Tm - Tp, carnot, 1e-12 * Tm);
      const Eigen::Vector3d vcm = model.com_velocity(s.q, s.qd, s.sigma);
      const Eigen::Vector3d vcp = model.com_velocity(r.q_plus, r.qd_plus, r.side_plus);
      EXPECT_LE((p.total_mass() * (vcp - vcm) - r.impulse).norm(), 1e-12 * (1.0 + r.impulse.norm()));
    }
  }
}

TEST(Biped3dImpact, InverseMapRecoversPreImpactRates) {
  const Biped3d model = table1(0.02);
  for (const PreImpact& s : guard_states(model, 36, 30)) {
    const Biped3dImpactResult<double> r = biped3d_impact<double>(model, s.q, s.qd, s.sigma);
    Eigen::Vector3d qm;
    const Eigen::Vector3d qdm = biped3d_inverse_impact(model, r.q_plus, r.qd_plus, r.side_plus, &qm);
    EXPECT_LE((qm - s.q).norm(), 1e-15);
    EXPECT_LE((qdm - s.qd).norm(), 1e-10 * (1.0 + s.qd.norm()));
  }
}

// Without a pelvis (l2 = 0) and without roll, biped3d's heel strike is the compass gait's: two
// independent derivations (extended-coordinate impulse solve vs angular-momentum balance).
TEST(Biped3dImpact, WithoutPelvisAndRollEqualsCompassGaitImpact) {
  Biped3dParams p;
  p.l2 = 0.0;
  for (double slope : {0.0, 0.05}) {
    const Biped3d model(p, slope);
    const CompassGait cg(CompassGaitParams{}, slope);
    std::mt19937 rng(37);
    std::uniform_real_distribution<double> q2(0.12, 0.35), qd2(0.4, 1.5), qd3(-1.5, 1.0);
    for (int i = 0; i < 20; ++i) {
      const int sigma = (i % 2) ? -1 : 1;
      const Eigen::Vector3d q = on_guard(model, 0.0, q2(rng), sigma);
      const Eigen::Vector3d qd(0.0, qd2(rng), qd3(rng));
      const Biped3dImpactResult<double> r = biped3d_impact<double>(model, q, qd, sigma);
      const CompassImpactResult c = cg.impact(q.tail<2>(), qd.tail<2>());
      EXPECT_NEAR(r.qd_plus[0], 0.0, 1e-13);
      EXPECT_LE((r.q_plus.tail<2>() - c.q_plus).norm(), 1e-15);
      EXPECT_LE((r.qd_plus.tail<2>() - c.qd_plus).norm(), 1e-12 * qd.norm());
      EXPECT_NEAR(r.impulse[0], c.impulse[0], 1e-11 * (1.0 + c.impulse.norm()));
      EXPECT_NEAR(r.impulse[2], c.impulse[1], 1e-11 * (1.0 + c.impulse.norm()));
    }
  }
}

// With the Table I pelvis (l2 = 0.3) and q1 = qd1 = 0 the two impacts differ, and the difference is the
// physics of the pelvis width, not a disagreement of the derivations: the toe hits the ground at
// y = sigma l2, so the pitching masses have angular momentum about the roll axis through the toe
// (L_x = sum m y v_z != 0), which the impact must conserve. The 3D walker therefore leaves the impact
// rolling (qd1+ != 0). The compass rates, padded with qd1+ = 0, satisfy the two pitch momentum laws
// of the 3D walker exactly but violate its roll law (the paper's "coupling from the roll motion at
// the collision").
TEST(Biped3dImpact, TableIWithoutRollCouplesRollAtImpact) {
  const Biped3dParams p;
  const Biped3d model = table1(0.0);
  const CompassGait cg(CompassGaitParams{}, 0.0);
  for (int sigma : {1, -1}) {
    const Eigen::Vector3d q = on_guard(model, 0.0, 0.19, sigma);
    const Eigen::Vector3d qd(0.0, 0.9, -0.5);
    const Biped3dImpactResult<double> r = biped3d_impact<double>(model, q, qd, sigma);
    const CompassImpactResult c = cg.impact(q.tail<2>(), qd.tail<2>());
    EXPECT_LE((r.q_plus.tail<2>() - c.q_plus).norm(), 1e-15);
    EXPECT_GT(std::abs(r.qd_plus[0]), 1e-2) << "the 3D walker leaves the impact rolling";
    EXPECT_GT((r.qd_plus.tail<2>() - c.qd_plus).norm(), 1e-3);

    const Eigen::Vector3d toe = model.points(q, sigma).toe;
    const Eigen::Vector3d Lm = model.angular_momentum(q, qd, sigma, toe);
    EXPECT_GT(std::abs(Lm[0]), 1e-2);  // the roll momentum about the toe that must be conserved
    const Eigen::Vector3d qdc(0.0, c.qd_plus[0], c.qd_plus[1]);
    const Eigen::Vector3d Lc = model.angular_momentum(r.q_plus, qdc, r.side_plus, Eigen::Vector3d::Zero());
    EXPECT_NEAR(Lc[1], Lm[1], 1e-12 * Lm.norm());  // pitch law holds for the compass rates
    const Biped3dPoints<double> bm = model.points(q, sigma), bp = model.points(r.q_plus, r.side_plus);
    const Eigen::Vector3d Hm = p.m1 * (bm.stance_leg - bm.hip).cross(model.point_jacobian(q, sigma, 0) * qd);
    const Eigen::Vector3d Hc =
        p.m3 * (bp.swing_leg - bp.swing_hip).cross(model.point_jacobian(r.q_plus, r.side_plus, 4) * qdc);
    EXPECT_NEAR(Hc[1], Hm[1], 1e-12 * (1.0 + Hm.norm()));  // trailing-leg law holds too
    EXPECT_GT(std::abs(Lc[0] - Lm[0]), 1e-2);               // ... but the roll law does not
  }
}

TEST(Biped3dImpact, UpwardMovingToeIsNotAValidImpact) {
  const Biped3dSystem sys(table1(0.0), Biped3dControl{}, FallLimits{});
  for (int sigma : {1, -1}) {
    const Eigen::Vector3d q = on_guard(sys.model(), 0.0, 0.19, sigma);
    const Eigen::Vector3d qd(0.2 * sigma, 0.9, -0.5);
    const double vz = (sys.model().point_jacobian(q, sigma, 5) * qd)[2];
    ASSERT_LT(vz, 0.0);  // toe coming down
    Biped3dSystem::State x;
    x << q, qd;
    const ImpactOutcome<6> down = sys.impact(x, Mode{sigma, true, false});
    EXPECT_TRUE(down.valid) << down.invalid_reason;
    EXPECT_GT(down.impulse[2], 0.0);
    EXPECT_GT(down.kinetic_energy_loss, 0.0);
    EXPECT_EQ(down.mode_plus.side, -sigma);
    EXPECT_NEAR(down.step_length, sys.model().toe_forward(q, sigma), 0.0);
    x << q, -qd;  // the same state moving backwards: toe going up
    const ImpactOutcome<6> up = sys.impact(x, Mode{sigma, true, false});
    EXPECT_FALSE(up.valid);
    EXPECT_LT(up.impulse[2], 0.0);
  }
}

// ----------------------------------------------------------------------------- compass gait

namespace {
struct Pre2 {
  Eigen::Vector2d q, qd;
};
std::vector<Pre2> compass_guard_states(unsigned seed, int n) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> th(0.1, 0.4), qd0(0.4, 1.6), qd1(-1.5, 1.5);
  std::vector<Pre2> v;
  for (int i = 0; i < n; ++i) {
    const double t = th(rng);
    v.push_back({Eigen::Vector2d(t, -2.0 * t), Eigen::Vector2d(qd0(rng), qd1(rng))});
  }
  return v;
}
}  // namespace

TEST(CompassGaitImpact, AngularMomentaConserved) {
  for (double slope : {0.0, 0.0523598775598}) {
    const CompassGait cg(CompassGaitParams{}, slope);
    for (const Pre2& s : compass_guard_states(41, 30)) {
      ASSERT_NEAR(cg.toe_height(s.q), 0.0, 1e-15);
      const CompassImpactResult r = cg.impact(s.q, s.qd);
      const CompassGait::Kinematics<double> k = cg.kinematics<double>(s.q);
      const double Lm = cg.angular_momentum(s.q, s.qd, k.toe);
      const double Lp = cg.angular_momentum(r.q_plus, r.qd_plus, Eigen::Vector2d::Zero());
      EXPECT_NEAR(Lp, Lm, 1e-12 * std::abs(Lm));
      const double Hm = cg.stance_leg_angular_momentum_about_hip(s.q, s.qd);
      const double Hp = cg.swing_leg_angular_momentum_about_hip(r.q_plus, r.qd_plus);
      EXPECT_NEAR(Hp, Hm, 1e-12 * (1.0 + std::abs(Hm)));
      // the templated rates used by the reset Jacobian are the same equations
      EXPECT_LE((cg.impact_rates<double>(s.q, s.qd) - r.qd_plus).norm(), 0.0);
    }
  }
}

TEST(CompassGaitImpact, RelabellingEnergyAndImpulse) {
  const CompassGaitParams p;
  const CompassGait cg(p, 0.0523598775598);
  for (const Pre2& s : compass_guard_states(42, 30)) {
    const CompassImpactResult r = cg.impact(s.q, s.qd);
    EXPECT_NEAR(cg.toe_height(r.q_plus), 0.0, 1e-15);  // the old stance foot is on the ground
    const CompassGait::Kinematics<double> o = cg.kinematics<double>(s.q), n = cg.kinematics<double>(r.q_plus);
    EXPECT_LE((n.toe + o.toe).norm(), 1e-15);  // new toe = old foot
    EXPECT_LE((n.hip + o.toe - o.hip).norm(), 1e-15);
    EXPECT_LE((n.stance + o.toe - o.swing).norm(), 1e-15);
    EXPECT_LE((n.swing + o.toe - o.stance).norm(), 1e-15);
    // Carnot: energy lost = kinetic energy of the velocity jumps (old stance mass = new swing mass)
    const Eigen::Vector2d dv_hip = n.Jh * r.qd_plus - o.Jh * s.qd;
    const Eigen::Vector2d dv_a = n.Jw * r.qd_plus - o.Js * s.qd;  // old stance mass
    const Eigen::Vector2d dv_b = n.Js * r.qd_plus - o.Jw * s.qd;  // old swing mass
    const double carnot = 0.5 * (p.mh * dv_hip.squaredNorm() + p.m * dv_a.squaredNorm() + p.m * dv_b.squaredNorm());
    const double Tm = cg.kinetic_energy(s.q, s.qd), Tp = cg.kinetic_energy(r.q_plus, r.qd_plus);
    EXPECT_GT(Tm - Tp, 0.0);
    EXPECT_NEAR(Tm - Tp, carnot, 1e-12 * Tm);
    // impulse = jump of the linear momentum
    const Eigen::Vector2d P =
        p.mh * dv_hip + p.m * dv_a + p.m * dv_b;
    EXPECT_LE((P - r.impulse).norm(), 1e-12 * (1.0 + P.norm()));
    EXPECT_LE((r.trailing_foot_velocity - n.Jt * r.qd_plus).norm(), 0.0);
  }
}

TEST(CompassGaitImpact, UpwardMovingToeIsNotAValidImpact) {
  const CompassGaitSystem sys(CompassGait(CompassGaitParams{}, 0.0523598775598), FallLimits{});
  // pre-impact state of the 3 degree limit cycle (approximately)
  const Eigen::Vector2d q(0.271029, -0.542058), qd(1.4942, 0.311474);
  const CompassGait::Kinematics<double> k = sys.model().kinematics<double>(q);
  ASSERT_LT((k.Jt * qd)[1], 0.0);
  CompassGaitSystem::State x;
  x << q, qd;
  const ImpactOutcome<4> down = sys.impact(x, Mode{});
  EXPECT_TRUE(down.valid) << down.invalid_reason;
  EXPECT_GT(down.impulse[1], 0.0);
  EXPECT_GT(down.kinetic_energy_loss, 0.0);
  x << q, -qd;
  ASSERT_GT((k.Jt * -qd)[1], 0.0);
  const ImpactOutcome<4> up = sys.impact(x, Mode{});
  EXPECT_FALSE(up.valid);
}

// ---------------------------------------------------------------------------- simplest walker

// Garcia's impact is the small-foot-mass limit of the compass gait's (a = 0, b = l = 1, M = 1).
TEST(SimplestWalkerImpact, IsTheSmallFootMassLimitOfTheCompassGait) {
  const double beta = 1e-9;  // the differences are O(beta): about 2 beta for these states
  CompassGaitParams p;
  p.m = beta;
  p.mh = 1.0;
  p.a = 0.0;
  p.b = 1.0;
  p.g = 1.0;
  const CompassGait cg(p, 0.009);
  const SimplestWalker sw(0.009);
  std::mt19937 rng(43);
  std::uniform_real_distribution<double> th(-0.35, -0.05), thd(-0.6, -0.05), phd(-1.0, 1.0);
  for (int i = 0; i < 25; ++i) {
    const double t = th(rng);
    const Eigen::Vector4d xm(t, 2.0 * t, thd(rng), phd(rng));
    Eigen::Vector4d xp;
    sw.impact<double>(xm, xp);
    const CompassImpactResult r = cg.impact(Eigen::Vector2d(-xm[0], xm[1]), Eigen::Vector2d(-xm[2], xm[3]));
    EXPECT_NEAR(xp[0], -r.q_plus[0], 1e-15);
    EXPECT_NEAR(xp[1], r.q_plus[1], 1e-15);
    EXPECT_NEAR(xp[2], -r.qd_plus[0], 10.0 * beta);
    EXPECT_NEAR(xp[3], r.qd_plus[1], 10.0 * beta);
  }
}

// Hip point mass on massless legs: the impulse on the hip is along the new leg, the hip's angular
// momentum about the new foot is conserved, and the hip then moves perpendicular to the new leg.
TEST(SimplestWalkerImpact, HipMomentumAndImpulseAlongTheNewLeg) {
  const SimplestWalker sw(0.009);
  std::mt19937 rng(44);
  std::uniform_real_distribution<double> th(-0.35, -0.05), thd(-0.6, -0.05), phd(-1.0, 1.0);
  for (int i = 0; i < 25; ++i) {
    const double t = th(rng);
    const Eigen::Vector4d xm(t, 2.0 * t, thd(rng), phd(rng));
    Eigen::Vector4d xp;
    sw.impact<double>(xm, xp);
    EXPECT_NEAR(sw.toe_height(Eigen::Vector2d(xp[0], xp[1])), 0.0, 1e-15);
    // hip relative to a foot at stance angle theta: (-sin theta, cos theta); velocity its derivative
    auto vel = [](double th_, double thd_) { return Eigen::Vector2d(-std::cos(th_) * thd_, -std::sin(th_) * thd_); };
    const Eigen::Vector2d vm = vel(xm[0], xm[2]), vp = vel(xp[0], xp[2]);
    const Eigen::Vector2d e_new(-std::sin(xp[0]), std::cos(xp[0]));  // new foot -> hip
    const Eigen::Vector2d e_old(-std::sin(xm[0]), std::cos(xm[0]));  // old foot -> hip
    auto cross = [](const Eigen::Vector2d& r, const Eigen::Vector2d& v) { return r[1] * v[0] - r[0] * v[1]; };
    EXPECT_NEAR(cross(e_new, vp), cross(e_new, vm), 1e-15);  // angular momentum about the new foot
    EXPECT_NEAR(vp.dot(e_new), 0.0, 1e-15);                   // new stance leg does not stretch
    double P, lift;
    sw.impact_validity(xm, P, lift);
    EXPECT_LE((vp - vm - P * e_new).norm(), 1e-15);  // impulse along the new leg
    EXPECT_GT(P, 0.0);
    EXPECT_NEAR(lift, vp.dot(e_old), 1e-15);  // hip leaves the old foot at this rate
    EXPECT_GT(0.5 * xm[2] * xm[2] - 0.5 * xp[2] * xp[2], 0.0);
  }
}

TEST(SimplestWalkerImpact, BackwardMotionIsNotAValidImpact) {
  FallLimits f;
  const SimplestWalkerSystem sys(SimplestWalker(0.009), f);
  SimplestWalkerSystem::State x(-0.2, -0.4, -0.2, -0.01);
  EXPECT_TRUE(sys.impact(x, Mode{}).valid);
  x[2] = 0.2;  // hip moving backwards
  EXPECT_FALSE(sys.impact(x, Mode{}).valid);
}

// The reset Jacobian by automatic differentiation equals the impact's own linear map in the rates
// (qd+ = A(q) qd-, A from unit rates in double), at states with qd3 = 0 exactly (the hip locked).
// Regression: Eigen's LU on Jets dropped the qd3 column's derivative at the second of these states
// (a value exactly 0.0 with a nonzero derivative is skipped; model/dense_solve.hpp).
TEST(Biped3dImpact, ResetJacobianIsTheImpactMatrixWhenTheHipIsLocked) {
  using Jet = ceres::Jet<double, 6>;
  const Biped3dSystem sys(table1(), Biped3dControl{}, FallLimits{});
  Eigen::Matrix<double, 6, 1> a, b;
  a << -0.00084734554795272356, 0.19134132100723597, -0.38134132092499029, 0.66292887620684693, 1.0159091368695179, 0;
  b << -0.00084734554797502928, 0.1913413210072509, -0.38134132092499029, 0.66292887592861161, 1.0159091368695634, 0;
  for (const auto& x : {a, b}) {
    Eigen::Matrix<Jet, 6, 1> xj;
    for (int i = 0; i < 6; ++i) xj[i] = Jet(x[i], i);
    Mode m;
    m.armed = m.locked = true;
    const Eigen::Matrix<Jet, 6, 1> y = sys.reset<Jet>(xj, m);
    Eigen::Matrix3d A;
    for (int j = 0; j < 3; ++j)
      A.col(j) = biped3d_impact<double>(sys.model(), x.head<3>(), Eigen::Vector3d::Unit(j), 1).qd_plus;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) EXPECT_NEAR(y[3 + i].v[3 + j], A(i, j), 1e-13) << "d qd+" << i << " / d qd-" << j;
  }
}
