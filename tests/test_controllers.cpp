// The controller interface (control/controller.hpp; issue 17 part 2): a user's term, the PD on a
// reference, on the 3D biped and on a described planar walker. Physics: the closed loop satisfies
// Eq. (1), M qdd + C qd + g = tau, and the walker's energy changes at the rate of the controller's
// power, dE/dt = tau . qd. Calculus: the exact step Jacobian (sensitivities and saltation matrices
// through the term's Jets) equals central finite differences of the step. A run-time function
// reimplementing the PD (control/runtime_controller.hpp) gives the same field and, through its
// central-difference Jets, the same field Jacobian to the differences' accuracy.
#include <gtest/gtest.h>

#include <random>

#include "stridemap/hybrid/biped3d_system.hpp"
#include "stridemap/hybrid/derived_system.hpp"
#include "stridemap/hybrid/simulator.hpp"
#include "stridemap/model/compass_gait_description.hpp"

using namespace stridemap;

namespace {

PdTerm<3> biped_pd() {
  PdTerm<3> pd;
  pd = true;
  pd.kp = Eigen::Vector3d(400.0, 50.0, 20.0);
  pd.kd = Eigen::Vector3d(40.0, 5.0, 2.0);
  pd.q_ref = Eigen::Vector3d(0.02, -0.1, 0.3);
  pd.qd_ref = Eigen::Vector3d(-0.3, 0.5, -0.2);
  pd.mirror = Eigen::Vector3d(-1.0, 1.0, 1.0);
  return pd;
}

Biped3dSystem pd_biped(const PdTerm<3>& pd) {
  Biped3dControl ctl;
  ctl.pd = pd;
  return Biped3dSystem(Biped3d(Biped3dParams{}, 0.0), ctl, FallLimits{});
}

// The PD as a run-time function, written independently of PdTerm.
std::shared_ptr<RuntimeController> runtime_pd(const PdTerm<3>& pd) {
  auto rc = std::make_shared<RuntimeController>();
  rc->nq = 3;
  rc->function = [pd](double t, const double* q, const double* qd, int n, const Mode& m, double* tau, std::string&) {
    for (int i = 0; i < n; ++i) {
      const double s = m.side > 0 ? 1.0 : pd.mirror[i];
      tau[i] = pd.kp[i] * (s * (pd.q_ref[i] + pd.qd_ref[i] * t) - q[i]) + pd.kd[i] * (s * pd.qd_ref[i] - qd[i]);
    }
    return true;
  };
  return rc;
}

template <int N>
Eigen::Matrix<double, N, 1> random_state(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-0.6, 0.6);
  Eigen::Matrix<double, N, 1> x;
  for (int i = 0; i < N; ++i) x[i] = (i < N / 2 ? 1.0 : 3.0) * u(rng);
  return x;
}

IntegratorOptions tight() {
  IntegratorOptions o;
  o.method = IntegratorMethod::kAdams;
  o.rtol = o.atol = 1e-12;
  return o;
}

// Central differences (h = 1e-6) of one step's post-impact state in its start state (the steps walk).
template <class System>
typename HybridSimulator<System>::Jacobian central_difference_step_jacobian(HybridSimulator<System>& sim,
                                                                            const typename System::State& x0) {
  typename HybridSimulator<System>::Jacobian fd;
  const double h = 1e-6;
  for (int k = 0; k < System::N; ++k) {
    typename System::State xp = x0, xm = x0;
    xp[k] += h;
    xm[k] -= h;
    const auto rp = sim.step(xp, Mode{}), rm = sim.step(xm, Mode{});
    EXPECT_EQ(rp.outcome, Outcome::kWalking);
    EXPECT_EQ(rm.outcome, Outcome::kWalking);
    fd.col(k) = (rp.x_plus - rm.x_plus) / (2.0 * h);
  }
  return fd;
}

