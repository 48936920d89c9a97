// The walker interface (model/walker_description.hpp) and its derivation (model/derived_dynamics.hpp):
// for the three shipped walkers, M, C, g and the impact derived by automatic differentiation from the
// described kinematics equal the hand-written closed forms to 1e-12 at random states, and so do their
// derivatives (the Jacobians the Floquet code differentiates).
#include <gtest/gtest.h>

#include <ceres/jet.h>

#include <random>

#include "stridemap/model/biped3d.hpp"
#include "stridemap/model/biped3d_description.hpp"
#include "stridemap/model/biped3d_impact.hpp"
#include "stridemap/model/compass_gait.hpp"
#include "stridemap/model/compass_gait_description.hpp"
#include "stridemap/model/derived_dynamics.hpp"
#include "stridemap/model/rimless_wheel.hpp"
#include "stridemap/model/simplest_walker.hpp"
#include "stridemap/model/simplest_walker_description.hpp"

using namespace stridemap;

namespace {

constexpr double kTol = 1e-12;
constexpr int kStates = 200;

template <int n>
Eigen::Matrix<double, n, 1> uniform(std::mt19937_64& rng, double lo, double hi) {
  std::uniform_real_distribution<double> u(lo, hi);
  Eigen::Matrix<double, n, 1> v;
  for (int i = 0; i < n; ++i) v[i] = u(rng);
  return v;
}

template <class A, class B>
double max_abs_diff(const A& a, const B& b) {
  return (a - b).cwiseAbs().maxCoeff();
}

CompassGaitParams odd_compass() {
  CompassGaitParams p;
  p.m = 3.2;
  p.mh = 7.5;
  p.a = 0.37;
  p.b = 0.61;
  p.g = 9.79;
  return p;
}

Biped3dParams odd_biped() {
  Biped3dParams p;
  p.m1 = 4.1;
  p.m2 = 12.5;
  p.m3 = 4.1;
  p.l1 = 0.93;
  p.l2 = 0.27;
  p.l3 = 0.93;
  p.g = 9.81;
  return p;
}

}  // namespace

TEST(DerivedModels, CompassGaitMatchesItsClosedForms) {
  std::mt19937_64 rng(17);
  for (const CompassGaitParams& p : {CompassGaitParams(), odd_compass()})
    for (double slope : {0.0, 0.0523598775598, -0.11}) {
      const CompassGait hand(p, slope);
      const DerivedModel<CompassGaitDescription> derived(CompassGaitDescription(p), slope);
      for (int k = 0; k < kStates; ++k) {
        const Eigen::Vector2d q = uniform<2>(rng, -1.2, 1.2), qd = uniform<2>(rng, -3.0, 3.0);
        EXPECT_LT(max_abs_diff(derived.mass_matrix(q, 1), hand.mass_matrix(q)), kTol);
        EXPECT_LT(max_abs_diff(derived.coriolis(q, qd, 1), hand.coriolis(q, qd)), kTol);
        EXPECT_LT(max_abs_diff(derived.gravity(q, 1), hand.gravity(q)), kTol);
        EXPECT_NEAR(derived.energy(q, qd, 1), hand.kinetic_energy(q, qd) + hand.potential_energy(q), kTol);
        const auto d = derived.impact(q, qd, 1);
        const CompassImpactResult h = hand.impact(q, qd);
        EXPECT_LT(max_abs_diff(d.q_plus, h.q_plus), kTol);
        EXPECT_LT(max_abs_diff(d.qd_plus, h.qd_plus), kTol);
        EXPECT_LT(max_abs_diff(d.impulse, h.impulse), kTol);
        EXPECT_LT(max_abs_diff(d.trailing_velocity, h.trailing_foot_velocity), kTol);
        EXPECT_EQ(d.side_plus, 1);
      }
    }
}

