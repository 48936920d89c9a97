// biped3d model: kinematics, Lagrangian terms and energies checked against calculus (automatic
// differentiation with ceres::Jet of the forward kinematics) and against Eq. (8) of the paper.
#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <random>
#include <vector>

#include "stridemap/control/energy_feedback.hpp"
#include "stridemap/model/biped3d.hpp"

using namespace stridemap;

namespace {

using J3 = ceres::Jet<double, 3>;
using J1 = ceres::Jet<double, 1>;

Vec3T<J3> seed3(const Eigen::Vector3d& q) {
  Vec3T<J3> qj;
  for (int i = 0; i < 3; ++i) qj[i] = J3(q[i], i);
  return qj;
}
// q + eps * dir: a directional (time) derivative along dir.
Vec3T<J1> seed_dir(const Eigen::Vector3d& q, const Eigen::Vector3d& dir) {
  Vec3T<J1> qj;
  for (int i = 0; i < 3; ++i) {
    qj[i] = J1(q[i]);
    qj[i].v[0] = dir[i];
  }
  return qj;
}
Eigen::Matrix3d jac3(const Vec3T<J3>& r) {
  Eigen::Matrix3d J;
  for (int i = 0; i < 3; ++i) J.row(i) = r[i].v.transpose();
  return J;
}
Eigen::Vector3d val3(const Vec3T<J3>& r) { return Eigen::Vector3d(r[0].a, r[1].a, r[2].a); }

struct State {
  Eigen::Vector3d q, qd;
};

std::vector<State> random_states(unsigned seed, int n) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> q1(-0.4, 0.4), q2(-0.6, 0.6), q3(-1.2, 1.2), qd(-2.0, 2.0);
  std::vector<State> s;
  for (int i = 0; i < n; ++i) s.push_back({Eigen::Vector3d(q1(rng), q2(rng), q3(rng)),
                                           Eigen::Vector3d(qd(rng), qd(rng), qd(rng))});
  return s;
}

// Table I parameters, level ground and a slope, both support sides.
struct Case {
  double slope;
  int sigma;
};
const Case kCases[] = {{0.0, 1}, {0.0, -1}, {0.05, 1}, {0.05, -1}};

Biped3d table1(double slope) { return Biped3d(Biped3dParams{}, slope); }

double max_abs(const Eigen::MatrixXd& A) { return A.cwiseAbs().maxCoeff(); }

}  // namespace

TEST(Biped3d, TableIParameters) {
  const Biped3dParams p;
  EXPECT_EQ(p.m1, 5.0);
  EXPECT_EQ(p.m2, 10.0);
  EXPECT_EQ(p.m3, 5.0);
  EXPECT_EQ(p.l1, 1.0);
  EXPECT_EQ(p.l2, 0.3);
  EXPECT_EQ(p.l3, 1.0);
}

TEST(Biped3d, MassMatrixSymmetricPositiveDefinite) {
  for (const Case& c : kCases) {
    const Biped3d model = table1(c.slope);
    for (const State& s : random_states(1, 25)) {
      const Eigen::Matrix3d M = model.mass_matrix(s.q, c.sigma);
      EXPECT_LE(max_abs(M - M.transpose()), 1e-15 * max_abs(M));
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(M);
      EXPECT_GT(es.eigenvalues().minCoeff(), 0.0) << "q = " << s.q.transpose();
    }
  }
}

TEST(Biped3d, MassMatrixEqualsSumOfPointMassJacobians) {
  const Biped3dParams p;
  for (const Case& c : kCases) {
    const Biped3d model = table1(c.slope);
    for (const State& s : random_states(2, 25)) {
      const Biped3dPoints<J3> b = model.points(seed3(s.q), c.sigma);
      const Eigen::Matrix3d J1m = jac3(b.stance_leg), J2m = jac3(b.pelvis), J3m = jac3(b.swing_leg);
      const Eigen::Matrix3d Mref = p.m1 * J1m.transpose() * J1m + p.m2 * J2m.transpose() * J2m +
                                   p.m3 * J3m.transpose() * J3m;
      const Eigen::Matrix3d M = model.mass_matrix(s.q, c.sigma);
      EXPECT_LE(max_abs(M - Mref), 1e-13 * max_abs(Mref)) << "sigma " << c.sigma << " q " << s.q.transpose();
    }
  }
}