// The step from x0 with its exact Jacobian (sensitivities and saltation matrices), checked against
// central differences: a map integrated to 1e-12 has their error O(h^2) + O(1e-12 / h).
template <class System>
StepResult<System::N> expect_exact_step_jacobian_equals_differences(HybridSimulator<System>& sim,
                                                                    const typename System::State& x0) {
  const StepResult<System::N> r = sim.step(x0, Mode{}, true);
  EXPECT_EQ(r.outcome, Outcome::kWalking) << r.detail;
  EXPECT_TRUE(r.has_jacobian);
  const auto fd = central_difference_step_jacobian(sim, x0);
  EXPECT_LT((r.jacobian - fd).cwiseAbs().maxCoeff(), 1e-5 * (1.0 + fd.cwiseAbs().maxCoeff()))
      << "exact\n" << r.jacobian << "\nfd\n" << fd;
  return r;
}

}  // namespace

TEST(Controllers, PdClosedLoopSatisfiesEquationOneAndPowerBalance) {
  std::mt19937_64 rng(20);
  const PdTerm<3> pd = biped_pd();
  const Biped3dSystem sys = pd_biped(pd);
  const Biped3d& m = sys.model();
  for (int k = 0; k < 20; ++k) {
    const Biped3dSystem::State x = random_state<6>(rng);
    const int side = k % 2 ? 1 : -1;
    const double t = 0.05 * k;
    const Mode mode{side, false, false};
    Biped3dSystem::State xd;
    Biped3dTorques tq;
    sys.rhs<double>(t, x, mode, xd, &tq);
    const Eigen::Vector3d q = x.head<3>(), qd = x.tail<3>(), qdd = xd.tail<3>();
    // the PD's torque by its formula, mirrored for left support
    Eigen::Vector3d tau;
    for (int i = 0; i < 3; ++i) {
      const double s = side > 0 ? 1.0 : pd.mirror[i];
      tau[i] = pd.kp[i] * (s * (pd.q_ref[i] + pd.qd_ref[i] * t) - q[i]) + pd.kd[i] * (s * pd.qd_ref[i] - qd[i]);
    }
    EXPECT_LT((tq.user - tau).norm(), 1e-12 * (1.0 + tau.norm()));
    EXPECT_LT((tq.total() - tau).norm(), 1e-12 * (1.0 + tau.norm()));  // no other term acts
    const Eigen::Vector3d residual = m.mass_matrix(q, side) * qdd + m.coriolis(q, qd, side) * qd + m.gravity(q, side) - tau;
    EXPECT_LT(residual.norm(), 1e-10 * (1.0 + tau.norm()));
    // dE/dt along the field = tau . qd (central difference along the flow direction)
    auto energy = [&](const Biped3dSystem::State& y) {
      return m.kinetic_energy(Eigen::Vector3d(y.head<3>()), Eigen::Vector3d(y.tail<3>()), side) +
             m.potential_energy(Eigen::Vector3d(y.head<3>()), side);
    };
    const double h = 1e-6;
    const double dE = (energy(x + h * xd) - energy(x - h * xd)) / (2.0 * h);
    EXPECT_NEAR(dE, tau.dot(qd), 1e-6 * (1.0 + std::abs(tau.dot(qd))));
  }
}

TEST(Controllers, RuntimeFunctionReproducesThePdTermAndItsJacobian) {
  std::mt19937_64 rng(21);
  const PdTerm<3> pd = biped_pd();
  const Biped3dSystem built_in = pd_biped(pd);
  Biped3dControl ctl;
  ctl.runtime.hook = runtime_pd(pd);
  ctl.runtime = true;
  const Biped3dSystem runtime(Biped3d(Biped3dParams{}, 0.0), ctl, FallLimits{});
  const HybridSimulator<Biped3dSystem> a(built_in, tight()), b(runtime, tight());
  for (int k = 0; k < 10; ++k) {
    const Biped3dSystem::State x = random_state<6>(rng);
    const Mode mode{k % 2 ? 1 : -1, true, k % 3 == 0};
    const double t = 0.07 * k;
    EXPECT_EQ(a.field(t, x, mode), b.field(t, x, mode));  // the same arithmetic, bit for bit
    const HybridSimulator<Biped3dSystem>::Jacobian Ja = a.field_jacobian(t, x, mode), Jb = b.field_jacobian(t, x, mode);
    // the PD is linear in the state: central differences are exact up to rounding, eps |tau| / h
    EXPECT_LT((Ja - Jb).cwiseAbs().maxCoeff(), 1e-6 * (1.0 + Ja.cwiseAbs().maxCoeff())) << k;
  }
}

