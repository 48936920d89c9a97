// Compass gait and simplest walker: Lagrangian terms against calculus, the compass gait against the
// pitch block of biped3d (decoupled pitch dynamics = planar walker), and the simplest walker as the
// m/M -> 0 limit of the compass gait (Garcia et al. 1998).
#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>
#include <vector>

#include "stridemap/model/biped3d.hpp"
#include "stridemap/model/compass_gait.hpp"
#include "stridemap/model/simplest_walker.hpp"

using namespace stridemap;

namespace {

using J2 = ceres::Jet<double, 2>;
using J1 = ceres::Jet<double, 1>;

Vec2T<J2> seed2(const Eigen::Vector2d& q) { return Vec2T<J2>(J2(q[0], 0), J2(q[1], 1)); }
Vec2T<J1> seed_dir(const Eigen::Vector2d& q, const Eigen::Vector2d& d) {
  Vec2T<J1> r{J1(q[0]), J1(q[1])};
  r[0].v[0] = d[0];
  r[1].v[0] = d[1];
  return r;
}
Eigen::Matrix2d jac2(const Vec2T<J2>& r) {
  Eigen::Matrix2d J;
  for (int i = 0; i < 2; ++i) J.row(i) = r[i].v.transpose();
  return J;
}

struct State2 {
  Eigen::Vector2d q, qd;
};
std::vector<State2> random_states(unsigned seed, int n) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> q0(-0.6, 0.6), q1(-1.2, 1.2), qd(-2.0, 2.0);
  std::vector<State2> s;
  for (int i = 0; i < n; ++i)
    s.push_back({Eigen::Vector2d(q0(rng), q1(rng)), Eigen::Vector2d(qd(rng), qd(rng))});
  return s;
}

double max_abs(const Eigen::MatrixXd& A) { return A.cwiseAbs().maxCoeff(); }

CompassGait compass(double slope) { return CompassGait(CompassGaitParams{}, slope); }

}  // namespace

// ---------------------------------------------------------------- compass gait alone

TEST(CompassGait, MassMatrixEqualsSumOfPointMassJacobians) {
  const CompassGaitParams p;
  for (double slope : {0.0, 0.0523598775598}) {
    const CompassGait cg = compass(slope);
    for (const State2& s : random_states(21, 25)) {
      Vec2T<J2> st, hip, sw, toe;
      cg.points(seed2(s.q), st, hip, sw, toe);
      const Eigen::Matrix2d Js = jac2(st), Jh = jac2(hip), Jw = jac2(sw), Jt = jac2(toe);
      const Eigen::Matrix2d Mref = p.m * Js.transpose() * Js + p.mh * Jh.transpose() * Jh + p.m * Jw.transpose() * Jw;
      const Eigen::Matrix2d M = cg.mass_matrix(s.q);
      EXPECT_LE(max_abs(M - Mref), 1e-13 * max_abs(Mref));
      EXPECT_GT(M.determinant(), 0.0);
      EXPECT_GT(M(0, 0), 0.0);
      // the hand-written kinematic Jacobians are the derivatives of the positions
      const CompassGait::Kinematics<double> k = cg.kinematics<double>(s.q);
      EXPECT_LE(max_abs(k.Js - Js), 1e-15);
      EXPECT_LE(max_abs(k.Jh - Jh), 1e-15);
      EXPECT_LE(max_abs(k.Jw - Jw), 1e-15);
      EXPECT_LE(max_abs(k.Jt - Jt), 1e-15);
      EXPECT_NEAR(cg.toe_height(s.q), toe[1].a, 1e-15);
      EXPECT_NEAR(cg.toe_forward(s.q), toe[0].a, 1e-15);
      EXPECT_NEAR((Eigen::Vector2d(hip[0].a, hip[1].a) - Eigen::Vector2d(toe[0].a, toe[1].a)).norm(),
                  p.leg_length(), 1e-15);
    }
  }
}

TEST(CompassGait, GravityIsGradientOfPotential) {
  for (double slope : {0.0, 0.0523598775598}) {
    const CompassGait cg = compass(slope);
    for (const State2& s : random_states(22, 25)) {
      const J2 V = cg.potential_energy(seed2(s.q));
      EXPECT_LE((cg.gravity(s.q) - V.v).cwiseAbs().maxCoeff(), 1e-12 * (1.0 + V.v.cwiseAbs().maxCoeff()));
    }
  }
}