TEST(Biped3d, PointJacobiansMatchAutomaticDifferentiation) {
  for (const Case& c : kCases) {
    const Biped3d model = table1(c.slope);
    for (const State& s : random_states(3, 10)) {
      const Biped3dPoints<J3> b = model.points(seed3(s.q), c.sigma);
      const Vec3T<J3>* all[] = {&b.stance_leg, &b.hip, &b.pelvis, &b.swing_hip, &b.swing_leg, &b.toe};
      for (int w = 0; w < 6; ++w)
        EXPECT_LE(max_abs(model.point_jacobian(s.q, c.sigma, w) - jac3(*all[w])), 1e-14) << "point " << w;
      const Eigen::Matrix3d Jc = jac3(model.com(seed3(s.q), c.sigma));
      EXPECT_LE(max_abs(model.com_jacobian(s.q, c.sigma) - Jc), 1e-14);
    }
  }
}

TEST(Biped3d, MassMatrixDerivativesMatchAutomaticDifferentiation) {
  for (const Case& c : kCases) {
    const Biped3d model = table1(c.slope);
    for (const State& s : random_states(4, 25)) {
      const Mat3T<J3> Mj = model.mass_matrix(seed3(s.q), c.sigma);
      std::array<Eigen::Matrix3d, 3> dM;
      model.mass_matrix_derivatives(s.q, c.sigma, dM);
      for (int k = 0; k < 3; ++k) {
        Eigen::Matrix3d ref;
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j) ref(i, j) = Mj(i, j).v[k];
        EXPECT_LE(max_abs(dM[k] - ref), 1e-13) << "dM/dq" << k + 1 << " sigma " << c.sigma;
      }
    }
  }
}

TEST(Biped3d, MdotMinusTwoCIsSkewSymmetric) {
  for (const Case& c : kCases) {
    const Biped3d model = table1(c.slope);
    for (const State& s : random_states(5, 25)) {
      // Mdot = sum_k dM/dq_k qd_k, by a directional derivative of mass_matrix
      const Mat3T<J1> Mj = model.mass_matrix(seed_dir(s.q, s.qd), c.sigma);
      Eigen::Matrix3d Mdot;
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) Mdot(i, j) = Mj(i, j).v[0];
      const Eigen::Matrix3d C = model.coriolis(s.q, s.qd, c.sigma);
      const Eigen::Matrix3d N = Mdot - 2.0 * C;
      EXPECT_LE(max_abs(N + N.transpose()), 1e-12 * (1.0 + max_abs(Mdot)));
    }
  }
}

// The Euler-Lagrange equations d/dt(dT/dqd) - dT/dq + dV/dq = tau with T = qd^T M qd / 2 give
// M qdd + [Mdot qd - grad_q T] + g = tau, so the velocity term C qd of Eq. (1) must equal
// Mdot qd - grad_q T. (Skew symmetry alone does not pin C qd down: a skew addition passes it.)
TEST(Biped3d, CoriolisTermSatisfiesEulerLagrange) {
  for (const Case& c : kCases) {
    const Biped3d model = table1(c.slope);
    double worst = 0.0;
    State worst_state;
    Eigen::Vector3d worst_C, worst_ref;
    for (const State& s : random_states(6, 25)) {
      const Mat3T<J1> Mj = model.mass_matrix(seed_dir(s.q, s.qd), c.sigma);
      Eigen::Matrix3d Mdot;
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) Mdot(i, j) = Mj(i, j).v[0];
      const J3 T = model.kinetic_energy(seed3(s.q), Vec3T<J3>(s.qd.cast<J3>()), c.sigma);
      const Eigen::Vector3d ref = Mdot * s.qd - T.v;
      const Eigen::Vector3d Cqd = model.coriolis(s.q, s.qd, c.sigma) * s.qd;
      const double err = (Cqd - ref).cwiseAbs().maxCoeff() / (1.0 + ref.cwiseAbs().maxCoeff());
      if (err >= worst) {
        worst = err;
        worst_state = s;
        worst_C = Cqd;
        worst_ref = ref;
      }
    }
    EXPECT_LE(worst, 1e-12) << "slope " << c.slope << " sigma " << c.sigma << "\n q = " << worst_state.q.transpose()
                            << "  qd = " << worst_state.qd.transpose() << "\n C qd           = " << worst_C.transpose()
                            << "\n Euler-Lagrange = " << worst_ref.transpose();
  }
}

