// The inline Adams integrator (hybrid/adams_integrator.hpp): accuracy against an exact solution and
// its convergence with the tolerance, roots located in their directions only, a root function
// exactly zero at the start masked, output times that do not change the step sequence, a labelled
// error, and on the controlled 3D gait the same map and nearly the same steps as CVODES's Adams.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include <nvector/nvector_serial.h>

#include "stridemap/scenario/scenario.hpp"
#include "stridemap/hybrid/adams_integrator.hpp"
#include "stridemap/hybrid/cvodes_integrator.hpp"
#include "stridemap/returnmap/return_map.hpp"

using namespace stridemap;

namespace {
// y0' = y1, y1' = -y0 from (1, 0): y = (cos t, -sin t).
int oscillator(double, const double* y, double* yd, void*) {
  yd[0] = y[1];
  yd[1] = -y[0];
  return 0;
}
// g0 = cos t, reported falling only; g1 = cos t, rising only; g2 = -sin t (0 at the start), falling only.
void events(double, const double* y, double* g, void*) {
  g[0] = y[0];
  g[1] = y[0];
  g[2] = y[1];
}
const int kDirs[3] = {-1, +1, -1};

using Osc = AdamsIntegrator<2, 3>;

// the same problem for CVODES's Adams (the reference: the same method)
int oscillator_nv(double t, N_Vector y, N_Vector yd, void* ud) {
  return oscillator(t, N_VGetArrayPointer(y), N_VGetArrayPointer(yd), ud);
}
int events_nv(double t, N_Vector y, double* g, void* ud) {
  events(t, N_VGetArrayPointer(y), g, ud);
  return 0;
}

IntegratorOptions tol(double rtol) {
  IntegratorOptions o;
  o.rtol = rtol;
  o.atol = rtol;
  return o;
}

// Global error at T, by the inline integrator or by CVODES (every root stops; go on until T).
double error_at(double rtol, double T, bool cvodes = false) {
  double y[2] = {1.0, 0.0}, t = 0.0;
  const int dirs[3] = {0, 0, 0};
  std::unique_ptr<ModeIntegrator> integ;
  if (cvodes)
    integ = std::make_unique<CvodesIntegrator>(2, 3, &oscillator_nv, &events_nv, dirs, nullptr, tol(rtol));
  else
    integ = std::make_unique<Osc>(&oscillator, &events, dirs, nullptr, tol(rtol));
  integ->reinit(0.0, y);
  while (integ->advance(T, t, y) == ModeIntegrator::Status::kRoot) {
  }
  EXPECT_DOUBLE_EQ(t, T);
  return std::hypot(y[0] - std::cos(T), y[1] + std::sin(T));
}
}  // namespace

TEST(AdamsIntegrator, AccurateAsCvodesAndConvergesWithTheTolerance) {
  for (double rtol : {1e-8, 1e-11}) {
    const double e = error_at(rtol, 10.0), ec = error_at(rtol, 10.0, true);
    // the same method, but not the same first step (CVODE's cvHin iterates its estimate of y''
    // differently), so not the same step sequence: as accurate as CVODES, not to the bit. Measured
    // at rtol 1e-8 / 1e-11: 1.12e-6 / 3.15e-9 (124 / 372 steps) against CVODES's 7.5e-7 / 1.6e-9
    // (206 / 677 steps)
    EXPECT_LT(e, 3.0 * ec) << rtol;
    EXPECT_GT(e, ec / 3.0) << rtol;
  }
  EXPECT_GT(error_at(1e-8, 10.0) / error_at(1e-11, 10.0), 100.0);  // 1000x tighter: 356x smaller
}

TEST(AdamsIntegrator, RootsInTheirDirectionsOnlyAndMaskedAtAZeroStart) {
  Osc integ(&oscillator, &events, kDirs, nullptr, tol(1e-10));
  double y[2] = {1.0, 0.0}, t = 0.0;
  integ.reinit(0.0, y);
  std::vector<std::pair<double, int>> seen;
  while (integ.advance(10.0, t, y) == ModeIntegrator::Status::kRoot) {
    const int* f = integ.roots_found();
    for (int i = 0; i < 3; ++i)
      if (f[i]) seen.emplace_back(t, i);
  }
  // cos t falls through 0 at pi/2, 5pi/2; rises at 3pi/2; -sin t falls at 2pi (not at its zero start)
  const std::vector<std::pair<double, int>> expected = {
      {M_PI / 2, 0}, {3 * M_PI / 2, 1}, {2 * M_PI, 2}, {5 * M_PI / 2, 0}};
  ASSERT_EQ(seen.size(), expected.size());
  for (size_t k = 0; k < seen.size(); ++k) {
    // located to the solution's own accuracy (its global error ~1e-9 here, |g'| = 1)
    EXPECT_NEAR(seen[k].first, expected[k].first, 1e-8) << k;
    EXPECT_EQ(seen[k].second, expected[k].second) << k;
  }
}