// The same PD on a described walker: the compass gait's coordinates (stance and swing angles)
// through DerivedSystem<..., JointControl<2>>.
using ControlledCompass = DerivedSystem<CompassGaitDescription, JointControl<2>>;

ControlledCompass controlled_compass(double kp, double kd) {
  JointControl<2> ctl;
  ctl.pd = true;
  ctl.pd.kp = Eigen::Vector2d(0.0, kp);
  ctl.pd.kd = Eigen::Vector2d(0.0, kd);
  ctl.pd.q_ref = Eigen::Vector2d(0.0, 0.3);
  ctl.pd.qd_ref = Eigen::Vector2d(0.0, -0.4);
  return ControlledCompass(ControlledCompass::Model(CompassGaitDescription(), 0.0523598775598), FallLimits{}, ctl);
}

TEST(Controllers, PdOnADescribedWalkerPowerBalance) {
  std::mt19937_64 rng(22);
  const ControlledCompass sys = controlled_compass(5.0, 0.5);
  const auto& m = sys.model();
  for (int k = 0; k < 20; ++k) {
    const ControlledCompass::State x = random_state<4>(rng);
    const Mode mode{1, false, false};
    const double t = 0.1 * k;
    ControlledCompass::State xd;
    ControlledCompass::UserTorque tq;
    sys.rhs<double>(t, x, mode, xd, &tq);
    const Eigen::Vector2d q = x.head<2>(), qd = x.tail<2>();
    const Eigen::Vector2d residual =
        m.mass_matrix(q, 1) * xd.tail<2>() + m.coriolis(q, qd, 1) * qd + m.gravity(q, 1) - tq.user;
    EXPECT_LT(residual.norm(), 1e-10 * (1.0 + tq.user.norm()));
    EXPECT_NEAR(tq.user[1], 5.0 * (0.3 - 0.4 * t - q[1]) + 0.5 * (-0.4 - qd[1]), 1e-12);
    const double h = 1e-6;
    const double dE = (m.energy(Eigen::Vector2d((x + h * xd).head<2>()), Eigen::Vector2d((x + h * xd).tail<2>()), 1) -
                       m.energy(Eigen::Vector2d((x - h * xd).head<2>()), Eigen::Vector2d((x - h * xd).tail<2>()), 1)) /
                      (2.0 * h);
    EXPECT_NEAR(dE, tq.user.dot(qd), 1e-6 * (1.0 + std::abs(tq.user.dot(qd))));
  }
}

TEST(Controllers, PdOnADescribedWalkerExactStepJacobianEqualsFiniteDifferences) {
  HybridSimulator<ControlledCompass> sim(controlled_compass(2.0, 0.2), tight());
  const ControlledCompass::State x0(-0.2, 0.4, 1.0, -0.5);  // the compass gait's default start
  const auto r = expect_exact_step_jacobian_equals_differences(sim, x0);
  // and the PD changed the step: the passive walker's Jacobian is another one
  HybridSimulator<DerivedSystem<CompassGaitDescription>> passive(
      DerivedSystem<CompassGaitDescription>(DerivedModel<CompassGaitDescription>(CompassGaitDescription(), 0.0523598775598),
                                            FallLimits{}),
      tight());
  const auto rp = passive.step(x0, Mode{}, true);
  ASSERT_EQ(rp.outcome, Outcome::kWalking);
  EXPECT_GT((rp.jacobian - r.jacobian).cwiseAbs().maxCoeff(), 1e-3);
}