// The missing piece, isolated: with the roll rate alone (qd = (qd1, 0, 0)) the pitch rows of the
// Euler-Lagrange velocity term are the centrifugal force of the roll, -qd1^2/2 dM11/dq_k.
TEST(Biped3d, RollCentrifugalTermReachesThePitchRows) {
  const Biped3d model = table1(0.0);
  for (const State& s : random_states(16, 10)) {
    const Eigen::Vector3d qd(s.qd[0], 0.0, 0.0);
    std::array<Eigen::Matrix3d, 3> dM;
    model.mass_matrix_derivatives(s.q, 1, dM);
    const Eigen::Vector3d Cqd = model.coriolis(s.q, qd, 1) * qd;
    const double w = qd[0] * qd[0];
    EXPECT_NEAR(Cqd[1], -0.5 * dM[1](0, 0) * w, 1e-12 * (1.0 + std::abs(dM[1](0, 0) * w)));
    EXPECT_NEAR(Cqd[2], -0.5 * dM[2](0, 0) * w, 1e-12 * (1.0 + std::abs(dM[2](0, 0) * w)));
  }
}

TEST(Biped3d, GravityIsGradientOfPotential) {
  const Biped3dParams p;
  for (const Case& c : kCases) {
    const Biped3d model = table1(c.slope);
    // gravity field in the ground frame: (g sin slope, 0, -g cos slope)
    const Eigen::Vector3d gvec(p.g * std::sin(c.slope), 0.0, -p.g * std::cos(c.slope));
    for (const State& s : random_states(7, 25)) {
      const J3 V = model.potential_energy(seed3(s.q), c.sigma);
      const Eigen::Vector3d G = model.gravity(s.q, c.sigma);
      EXPECT_LE((G - V.v).cwiseAbs().maxCoeff(), 1e-12 * (1.0 + V.v.cwiseAbs().maxCoeff()));
      // V is minus the work of gravity on the three point masses
      const Biped3dPoints<double> b = model.points(s.q, c.sigma);
      const double Vref = -gvec.dot(p.m1 * b.stance_leg + p.m2 * b.pelvis + p.m3 * b.swing_leg);
      EXPECT_NEAR(model.potential_energy(s.q, c.sigma), Vref, 1e-12 * std::abs(Vref) + 1e-13);
    }
  }
}

// Eq. (8) on level ground with the corrected constants.
TEST(Biped3d, GravityMatchesCorrectedEq8OnLevelGround) {
  const Biped3dParams p;
  const Biped3d model = table1(0.0);
  const double al = (p.m2 + 2.0 * p.m3) * p.l2 / 2.0, be = (p.m1 + 2.0 * p.m2 + 2.0 * p.m3) * p.l1 / 2.0,
               ga = p.m3 * p.l3 / 2.0;
  EXPECT_DOUBLE_EQ(model.alpha(), al);
  EXPECT_DOUBLE_EQ(model.beta(), be);
  EXPECT_DOUBLE_EQ(model.gamma(), ga);
  for (int sigma : {1, -1})
    for (const State& s : random_states(8, 25)) {
      const double S1 = std::sin(s.q[0]), C1 = std::cos(s.q[0]), S2 = std::sin(s.q[1]), C2 = std::cos(s.q[1]);
      const double S23 = std::sin(s.q[1] + s.q[2]), C23 = std::cos(s.q[1] + s.q[2]);
      const Eigen::Vector3d eq8 = p.g * Eigen::Vector3d(-sigma * al * C1 - (be * C2 - ga * C23) * S1,
                                                        (ga * S23 - be * S2) * C1, ga * C1 * S23);
      const Eigen::Vector3d G = model.gravity(s.q, sigma);
      EXPECT_LE((G - eq8).cwiseAbs().maxCoeff(), 1e-12 * eq8.cwiseAbs().maxCoeff());
    }
}