TEST(DerivedModels, Biped3dMatchesItsClosedFormsOnBothSides) {
  std::mt19937_64 rng(3);
  for (const Biped3dParams& p : {Biped3dParams(), odd_biped()})
    for (double slope : {0.0, 0.02})
      for (int side : {1, -1}) {
        const Biped3d hand(p, slope);
        const DerivedModel<Biped3dDescription> derived(Biped3dDescription(p), slope);
        for (int k = 0; k < kStates; ++k) {
          const Eigen::Vector3d q = uniform<3>(rng, -0.8, 0.8), qd = uniform<3>(rng, -2.5, 2.5);
          EXPECT_LT(max_abs_diff(derived.mass_matrix(q, side), hand.mass_matrix(q, side)), kTol);
          EXPECT_LT(max_abs_diff(derived.coriolis(q, qd, side), hand.coriolis(q, qd, side)), kTol);
          EXPECT_LT(max_abs_diff(derived.gravity(q, side), hand.gravity(q, side)), kTol);
          EXPECT_NEAR(derived.energy(q, qd, side), hand.kinetic_energy(q, qd, side) + hand.potential_energy(q, side),
                      kTol);
          const auto d = derived.impact(q, qd, side);
          const Biped3dImpactResult<double> h = biped3d_impact<double>(hand, q, qd, side);
          EXPECT_EQ(d.side_plus, h.side_plus);
          EXPECT_LT(max_abs_diff(d.q_plus, h.q_plus), kTol);
          EXPECT_LT(max_abs_diff(d.qd_plus, h.qd_plus), kTol);
          EXPECT_LT(max_abs_diff(d.impulse, h.impulse), kTol);
          EXPECT_LT(max_abs_diff(d.trailing_velocity, h.trailing_foot_velocity), kTol);
        }
      }
}

// The massless-leg limit: the stance row at order 0 (hip), the swing row at order 1 (foot). The derived
// equations are Garcia's eq. (3); the impact is eq. (5) in its uneven-ground form (the legs' relative
// angle phi- in place of 2 theta-), which is Garcia's own on the guard phi = 2 theta.
TEST(DerivedModels, SimplestWalkerIsGarciasLimit) {
  std::mt19937_64 rng(5);
  for (double slope : {0.0, 0.009, 0.015}) {
    const SimplestWalker hand(slope);
    const DerivedModel<SimplestWalkerDescription> derived(SimplestWalkerDescription(), slope);
    ASSERT_EQ(derived.orders(), 2);
    EXPECT_EQ(derived.row_order()[0], 0);
    EXPECT_EQ(derived.row_order()[1], 1);
    for (int k = 0; k < kStates; ++k) {
      const Eigen::Vector2d q = uniform<2>(rng, -0.9, 0.9), qd = uniform<2>(rng, -2.0, 2.0);
      EXPECT_LT(max_abs_diff(derived.acceleration(q, qd, 1), hand.acceleration<double>(q, qd)), kTol);
      EXPECT_NEAR(derived.energy(q, qd, 1), hand.energy(q, qd), kTol);
      // M qdd + C qd + g = 0 with the closed-form accelerations, row by row
      const auto t = derived.terms(q, qd, 1);
      EXPECT_LT((t.M * hand.acceleration<double>(q, qd) + t.C * qd + t.g).cwiseAbs().maxCoeff(), kTol);
      const auto d = derived.impact(q, qd, 1);
      const double c = std::cos(q[1]);
      EXPECT_LT(max_abs_diff(d.q_plus, Eigen::Vector2d(q[0] - q[1], -q[1])), kTol);
      EXPECT_LT(max_abs_diff(d.qd_plus, Eigen::Vector2d(c * qd[0], c * (1.0 - c) * qd[0])), kTol);
      // on the guard phi = 2 theta: Garcia's eq. (5), and the impulse along the new leg of hand's size
      Eigen::Vector4d xm(q[0], 2.0 * q[0], qd[0], qd[1]), xp;
      hand.impact<double>(xm, xp);
      const auto g = derived.impact(Eigen::Vector2d(xm.head<2>()), Eigen::Vector2d(xm.tail<2>()), 1);
      EXPECT_LT(max_abs_diff(g.q_plus, xp.head<2>()), kTol);
      EXPECT_LT(max_abs_diff(g.qd_plus, xp.tail<2>()), kTol);
      double P, lift;
      hand.impact_validity(xm, P, lift);
      const Eigen::Vector2d along_new_leg(std::sin(q[0]), std::cos(q[0]));  // from the new foot to the hip
      EXPECT_LT(max_abs_diff(g.impulse, Eigen::Vector2d(P * along_new_leg)), kTol);
    }
  }
}