TEST(CompassGait, CoriolisIsChristoffelAndSatisfiesEulerLagrange) {
  const CompassGait cg = compass(0.0);
  for (const State2& s : random_states(23, 25)) {
    const Mat2T<J1> Mj = cg.mass_matrix(seed_dir(s.q, s.qd));
    Eigen::Matrix2d Mdot;
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j) Mdot(i, j) = Mj(i, j).v[0];
    const Eigen::Matrix2d C = cg.coriolis(s.q, s.qd);
    const Eigen::Matrix2d N = Mdot - 2.0 * C;
    EXPECT_LE(max_abs(N + N.transpose()), 1e-13 * (1.0 + max_abs(Mdot)));
    const J2 T = cg.kinetic_energy(seed2(s.q), Vec2T<J2>(s.qd.cast<J2>()));
    const Eigen::Vector2d ref = Mdot * s.qd - T.v;
    EXPECT_LE((C * s.qd - ref).cwiseAbs().maxCoeff(), 1e-13 * (1.0 + ref.cwiseAbs().maxCoeff()));
  }
}

TEST(CompassGait, KineticEnergyAndAngularMomentum) {
  const CompassGaitParams p;
  const CompassGait cg = compass(0.0);
  for (const State2& s : random_states(24, 25)) {
    const CompassGait::Kinematics<double> k = cg.kinematics<double>(s.q);
    const double T = 0.5 * (p.m * (k.Js * s.qd).squaredNorm() + p.mh * (k.Jh * s.qd).squaredNorm() +
                            p.m * (k.Jw * s.qd).squaredNorm());
    EXPECT_NEAR(cg.kinetic_energy(s.q, s.qd), T, 1e-13 * T);
    // q0 rotates everything about the stance foot: its generalised momentum is L about the foot
    // (planar_cross is positive for forward rotation, the sense of q0).
    const Eigen::Vector2d pm = cg.mass_matrix(s.q) * s.qd;
    EXPECT_NEAR(pm[0], cg.angular_momentum(s.q, s.qd, Eigen::Vector2d::Zero()), 1e-13 * (1.0 + std::abs(pm[0])));
    // q1 rotates the swing leg alone about the hip: its generalised momentum is the swing leg's
    // angular momentum about the hip, v . dr/dq1 = planar_cross(r - r_hip, v).
    EXPECT_NEAR(pm[1], cg.swing_leg_angular_momentum_about_hip(s.q, s.qd), 1e-13 * (1.0 + std::abs(pm[1])));
  }
}

// ------------------------------------- decoupled pitch dynamics of biped3d = compass gait

TEST(PitchDynamics, Biped3dPitchBlockEqualsCompassGait) {
  std::mt19937 rng(25);
  std::uniform_real_distribution<double> q1(-0.4, 0.4), qd(-2.0, 2.0);
  for (double slope : {0.0, 0.05}) {
    const Biped3d b3(Biped3dParams{}, slope);
    const CompassGait cg(CompassGaitParams{}, slope);  // m = 5, mh = 10, a = b = 0.5
    for (int sigma : {1, -1})
      for (const State2& s : random_states(26, 25)) {
        const Eigen::Vector3d q0(0.0, s.q[0], s.q[1]);
        // M does not depend on q1: the pitch block is the compass gait's for any roll
        const Eigen::Vector3d qr(q1(rng), s.q[0], s.q[1]);
        const Eigen::Matrix2d Mc = cg.mass_matrix(s.q);
        EXPECT_LE(max_abs(b3.mass_matrix(q0, sigma).bottomRightCorner<2, 2>() - Mc), 1e-13);
        EXPECT_LE(max_abs(b3.mass_matrix(qr, sigma).bottomRightCorner<2, 2>() - Mc), 1e-13);
        // gravity at q1 = 0
        EXPECT_LE((b3.gravity(q0, sigma).tail<2>() - cg.gravity(s.q)).cwiseAbs().maxCoeff(), 1e-12);
        // Christoffel C with qd1 = 0
        const Eigen::Vector3d qd0(0.0, s.qd[0], s.qd[1]);
        const Eigen::Matrix3d C3 = b3.coriolis(q0, qd0, sigma);
        const Eigen::Matrix2d Cc = cg.coriolis(s.q, s.qd);
        EXPECT_LE(max_abs(C3.bottomRightCorner<2, 2>() - Cc), 1e-13);
        EXPECT_LE(((C3 * qd0).tail<2>() - Cc * s.qd).cwiseAbs().maxCoeff(), 1e-13);
        // pitch energy of biped3d = compass gait energy
        const Eigen::Vector3d qdr(qd(rng), s.qd[0], s.qd[1]);
        const double Ec = cg.kinetic_energy(s.q, s.qd) + cg.potential_energy(s.q);
        EXPECT_NEAR(b3.pitch_energy(qr, qdr, sigma), Ec, 1e-12 * (1.0 + std::abs(Ec)));
        // and with q1 = qd1 = 0 the full 3D energy is the compass gait's
        const double E3 = b3.kinetic_energy(q0, qd0, sigma) + b3.potential_energy(q0, sigma);
        EXPECT_NEAR(E3, Ec, 1e-12 * (1.0 + std::abs(Ec)));
      }
  }
}