// The constants and the S23 printed in Eq. (8) are not the gradient of the potential.
TEST(Biped3d, PrintedEq8DoesNotMatchGravity) {
  const Biped3dParams p;
  const Biped3d model = table1(0.0);
  const double al_p = (p.m2 + 2.0 * p.m3) * p.l3 / 2.0, be_p = (p.m1 + 2.0 * p.m2 + p.m3) * p.l1 / 2.0,
               ga_p = p.m3 * p.l2 / 2.0;
  for (int sigma : {1, -1})
    for (const State& s : random_states(9, 25)) {
      const double S1 = std::sin(s.q[0]), C1 = std::cos(s.q[0]), S2 = std::sin(s.q[1]);
      const double S23 = std::sin(s.q[1] + s.q[2]), C2 = std::cos(s.q[1]);
      const Eigen::Vector3d printed = p.g * Eigen::Vector3d(al_p * C1 - (be_p * C2 - ga_p * S23) * S1,
                                                            (ga_p * S23 - be_p * S2) * C1, ga_p * C1 * S23);
      const Eigen::Vector3d G = model.gravity(s.q, sigma);
      EXPECT_GT((G - printed).cwiseAbs().maxCoeff(), 1e-3);
      // the printed first row alone (whatever the side) also disagrees
      EXPECT_GT(std::abs(G[0] - printed[0]), 1e-3);
    }
}

// The printed +alpha C1 in g1 is our sigma = -1 (left support) in the roll sense of biped3d.hpp.
TEST(Biped3d, PrintedSignOfAlphaIsLeftSupport) {
  const Biped3d model = table1(0.0);
  const double al = model.alpha(), be = model.beta(), ga = model.gamma(), g = model.params().g;
  for (const State& s : random_states(10, 10)) {
    const double S1 = std::sin(s.q[0]), C1 = std::cos(s.q[0]), C2 = std::cos(s.q[1]), C23 = std::cos(s.q[1] + s.q[2]);
    const double g1 = g * (al * C1 - (be * C2 - ga * C23) * S1);
    EXPECT_NEAR(model.gravity(s.q, -1)[0], g1, 1e-12 * std::abs(g1));
    EXPECT_GT(std::abs(model.gravity(s.q, 1)[0] - g1), 1e-3);
  }
}

TEST(Biped3d, KineticEnergyEqualsPointMassSum) {
  const Biped3dParams p;
  for (const Case& c : kCases) {
    const Biped3d model = table1(c.slope);
    for (const State& s : random_states(11, 25)) {
      const Biped3dPoints<J3> b = model.points(seed3(s.q), c.sigma);
      const Eigen::Vector3d v1 = jac3(b.stance_leg) * s.qd, v2 = jac3(b.pelvis) * s.qd,
                            v3 = jac3(b.swing_leg) * s.qd;
      const double T = 0.5 * (p.m1 * v1.squaredNorm() + p.m2 * v2.squaredNorm() + p.m3 * v3.squaredNorm());
      EXPECT_NEAR(model.kinetic_energy(s.q, s.qd, c.sigma), T, 1e-13 * T);
    }
  }
}

TEST(Biped3d, ComVelocityIsDerivativeOfCom) {
  const Biped3dParams p;
  for (const Case& c : kCases) {
    const Biped3d model = table1(c.slope);
    for (const State& s : random_states(12, 25)) {
      const Vec3T<J1> cj = model.com(seed_dir(s.q, s.qd), c.sigma);
      const Eigen::Vector3d ref(cj[0].v[0], cj[1].v[0], cj[2].v[0]);
      EXPECT_LE((model.com_velocity(s.q, s.qd, c.sigma) - ref).cwiseAbs().maxCoeff(), 1e-14);
      // and the CoM is the mass-weighted mean of the three point masses
      const Biped3dPoints<double> b = model.points(s.q, c.sigma);
      const Eigen::Vector3d cref = (p.m1 * b.stance_leg + p.m2 * b.pelvis + p.m3 * b.swing_leg) / p.total_mass();
      EXPECT_LE((model.com(s.q, c.sigma) - cref).cwiseAbs().maxCoeff(), 1e-15);
    }
  }
}