// The hip lock is a term made of an event: its guard (qd3, armed, not locked) is the simulator's
// kHipLock root, and its declared reset (qd3 = 0, locked) is the state the simulator continues from.
TEST(Controllers, HipLockTermDeclaresTheLockTheSimulatorApplies) {
  Biped3dControl ctl;
  ctl.decoupling = true;
  ctl.gravity = true;
  ctl.energy_feedback = true;
  ctl.hip_lock = true;
  ctl.energy_feedback.params.mu = -5.32393227185;
  ctl.energy_feedback.params.E0 = 150.348626733;
  const Biped3dSystem sys(Biped3d(Biped3dParams{}, 0.0), ctl, FallLimits{});
  HybridSimulator<Biped3dSystem> sim(sys, tight());
  const Biped3dSystem::State x0 = (Biped3dSystem::State() << 0.000847345587477, -0.19, 0.381341321151, -0.540275628865,
                                   0.819416616595, -0.375864423531).finished();
  const auto r = sim.segment(x0, Mode{1, false, false}, 0.0, SegmentEnd::kHipLock, 0.0);
  ASSERT_EQ(r.outcome, Outcome::kWalking) << r.detail;
  EXPECT_TRUE(r.mode_minus.armed && !r.mode_minus.locked);
  EXPECT_LT(std::abs(sys.guard<double>(Biped3dSystem::kHipLock, r.x_minus, r.mode_minus)), 1e-9);  // on the guard
  Biped3dSystem::State x = r.x_minus;
  Mode m = r.mode_minus;
  HipLockTerm::reset(x, m);
  EXPECT_EQ(x, r.x_plus);
  EXPECT_TRUE(m.locked && r.mode_plus.locked);
  // locked: the guard is off, and the field keeps qd3 = 0 (qdd3 = 0, the constraint of Eqs. 19-21)
  EXPECT_EQ(sys.guard<double>(Biped3dSystem::kHipLock, x, m), 1.0);
  EXPECT_EQ(sim.field(r.t_end, x, m)[5], 0.0);
}

// A user's term with an event of its own (control/controller.hpp): a PD on the hip whose reference
// switches from `before` to `after` when the stance leg passes the ground normal (q_stance = 0),
// declared as the term's guard; its reset keeps the state (mode.term_event switches the reference).
struct SwitchingHipPd : ControlTerm {
  using ControlTerm::operator=;
  static const char* name() { return "switching_hip_pd"; }
  static constexpr int channel = kUserTorque;
  static constexpr int event_root = EventLayout::kTermEvent;
  double kp = 2.0, kd = 0.2, before = 0.2, after = -0.4;  // [N m/rad], [N m s/rad], [rad]
  bool switches = true;  // false: the same PD without its event (the reference stays `before`)
  template <class T, class Plant>
  Eigen::Matrix<T, 2, 1> torque(const Plant&, const ControlInput<T, 2>& in) const {
    const double r = in.mode.term_event ? after : before;
    return Eigen::Matrix<T, 2, 1>(T(0.0), kp * (r - in.q[1]) - kd * in.qd[1]);
  }
  template <class T, class X>
  T guard(const X& x, const Mode&) const {
    return switches ? T(x[0]) : T(1.0);
  }
  template <class X>
  void reset(X&, Mode&) const {}
};
struct SwitchingControl {
  SwitchingHipPd hip;
  template <class F> void for_each_term(F&& f) const { f(hip); }
  bool any() const { return hip.on; }
  bool time_dependent() const { return false; }
};
using SwitchingCompass = DerivedSystem<CompassGaitDescription, SwitchingControl>;

SwitchingCompass switching_compass(bool switches) {
  SwitchingControl ctl;
  ctl.hip = true;
  ctl.hip.switches = switches;
  return SwitchingCompass(SwitchingCompass::Model(CompassGaitDescription(), 0.0523598775598), FallLimits{}, ctl);
}