// The derivatives the simulator takes (vector field and reset on ceres::Jet) agree with the hand-written
// ones: the derivation nests its own duals inside Jets.
TEST(DerivedModels, JetDerivativesMatchTheClosedForms) {
  using Jet = ceres::Jet<double, 4>;
  std::mt19937_64 rng(11);
  const double slope = 0.0523598775598;
  const CompassGait hand(odd_compass(), slope);
  const DerivedModel<CompassGaitDescription> derived(CompassGaitDescription(odd_compass()), slope);
  const SimplestWalker sw(0.009);
  const DerivedModel<SimplestWalkerDescription> dsw(SimplestWalkerDescription(), 0.009);
  for (int k = 0; k < 50; ++k) {
    const Eigen::Vector4d x = uniform<4>(rng, -1.0, 1.0);
    Eigen::Matrix<Jet, 2, 1> q, qd;
    for (int i = 0; i < 2; ++i) {
      q[i] = Jet(x[i], i);
      qd[i] = Jet(x[2 + i], 2 + i);
    }
    // compass gait: qdd = M^-1 (-C qd - g) and the impact rates
    const Eigen::Matrix<Jet, 2, 1> a_hand = hand.mass_matrix(q).inverse() * (-hand.coriolis(q, qd) * qd - hand.gravity(q));
    const Eigen::Matrix<Jet, 2, 1> a_derived = derived.acceleration(q, qd, 1);
    const Eigen::Matrix<Jet, 2, 1> i_hand = hand.impact_rates(q, qd);
    const Eigen::Matrix<Jet, 2, 1> i_derived = derived.impact(q, qd, 1).qd_plus;
    const Eigen::Matrix<Jet, 2, 1> s_hand = sw.acceleration(q, qd);
    const Eigen::Matrix<Jet, 2, 1> s_derived = dsw.acceleration(q, qd, 1);
    for (int i = 0; i < 2; ++i) {
      EXPECT_NEAR(a_derived[i].a, a_hand[i].a, kTol);
      EXPECT_LT((a_derived[i].v - a_hand[i].v).cwiseAbs().maxCoeff(), 1e-11);
      EXPECT_LT((i_derived[i].v - i_hand[i].v).cwiseAbs().maxCoeff(), kTol);
      EXPECT_LT((s_derived[i].v - s_hand[i].v).cwiseAbs().maxCoeff(), kTol);
    }
  }
}

TEST(DerivedModels, RimlessWheelIsAPendulumWithTheCos2AlphaImpact) {
  RimlessWheelDescription w;
  w.spokes = 10;
  w.l = 0.8;
  w.g = 9.81;
  const double slope = 0.07, alpha = M_PI / 10;
  const DerivedModel<RimlessWheelDescription> d(w, slope);
  std::mt19937_64 rng(2);
  for (int k = 0; k < kStates; ++k) {
    const Eigen::Matrix<double, 1, 1> q = uniform<1>(rng, -1.0, 1.0), qd = uniform<1>(rng, -3.0, 3.0);
    EXPECT_NEAR(d.acceleration(q, qd, 1)[0], w.g / w.l * std::sin(q[0] + slope), kTol);
    const auto r = d.impact(q, qd, 1);
    EXPECT_NEAR(r.q_plus[0], q[0] - 2.0 * alpha, kTol);
    // angular momentum about the new foot: theta_dot+ = cos(theta+ - theta-) theta_dot- = cos(2 alpha) theta_dot-
    EXPECT_NEAR(r.qd_plus[0], std::cos(2.0 * alpha) * qd[0], kTol);
  }
}