// Geometry of the three links: lengths are preserved and the toe is at l3 from the swing hip.
TEST(Biped3d, LinkLengthsAndTopology) {
  const Biped3dParams p;
  const Biped3d model = table1(0.0);
  for (int sigma : {1, -1})
    for (const State& s : random_states(13, 10)) {
      const Biped3dPoints<double> b = model.points(s.q, sigma);
      EXPECT_NEAR(b.hip.norm(), p.l1, 1e-15);
      EXPECT_NEAR((b.swing_hip - b.hip).norm(), p.l2, 1e-15);
      EXPECT_NEAR((b.toe - b.swing_hip).norm(), p.l3, 1e-15);
      EXPECT_LE((b.stance_leg - 0.5 * b.hip).norm(), 1e-15);
      EXPECT_LE((b.pelvis - 0.5 * (b.hip + b.swing_hip)).norm(), 1e-15);
      EXPECT_LE((b.swing_leg - 0.5 * (b.swing_hip + b.toe)).norm(), 1e-15);
      // the pelvis is along the rolled y axis R(q1) e_y = (0, cos q1, -sin q1), towards sigma
      const Eigen::Vector3d ay(0.0, std::cos(s.q[0]), -std::sin(s.q[0]));
      EXPECT_LE((b.swing_hip - b.hip - sigma * p.l2 * ay).norm(), 1e-15);
      EXPECT_NEAR(model.toe_height(s.q, sigma), b.toe[2], 0.0);
      EXPECT_NEAR(model.toe_forward(s.q, sigma), b.toe[0], 0.0);
      EXPECT_NEAR(model.hip_height(s.q), b.hip[2], 1e-15);
    }
}

TEST(Biped3d, LeftSupportIsMirrorOfRightSupport) {
  for (double slope : {0.0, 0.05}) {
    const Biped3d model = table1(slope);
    const Eigen::Matrix3d P = Eigen::Vector3d(-1.0, 1.0, 1.0).asDiagonal();  // q1 -> -q1
    const Eigen::Matrix3d Y = Eigen::Vector3d(1.0, -1.0, 1.0).asDiagonal();  // y -> -y
    for (const State& s : random_states(14, 25)) {
      const Eigen::Vector3d qm = P * s.q, qdm = P * s.qd;
      const Biped3dPoints<double> l = model.points(s.q, -1), r = model.points(qm, 1);
      EXPECT_LE((l.stance_leg - Y * r.stance_leg).norm(), 1e-15);
      EXPECT_LE((l.hip - Y * r.hip).norm(), 1e-15);
      EXPECT_LE((l.pelvis - Y * r.pelvis).norm(), 1e-15);
      EXPECT_LE((l.swing_hip - Y * r.swing_hip).norm(), 1e-15);
      EXPECT_LE((l.swing_leg - Y * r.swing_leg).norm(), 1e-15);
      EXPECT_LE((l.toe - Y * r.toe).norm(), 1e-15);
      // the equations of motion mirror accordingly
      EXPECT_LE(max_abs(model.mass_matrix(s.q, -1) - P * model.mass_matrix(qm, 1) * P), 1e-13);
      EXPECT_LE(max_abs(model.coriolis(s.q, s.qd, -1) - P * model.coriolis(qm, qdm, 1) * P), 1e-13);
      EXPECT_LE((model.gravity(s.q, -1) - P * model.gravity(qm, 1)).cwiseAbs().maxCoeff(), 1e-12);
      EXPECT_NEAR(model.kinetic_energy(s.q, s.qd, -1), model.kinetic_energy(qm, qdm, 1), 1e-12);
      EXPECT_NEAR(model.potential_energy(s.q, -1), model.potential_energy(qm, 1), 1e-12);
    }
  }
}

// The generalised momenta are angular momenta: q1 rotates everything about -x through the stance
// foot, q2 about the rolled y axis a_y through the stance foot, q3 the swing leg about a_y through
// the swing hip. So (M qd)_1 = -L_x, (M qd)_2 = L . a_y, (M qd)_3 = L_swing,hip . a_y.
TEST(Biped3d, GeneralisedMomentaAreAngularMomenta) {
  const Biped3dParams p;
  for (const Case& c : kCases) {
    const Biped3d model = table1(c.slope);
    for (const State& s : random_states(15, 25)) {
      const Eigen::Vector3d pm = model.mass_matrix(s.q, c.sigma) * s.qd;
      const Eigen::Vector3d L = model.angular_momentum(s.q, s.qd, c.sigma, Eigen::Vector3d::Zero());
      const Eigen::Vector3d ay(0.0, std::cos(s.q[0]), -std::sin(s.q[0]));
      const double scale = 1e-13 * (1.0 + pm.cwiseAbs().maxCoeff());
      EXPECT_NEAR(pm[0], -L[0], scale);
      EXPECT_NEAR(pm[1], L.dot(ay), scale);
      const Biped3dPoints<double> b = model.points(s.q, c.sigma);
      const Eigen::Vector3d v3 = model.point_jacobian(s.q, c.sigma, 4) * s.qd;
      const Eigen::Vector3d Lsw = p.m3 * (b.swing_leg - b.swing_hip).cross(v3);
      EXPECT_NEAR(pm[2], Lsw.dot(ay), scale);
      // angular momentum about another point: L_P = L_0 - P x (m v_c)
      const Eigen::Vector3d P0(0.3, -0.2, 0.1);
      const Eigen::Vector3d Pc = p.total_mass() * model.com_velocity(s.q, s.qd, c.sigma);
      EXPECT_LE((model.angular_momentum(s.q, s.qd, c.sigma, P0) - (L - P0.cross(Pc))).norm(), scale);
    }
  }
}