// The step computed independently of the simulator's event handling: fixed-step RK4 on the system's
// field, each event (legs pass upward, the term's event either way, heel strike downward) located by
// bisection on the step size and applied by hand; the heel strike's reset ends it.
SwitchingCompass::State rk4_step(const SwitchingCompass& sys, const SwitchingCompass::State& x0, double& t_switch) {
  using State = SwitchingCompass::State;
  Mode mode;
  const auto f = [&](const State& y) {
    State d;
    sys.rhs<double>(0.0, y, mode, d);
    return d;
  };
  const auto rk4 = [&](const State& y, double h) {
    const State k1 = f(y), k2 = f(y + 0.5 * h * k1), k3 = f(y + 0.5 * h * k2), k4 = f(y + h * k3);
    return State(y + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4));
  };
  const int roots[3] = {SwitchingCompass::kLegsPass, SwitchingCompass::kTermEvent, SwitchingCompass::kHeelStrike};
  const int dirs[3] = {1, 0, -1};
  const auto crosses = [&](int k, const State& a, const State& b) {
    const double ga = sys.guard<double>(roots[k], a, mode), gb = sys.guard<double>(roots[k], b, mode);
    return dirs[k] >= 0 && ga < 0 && gb >= 0 ? true : dirs[k] <= 0 && ga > 0 && gb <= 0;
  };
  State x = x0;
  double t = 0.0;
  const double h = 2e-4;
  t_switch = -1.0;
  while (t < 5.0) {
    const State y = rk4(x, h);
    int first = -1;
    double tau_first = h;
    for (int k = 0; k < 3; ++k) {
      if (!crosses(k, x, y)) continue;
      double lo = 0.0, hi = h;
      while (hi - lo > 1e-15) {
        const double mid = 0.5 * (lo + hi);
        (crosses(k, x, rk4(x, mid)) ? hi : lo) = mid;
      }
      if (hi <= tau_first) tau_first = hi, first = k;
    }
    if (first < 0) {
      x = y;
      t += h;
      continue;
    }
    x = rk4(x, tau_first);
    t += tau_first;
    if (roots[first] == SwitchingCompass::kLegsPass) mode.armed = true;
    if (roots[first] == SwitchingCompass::kTermEvent) {
      sys.event_reset<double>(SwitchingCompass::kTermEvent, x, mode);
      t_switch = t;
    }
    if (roots[first] == SwitchingCompass::kHeelStrike) return sys.reset<double>(x, mode);
  }
  ADD_FAILURE() << "no heel strike";
  return x;
}

TEST(Controllers, TermsOwnEventSwitchesTheReferenceAsAnIndependentIntegrationDoes) {
  const SwitchingCompass sys = switching_compass(true);
  HybridSimulator<SwitchingCompass> sim(sys, tight());
  const SwitchingCompass::State x0(-0.2, 0.4, 1.0, -0.5);
  const auto r = sim.step(x0, Mode{});
  ASSERT_EQ(r.outcome, Outcome::kWalking) << r.detail;
  ASSERT_GT(r.term_event_time, 0.0);
  EXPECT_TRUE(r.mode_minus.term_event);
  EXPECT_FALSE(r.mode_plus.term_event);  // the next step starts with the reference `before` again
  double t_switch = 0.0;
  const SwitchingCompass::State x_rk4 = rk4_step(sys, x0, t_switch);
  EXPECT_NEAR(r.term_event_time, t_switch, 1e-9);
  EXPECT_LT((r.x_plus - x_rk4).cwiseAbs().maxCoeff(), 1e-8) << r.x_plus.transpose() << "\n" << x_rk4.transpose();
  // the switch changed the step: the same PD without its event lands elsewhere
  HybridSimulator<SwitchingCompass> fixed(switching_compass(false), tight());
  const auto rf = fixed.step(x0, Mode{});
  ASSERT_EQ(rf.outcome, Outcome::kWalking) << rf.detail;
  EXPECT_EQ(rf.term_event_time, -1.0);
  EXPECT_GT((rf.x_plus - r.x_plus).cwiseAbs().maxCoeff(), 1e-3);
}

TEST(Controllers, TermsOwnEventExactStepJacobianEqualsFiniteDifferences) {
  HybridSimulator<SwitchingCompass> sim(switching_compass(true), tight());
  const SwitchingCompass::State x0(-0.2, 0.4, 1.0, -0.5);
  expect_exact_step_jacobian_equals_differences(sim, x0);
}