TEST(AdamsIntegrator, OutputTimesDoNotChangeTheSteps) {
  // the integration runs past an output time and interpolates back (as CVODES in normal mode), so
  // asking for outputs leaves the result at the end bit-identical
  double ya[2] = {1.0, 0.0}, yb[2] = {1.0, 0.0}, t = 0.0;
  Osc a(&oscillator, &events, nullptr, nullptr, tol(1e-10)), b(&oscillator, &events, nullptr, nullptr, tol(1e-10));
  a.reinit(0.0, ya);
  b.reinit(0.0, yb);
  // the first output time bounds the first step (CVODE's initial step rule): the same for both
  while (a.advance(0.013, t, ya) == ModeIntegrator::Status::kRoot) {
  }
  while (a.advance(7.0, t, ya) == ModeIntegrator::Status::kRoot) {
  }
  for (double tout = 0.013; tout < 7.0; tout += 0.013) {
    while (b.advance(tout, t, yb) == ModeIntegrator::Status::kRoot) {
    }
    EXPECT_NEAR(yb[0], std::cos(tout), 2e-8);  // the global error there, ~1e-8 (dense output adds no visible error)
  }
  while (b.advance(7.0, t, yb) == ModeIntegrator::Status::kRoot) {
  }
  EXPECT_EQ(ya[0], yb[0]);
  EXPECT_EQ(ya[1], yb[1]);
  EXPECT_EQ(a.stats().steps, b.stats().steps);
  EXPECT_EQ(a.stats().rhs_evals, b.stats().rhs_evals);
}

TEST(AdamsIntegrator, StepLimitIsALabelledError) {
  IntegratorOptions o = tol(1e-10);
  o.max_steps = 5;
  Osc integ(&oscillator, &events, kDirs, nullptr, o);
  double y[2] = {1.0, 0.0}, t = 0.0;
  integ.reinit(0.0, y);
  ModeIntegrator::Status s;
  while ((s = integ.advance(10.0, t, y)) == ModeIntegrator::Status::kRoot) {
  }
  EXPECT_EQ(s, ModeIntegrator::Status::kError);
  EXPECT_NE(integ.last_error().find("max_steps"), std::string::npos) << integ.last_error();
}

TEST(AdamsIntegrator, SameStrideMapAsCvodesAdams) {
  // the same method as CVODES's Adams: on the controlled 3D gait the stride map agrees far inside
  // the tolerance, with (up to rounding in the step-size decisions) the same steps
  Config c = Config::from_file(std::string(STRIDEMAP_DATA_DIR) + "/controlled_spline.yaml");
  c.set_value("integrator.method", std::string("adams"));
  auto cv = make_return_map(c);
  c.set_value("integrator.method", std::string("adams_inline"));
  auto in = make_return_map(c);
  const Eigen::VectorXd x = cv->initial_state();
  const MapEvaluation a = cv->evaluate(x, false), b = in->evaluate(x, false);
  ASSERT_EQ(a.outcome, Outcome::kWalking);
  ASSERT_EQ(b.outcome, Outcome::kWalking);
  EXPECT_LT((a.x_next - b.x_next).lpNorm<Eigen::Infinity>(), 1e-8);
  EXPECT_NEAR(double(b.stats.steps), double(a.stats.steps), 0.02 * double(a.stats.steps));
  EXPECT_NEAR(double(b.stats.rhs_evals), double(a.stats.rhs_evals), 0.02 * double(a.stats.rhs_evals));
}

TEST(AdamsIntegrator, ZeroLengthRequestReturnsTheStart) {
  // a request for the start time itself (a zero-length time slice) integrates nothing
  Osc integ(&oscillator, &events, kDirs, nullptr, tol(1e-10));
  double y[2] = {1.0, 0.0}, t = -1.0;
  integ.reinit(0.0, y);
  EXPECT_EQ(integ.advance(0.0, t, y), ModeIntegrator::Status::kReachedTime);
  EXPECT_EQ(t, 0.0);
  EXPECT_EQ(y[0], 1.0);
  EXPECT_EQ(y[1], 0.0);
  EXPECT_EQ(integ.stats().rhs_evals, 0);
  EXPECT_EQ(integ.advance(1.0, t, y), ModeIntegrator::Status::kReachedTime);  // no root before pi/2
  EXPECT_NEAR(y[0], std::cos(1.0), 1e-8);  // then integrates as usual (global error at t = 1: 1.1e-9)
}