TEST(EnergyFeedback, RegularisedReciprocalIsExactAwayFromZeroSmoothAndBounded) {
  const double eps = 0.01, c = 3 * eps;
  // exactly 1/den (bit for bit) once |den| >= 3 eps, so a gait that stays there does not see eps
  for (double d : {c, -c, 1.5 * c, -3.0, 0.2, 1e3}) EXPECT_EQ(regularised_reciprocal(d, eps), 1.0 / d) << d;
  // bounded near the crossing, odd, zero at it
  EXPECT_EQ(regularised_reciprocal(0.0, eps), 0.0);
  double peak = 0.0;
  for (int i = -3000; i <= 3000; ++i) {
    const double d = c * i / 3000.0;
    EXPECT_EQ(regularised_reciprocal(-d, eps), -regularised_reciprocal(d, eps));
    peak = std::max(peak, std::abs(regularised_reciprocal(d, eps)));
  }
  EXPECT_LT(peak, 0.6 / eps);
  EXPECT_GT(peak, 1.0 / c);  // the cap is not reached at the blend's edge only
  // C^2 at the switch |den| = 3 eps: first derivatives (AD) and second derivatives (central
  // differences of the AD first derivative, one-sided) agree across it
  auto d1 = [&](double d) { return regularised_reciprocal(J1(d, 0), eps).v[0]; };
  const double h = 1e-6 * c;
  for (double s : {1.0, -1.0}) {
    const double x = s * c;
    // the two sides are 2h apart: they differ by f'' 2h (f'' = 2/x^3 outside), a jump would be O(f')
    EXPECT_NEAR(d1(x - h * s), d1(x + h * s), 1.01 * 2 * h * 2 / std::pow(std::abs(x), 3));
    const double inside = (d1(x - h * s) - d1(x - 3 * h * s)) / (2 * h * s);
    const double outside = (d1(x + 3 * h * s) - d1(x + h * s)) / (2 * h * s);
    EXPECT_NEAR(inside, outside, 1e-3 * std::abs(outside)) << s;
  }
}

TEST(EnergyFeedback, TorqueIsCappedAtADenominatorCrossing) {
  // the energy error is kept fixed while qd3 sweeps den = mu qd2 + qd3 through zero: the regularised
  // torque stays below 0.6 |num| / eps and vanishes at den = 0, while |num / den| would be unbounded
  const Biped3d model = table1(0.0);
  EnergyFeedbackParams ef;
  ef.E0 = 50.0;  // far from the state's energy: num != 0
  const Eigen::Vector3d q(0.0, -0.19, 0.38);
  for (double den : {-2 * ef.eps, -1e-4, 0.0, 1e-7, 1e-3, 2.9 * ef.eps}) {
    const double qd2 = 0.8;
    Eigen::Vector3d qd(0.0, qd2, den - ef.mu * qd2);
    double den_out = 0.0;
    const Eigen::Vector3d tau = energy_feedback_torque(model, ef, q, qd, &den_out);
    EXPECT_NEAR(den_out, den, 1e-15);
    // num from a far-away denominator, where the torque is exactly num/den; num depends on qd3 only
    // through E and rdot_Cx, so recompute it at this qd from the torque with eps -> tiny
    EnergyFeedbackParams exact = ef;
    exact.eps = 1e-300;
    const double num = den == 0.0 ? 0.0 : energy_feedback_torque(model, exact, q, qd)[2] * den;
    if (den == 0.0) {
      EXPECT_EQ(tau[2], 0.0);
    } else {
      EXPECT_GT(std::abs(num), 1.0);
      EXPECT_LE(std::abs(tau[2]), 0.6 * std::abs(num) / ef.eps);
      EXPECT_EQ(tau[1], ef.mu * tau[2]);  // Eq. (16)
    }
  }
}