// ------------------------------------------------------------------- simplest walker

// Garcia's equations are the leading order in beta = m/M of the compass gait with the leg masses at
// the feet (a = 0, b = l = 1), g = l = 1, M = 1, under theta = -q0, phi = q1.
TEST(SimplestWalker, IsTheSmallFootMassLimitOfTheCompassGait) {
  const double gamma = 0.009, beta = 1e-9;
  CompassGaitParams p;
  p.m = beta;
  p.mh = 1.0;
  p.a = 0.0;
  p.b = 1.0;
  p.g = 1.0;
  const CompassGait cg(p, gamma);
  const SimplestWalker sw(gamma);
  std::mt19937 rng(27);
  std::uniform_real_distribution<double> th(-0.4, 0.4), ph(-0.8, 0.8), rate(-1.0, 1.0);
  for (int i = 0; i < 25; ++i) {
    const Eigen::Vector2d q(th(rng), ph(rng)), qd(rate(rng), rate(rng));
    const Eigen::Vector2d qa = sw.acceleration<double>(q, qd);
    const Eigen::Vector2d qc(-q[0], q[1]), qdc(-qd[0], qd[1]);
    const Eigen::Vector2d acc = cg.mass_matrix(qc).inverse() * (-cg.coriolis(qc, qdc) * qdc - cg.gravity(qc));
    // the O(beta) correction is below 10 beta for these bounded states
    EXPECT_NEAR(qa[0], -acc[0], 10.0 * beta);
    EXPECT_NEAR(qa[1], acc[1], 10.0 * beta);
    // geometry: same toe
    EXPECT_NEAR(sw.toe_height(q), cg.toe_height(qc), 1e-15);
    EXPECT_NEAR(sw.toe_forward(q), cg.toe_forward(qc), 1e-15);
    // the energy of Garcia's model is the compass gait's energy per unit hip mass, to O(beta)
    EXPECT_NEAR(sw.energy(q, qd), cg.kinetic_energy(qc, qdc) + cg.potential_energy(qc), 10.0 * beta);
  }
}

TEST(SimplestWalker, EnergyIsConservedByTheVectorField) {
  // dE/dt = theta' theta'' - sin(theta - gamma) theta' = 0 for the field of Garcia's eq. (3)
  const SimplestWalker sw(0.009);
  std::mt19937 rng(28);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  for (int i = 0; i < 25; ++i) {
    const Eigen::Vector2d q(u(rng), u(rng)), qd(u(rng), u(rng));
    const Eigen::Vector2d qdd = sw.acceleration<double>(q, qd);
    const double Edot = qd[0] * qdd[0] - std::sin(q[0] - sw.slope()) * qd[0];
    EXPECT_NEAR(Edot, 0.0, 1e-16);
    // gradient of energy by AD
    using J4 = ceres::Jet<double, 4>;
    J4 th(q[0], 0), thd(qd[0], 2);
    const J4 E = 0.5 * thd * thd + cos(th - sw.slope());
    const double Edot_ad = E.v[0] * qd[0] + E.v[2] * qdd[0];
    EXPECT_NEAR(Edot_ad, 0.0, 1e-16);
    EXPECT_NEAR(E.a, sw.energy(q, qd), 1e-16);
  }
}

TEST(SimplestWalker, HeelStrikeFunctionVanishesWithTheToeOnTheGround) {
  const SimplestWalker sw(0.009);
  for (double th : {-0.3, -0.2, -0.1, 0.15}) {
    const Eigen::Vector2d q(th, 2.0 * th);
    EXPECT_NEAR(sw.heel_strike_function<double>(q), 0.0, 0.0);
    EXPECT_NEAR(sw.toe_height(q), 0.0, 1e-15);
    EXPECT_NEAR(sw.toe_forward(q), -2.0 * std::sin(th), 1e-15);  // step length 2 sin|theta|
  }
}
