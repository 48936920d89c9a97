// Variable-order, variable-step Adams-Moulton integration of one mode of a hybrid system with root
// finding, on fixed-size arrays: the algorithm of CVODE's Adams method (Brown, Byrne & Hindmarsh
// 1989, "VODE"; Hindmarsh et al. 2005, "SUNDIALS", ACM TOMS 31(3)), re-implemented so that a step
// costs little more than its right-hand-side evaluations.
//
// Why: the stride map of the controlled 3D gait takes ~286 Adams steps at rtol 1e-10 with ~1.8
// right-hand sides per step (114 ns each), and CVODES spends ~1.4 us per step on its own generic
// vector operations (function-pointer vector kernels, WRMS norms, Nordsieck updates on a
// 6-dimensional state), 87% of the stride map's time. The method here is the same (Nordsieck array,
// orders 1-12, fixed-point corrector with at most 3 iterations, error test and step/order selection
// with CVODE's constants); only the first step's size is estimated more simply than by cvHin, so
// the step sequences coincide where that estimate is bounded alike. Measured on the stride map:
// CVODES's 286 steps, 512 right-hand sides and 350 event-function evaluations exactly, the map
// equal to 1e-8, in 134 us against 468 us (bench/bench_stride_map.cpp).
//
//   Nordsieck array z_j = h^j y^(j) / j!, j = 0..q; prediction z <- z A (Pascal triangle);
//   correction y_n = z_0 + e, e = (h f(y_n) - z_1) / l_1 (fixed-point iteration), z_j += l_j e;
//   l and the error constants tq from the step-size history (cvSetAdams); local error |e| tq_2.
// Dense output between steps from the Nordsieck polynomial; roots of the event functions located
// on it by the Illinois method to (|t| + |h|) 100 eps, reported only in their directions, past the
// crossing (as CVODES does, so the next call does not find the same root); after a root the event
// functions are evaluated again at it (the caller may have changed their definition), and those
// exactly zero there are masked until they leave zero.
//
// With Sens, also the forward sensitivities S = dy/dy0 (N x N), staggered as CVODES's CV_STAGGERED:
// once the state's corrector has converged and passed its error test, the variational equation
// S' = J(t, y) S is corrected by fixed-point iteration with J evaluated once, at the corrected y_n
// (the equation is linear in S, so J does not change during the iteration), on its own Nordsieck
// array. With sensitivity error control the step is also accepted, and its size and order chosen,
// on S's local error (the maximum of the two norms, as CVODES with errconS; S weighted with the
// state's rtol and atol); without it the steps are exactly those of the state alone. One Jacobian
// of the field per step instead of CVODES's generic vector kernels over N + N^2 components.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <utility>

#include "stridemap/hybrid/integrator.hpp"

namespace stridemap {

template <int N, int NR, bool Sens = false>
class AdamsIntegrator final : public ModeIntegrator {
 public:
  using RhsFn = int (*)(double t, const double* y, double* ydot, void* user_data);  // 0 ok, >0 retry, <0 fail
  using RootFn = void (*)(double t, const double* y, double* g, void* user_data);
  // the field's Jacobian df/dy at (t, y), N x N column-major (Sens only); 0 ok, >0 retry, <0 fail
  using JacFn = int (*)(double t, const double* y, double* J, void* user_data);
  static constexpr int NS = Sens ? N * N : 1;

  AdamsIntegrator(RhsFn rhs, RootFn roots, const int* root_dirs, void* user_data, const IntegratorOptions& opt,
                  JacFn jac = nullptr, bool sens_error_control = true)
      : rhs_(rhs), roots_(roots), jac_(jac), ud_(user_data), rtol_(opt.rtol), atol_(opt.atol),
        max_steps_(opt.max_steps), errcon_s_(Sens && sens_error_control) {
    qmax_ = opt.max_order > 0 ? std::min(opt.max_order, kQmax) : kQmax;
    for (int i = 0; i < NR; ++i) dirs_[i] = root_dirs ? root_dirs[i] : 0;
  }

  bool supports_sensitivities() const override { return Sens; }

  // S(t) = dy(t)/dy0 for t within the last step (N x N, column-major), from its Nordsieck polynomial.
  bool sensitivities(double t, double* S) override {
    if constexpr (Sens) {
      interpolate_array(zs_, t, S);
      return true;
    } else {
      (void)t;
      (void)S;
      return false;
    }
  }

  bool reinit(double t0, const double* y0, const double* S0 = nullptr) override {
    tn_ = t0;
    std::memcpy(z_[0], y0, sizeof(double) * N);
    if constexpr (Sens) {
      if (S0) {
        std::memcpy(zs_[0], S0, sizeof(double) * NS);
      } else {
        for (int k = 0; k < NS; ++k) zs_[0][k] = k % (N + 1) == 0 ? 1.0 : 0.0;
      }
    }
    started_ = false;
    stats_ = IntegratorStats{};
    nst_ = 0;
    have_root_ = false;
    error_.clear();
    // event functions at the start; those exactly zero are masked until they leave zero
    roots_(t0, y0, glo_, ud_);
    ++stats_.root_evals;
    tlo_ = t0;
    for (int i = 0; i < NR; ++i) active_[i] = glo_[i] != 0.0;
    return true;
  }

  Status advance(double tout, double& t, double* y) override {
    for (int i = 0; i < NR; ++i) found_[i] = 0;
    if (!started_ && tout <= tn_) {  // nothing to integrate (a zero-length request)
      t = tn_;
      std::memcpy(y, z_[0], sizeof(double) * N);
      return Status::kReachedTime;
    }
    if (!started_ && !start(tout, t, y)) return Status::kError;
    if (have_root_) {  // re-evaluate the event functions at the last root, in the caller's current mode
      have_root_ = false;
      double yr[N];
      interpolate(tlo_, yr);
      roots_(tlo_, yr, glo_, ud_);
      ++stats_.root_evals;
      for (int i = 0; i < NR; ++i) active_[i] = glo_[i] != 0.0;
    }
    while (true) {
      if (nst_ > 0) {
        // the interval [tlo, thi] not yet searched for roots, ending at tout if the step passed it
        const bool past_tout = tn_ >= tout;
        const double thi = past_tout ? tout : tn_;
        if (thi > tlo_) {
          double* yhi = yhi_;
          double* ghi = ghi_;
          interpolate(thi, yhi);
          roots_(thi, yhi, ghi, ud_);
          ++stats_.root_evals;
          if (find_root(thi, ghi)) {
            t = tlo_;
            interpolate(tlo_, y);
            have_root_ = true;
            return Status::kRoot;
          }
          // no root: move the search's left end; unmask functions that left zero
          tlo_ = thi;
          for (int i = 0; i < NR; ++i) {
            glo_[i] = ghi[i];
            if (!active_[i] && ghi[i] != 0.0) active_[i] = true;
          }
        }
        if (past_tout) {
          t = tout;
          interpolate(tout, y);
          return Status::kReachedTime;
        }
      }
      if (nst_ >= max_steps_) return fail("AdamsIntegrator: more than integrator.max_steps steps");
      if (!step()) return Status::kError;
    }
  }

  const int* roots_found() const override { return found_; }
  IntegratorStats stats() const override { return stats_; }
  const std::string& last_error() const override { return error_; }

  // y(t) for t within the last step, from the Nordsieck polynomial.
  void interpolate(double t, double* y) const { interpolate_array(z_, t, y); }

 private:
  static constexpr int kQmax = 12;
  // CVODE's constants (cvode.c)
  static constexpr double kEtaMx1 = 10000.0, kEtaMx2 = 10.0, kEtaMx3 = 10.0, kEtaMxF = 0.2, kEtaMin = 0.1,
                          kEtaCF = 0.25, kAddon = 1e-6, kBias1 = 6.0, kBias2 = 6.0, kBias3 = 10.0,
                          kThresh = 1.5, kCrDown = 0.3, kRDiv = 2.0, kNlsCoef = 0.1;
  static constexpr int kMaxCor = 3, kMaxNef = 7, kMxNef1 = 3, kSmallNef = 2, kMaxNcf = 10, kSmallNst = 10,
                       kLongWait = 10;
  static constexpr double kUround = std::numeric_limits<double>::epsilon();
  // (1 / kThresh - kAddon)^L (1 + 1e-9) (prepare_next_step), L = 1 .. kQmax + 1
  static double keep_step_bound(int L) {
    double p = 1.0 + 1e-9;
    for (int k = 0; k < L; ++k) p *= 1.0 / kThresh - kAddon;
    return p;
  }

  template <int M>
  void interpolate_array(const double (&z)[kQmax + 1][M], double t, double* y) const {
    if (t == tn_) {  // the step's end, where every step checks the event functions: the polynomial is z_0
      std::memcpy(y, z[0], sizeof(double) * M);
      return;
    }
    const double s = (t - tn_) / h_;
    for (int i = 0; i < M; ++i) y[i] = z[q_][i];
    for (int j = q_ - 1; j >= 0; --j)
      for (int i = 0; i < M; ++i) y[i] = y[i] * s + z[j][i];
  }
  // Applies op(row j) to the state's Nordsieck rows and, with Sens, to the sensitivities'.
  template <class Op>
  void both(Op op) {
    op(z_, N);
    if constexpr (Sens) op(zs_, NS);
  }

  Status fail(const char* what) {
    error_ = what;
    return Status::kError;
  }
  bool fail_step(const std::string& what) {
    error_ = what + " at t = " + std::to_string(tn_) + ", h = " + std::to_string(h_);
    return false;
  }

  void set_weights() {
    for (int i = 0; i < N; ++i) ewt_[i] = 1.0 / (rtol_ * std::abs(z_[0][i]) + atol_);
    if constexpr (Sens)
      for (int k = 0; k < NS; ++k) ewts_[k] = 1.0 / (rtol_ * std::abs(zs_[0][k]) + atol_);
  }
  double wrms(const double* v) const { return std::sqrt(sum_squares_n<N>(v, ewt_) / N); }
  // the sensitivities' norm: CVODES's cvSensNorm (the largest column norm)
  double wrms_s(const double* v) const { return std::sqrt(sum_squares_s(v) / N); }
  // N wrms_s(v)^2: the largest column's sum of squares
  double sum_squares_s(const double* v) const {
    double m = 0.0;
    for (int c = 0; c < N; ++c) {
      double s = 0.0;
      for (int i = c * N; i < (c + 1) * N; ++i) {
        const double a = v[i] * ewts_[i];
        s += a * a;
      }
      m = std::max(m, s);
    }
    return m;
  }
  template <int M>
  static double sum_squares_n(const double* v, const double* w) {
    double s = 0.0;
    for (int i = 0; i < M; ++i) {
      const double a = v[i] * w[i];
      s += a * a;
    }
    return s;
  }
  // cvNlsFunctional's convergence test, del min(1, crate) <= tq4 with crate = max(0.3 crate,
  // del / delp), decided on sq = N del^2 (sum_squares) by multiplications alone, so that a correction's
  // decision waits on no square root or division (equal to the test on del but at exact ties).
  struct CorrectorTest {
    double bound;         // N tq4^2
    double crate2 = 1.0;  // crate^2
    double prev = 0.0;    // the last iteration's sq
    bool converged(int m, double sq) {
      if (m == 0) return sq <= bound;
      const double a = kCrDown * kCrDown * crate2;  // min(1, max(a, sq / prev)) sq <= bound
      const bool conv = sq <= bound || (a * sq <= bound && sq * sq <= bound * prev);
      crate2 = std::max(a, sq / prev);
      return conv;
    }
    // after iteration m - 1 failed: stop when out of iterations or diverging (del > 2 delp)
    bool give_up(int m, double sq) {
      const bool stop = m == kMaxCor || (m >= 2 && sq > kRDiv * kRDiv * prev);
      prev = sq;
      return stop;
    }
  };
  // zs_[1] = h J(t, y) S for the S of zs_[0] (the start and an order-1 reload)
  bool load_sensitivity_slope(double t, const double* y) {
    if constexpr (Sens) {
      const int r = jac_(t, y, jac_buf_, ud_);
      ++stats_.jac_evals;
      if (r != 0) return false;
      multiply(jac_buf_, zs_[0], zs_[1]);
      for (int k = 0; k < NS; ++k) zs_[1][k] *= h_;
    } else {
      (void)t;
      (void)y;
    }
    return true;
  }
  // C = A B for N x N column-major A, B
  static void multiply(const double* A, const double* B, double* C) {
    for (int c = 0; c < N; ++c) {
      double* col = C + c * N;
      for (int i = 0; i < N; ++i) col[i] = 0.0;
      for (int k = 0; k < N; ++k) {
        const double b = B[c * N + k];
        for (int i = 0; i < N; ++i) col[i] += A[k * N + i] * b;
      }
    }
  }

  // First step: f(t0, y0) and the initial step size (CVODE's cvHin, simplified: the step whose
  // order-1 local error h^2 |y''| / 2 is half the tolerance, |y''| from a difference of f).
  bool start(double tout, double& t, double* y) {
    set_weights();
    double f0[N];
    const int r = rhs_(tn_, z_[0], f0, ud_);
    ++stats_.rhs_evals;
    if (r != 0) {
      t = tn_;
      std::memcpy(y, z_[0], sizeof(double) * N);
      return fail_step("AdamsIntegrator: the right-hand side failed at the initial point");
    }
    const double tdist = std::abs(tout - tn_);
    const double hlb = 100.0 * kUround * std::max(std::abs(tn_), std::abs(tout));
    double hub = 0.1 * tdist;
    for (int i = 0; i < N; ++i)  // no component may move by more than a tenth of itself (cvUpperBoundH0)
      if (f0[i] != 0.0) hub = std::min(hub, (0.1 * std::abs(z_[0][i]) + atol_) / std::abs(f0[i]));
    hub = std::max(hub, hlb);
    double hg = std::sqrt(hlb * hub);
    for (int it = 0; it < 4; ++it) {
      double yt[N], f1[N], d[N];
      for (int i = 0; i < N; ++i) yt[i] = z_[0][i] + hg * f0[i];
      if (rhs_(tn_ + hg, yt, f1, ud_) != 0) {
        ++stats_.rhs_evals;
        hg *= 0.2;
        continue;
      }
      ++stats_.rhs_evals;
      for (int i = 0; i < N; ++i) d[i] = (f1[i] - f0[i]) / hg;
      const double ydd = wrms(d);
      const double hnew = ydd * hub * hub > 2.0 ? std::sqrt(2.0 / ydd) : std::sqrt(hg * hub);
      const double ratio = hnew / hg;
      hg = hnew;
      if (ratio > 0.5 && ratio < 2.0) break;
    }
    h_ = std::clamp(0.5 * hg, hlb, hub);
    hscale_ = h_;
    for (int i = 0; i < N; ++i) z_[1][i] = h_ * f0[i];
    for (int j = 2; j <= kQmax; ++j)
      for (int i = 0; i < N; ++i) z_[j][i] = 0.0;
    if constexpr (Sens) {
      if (!load_sensitivity_slope(tn_, z_[0])) {
        t = tn_;
        std::memcpy(y, z_[0], sizeof(double) * N);
        return fail_step("AdamsIntegrator: the field's Jacobian failed at the initial point");
      }
      for (int j = 2; j <= kQmax; ++j)
        for (int k = 0; k < NS; ++k) zs_[j][k] = 0.0;
    }
    q_ = 1;
    L_ = 2;
    qwait_ = L_;
    etamax_ = kEtaMx1;
    hprime_ = h_;
    qprime_ = q_;
    for (double& v : tau_) v = 0.0;
    saved_tq5_ = 0.0;
    tlo_ = tn_;
    started_ = true;
    return true;
  }

  // One successful step (cvStep) or an error.
  bool step() {
    const double saved_t = tn_;
    int ncf = 0, nef = 0;
    if (nst_ > 0) set_weights();
    if (nst_ > 0 && hprime_ != h_) adjust_params();
    double dsm = 0.0;
    while (true) {
      if (std::abs(h_) <= 16.0 * kUround * std::abs(tn_)) return fail_step("AdamsIntegrator: step size too small");
      predict();
      set_coefficients();
      int nflag = correct();
      if (nflag == 0) {
        dsm = acnrm_ * tq_[2];
        if (Sens && dsm <= 1.0) {  // staggered: the sensitivities once the state has passed
          nflag = correct_sensitivities();
          if (nflag == 0 && errcon_s_) dsm = std::max(dsm, acnrm_s_ * tq_[2]);
        }
      }
      if (nflag != 0) {  // corrector failure (or a recoverable right-hand-side failure)
        restore(saved_t);
        if (nflag < 0) return fail_step("AdamsIntegrator: the right-hand side failed");
        ++ncf;
        etamax_ = 1.0;
        if (ncf == kMaxNcf)
          return fail_step(nflag == 2 ? "AdamsIntegrator: repeated recoverable right-hand-side failures"
                                      : "AdamsIntegrator: the corrector failed repeatedly");
        eta_ = kEtaCF;
        rescale();
        continue;
      }
      if (dsm <= 1.0) break;
      // error test failed
      ++nef;
      restore(saved_t);
      if (nef == kMaxNef) return fail_step("AdamsIntegrator: the error test failed repeatedly");
      etamax_ = 1.0;
      if (nef <= kMxNef1) {
        eta_ = 1.0 / (std::pow(kBias2 * dsm, 1.0 / L_) + kAddon);
        eta_ = std::max(kEtaMin, eta_);
        if (nef >= kSmallNef) eta_ = std::min(eta_, kEtaMxF);
        rescale();
        continue;
      }
      if (q_ > 1) {
        eta_ = kEtaMin;
        adjust_order(-1);
        L_ = q_;
        --q_;
        qwait_ = L_;
        rescale();
        continue;
      }
      // order 1 already: reload z_1 from scratch
      eta_ = kEtaMin;
      h_ *= eta_;
      hscale_ = h_;
      qwait_ = kLongWait;
      double f[N];
      const int r = rhs_(tn_, z_[0], f, ud_);
      ++stats_.rhs_evals;
      if (r != 0) return fail_step("AdamsIntegrator: the right-hand side failed");
      for (int i = 0; i < N; ++i) z_[1][i] = h_ * f[i];
      if (!load_sensitivity_slope(tn_, z_[0])) return fail_step("AdamsIntegrator: the field's Jacobian failed");
    }
    complete_step();
    prepare_next_step(dsm);
    etamax_ = nst_ <= kSmallNst ? kEtaMx2 : kEtaMx3;
    ++stats_.steps;
    return true;
  }

  void predict() {
    tn_ += h_;
    predict_array(z_);
    if constexpr (Sens) predict_array(zs_);
  }
  // The Nordsieck prediction z_j <- sum_{i >= j} C(i, j) z_i (the Pascal triangle of sums), two columns
  // at a time with the q + 1 rows held in registers: q + 1 loads and stores a column pair instead of
  // q (q + 1) / 2 (the stores bound the row-by-row form: ~40% of the sensitivities' step time).
  template <int M>
  void predict_array(double (&z)[kQmax + 1][M]) const {
    predict_dispatch(z, std::make_integer_sequence<int, kQmax + 1>{});
  }
  template <int M, int... Q>
  void predict_dispatch(double (&z)[kQmax + 1][M], std::integer_sequence<int, Q...>) const {
    ((q_ == Q ? (predict_order<Q, M>(z), true) : false) || ...);
  }
  template <int Q, int M>
  static void predict_order(double (&z)[kQmax + 1][M]) {
    constexpr int kPairs = M / 2;
    for (int c = 0; c < kPairs; ++c) predict_columns<Q, 2>(z, 2 * c);
    if constexpr (M % 2 != 0) predict_columns<Q, 1>(z, M - 1);
  }
  template <int Q, int W, int M>
  static inline __attribute__((always_inline)) void predict_columns(double (&z)[kQmax + 1][M], int c) {
    double r[Q + 1][W];
#pragma GCC unroll 16
    for (int j = 0; j <= Q; ++j)
#pragma GCC unroll 2
      for (int w = 0; w < W; ++w) r[j][w] = z[j][c + w];
#pragma GCC unroll 16
    for (int k = 1; k <= Q; ++k)
#pragma GCC unroll 16
      for (int j = Q; j >= k; --j)
#pragma GCC unroll 2
        for (int w = 0; w < W; ++w) r[j - 1][w] += r[j][w];
#pragma GCC unroll 16
    for (int j = 0; j <= Q; ++j)
#pragma GCC unroll 2
      for (int w = 0; w < W; ++w) z[j][c + w] = r[j][w];
  }
  void restore(double saved_t) {
    tn_ = saved_t;
    both([this](auto& z, int n) {
      for (int k = 1; k <= q_; ++k)
        for (int j = q_; j >= k; --j)
          for (int i = 0; i < n; ++i) z[j - 1][i] -= z[j][i];
    });
  }
  void rescale() {
    both([this](auto& z, int n) {
      double factor = eta_;
      for (int j = 1; j <= q_; ++j) {
        for (int i = 0; i < n; ++i) z[j][i] *= factor;
        factor *= eta_;
      }
    });
    h_ = hscale_ * eta_;
    hscale_ = h_;
  }
  void adjust_params() {
    if (qprime_ != q_) {
      adjust_order(qprime_ - q_);
      q_ = qprime_;
      L_ = q_ + 1;
      qwait_ = L_;
    }
    eta_ = hprime_ / h_;
    rescale();
  }
  // cvAdjustAdams: an order increase adds a zero column; a decrease corrects z_2..z_{q-1} by
  // multiples of z_q (the coefficients of x^2 (x + xi_1) ... (x + xi_{q-2}) integrated).
  void adjust_order(int deltaq) {
    if (q_ == 2 && deltaq != 1) return;
    if (deltaq == 1) {
      both([this](auto& z, int n) {
        for (int i = 0; i < n; ++i) z[L_][i] = 0.0;
      });
      return;
    }
    double l[kQmax + 2] = {0.0};
    l[1] = 1.0;
    double hsum = 0.0;
    for (int j = 1; j <= q_ - 2; ++j) {
      hsum += tau_[j];
      const double xi = hsum / hscale_;
      for (int i = j + 1; i >= 1; --i) l[i] = l[i] * xi + l[i - 1];
    }
    for (int j = 1; j <= q_ - 2; ++j) l[j + 1] = q_ * (l[j] / (j + 1));
    both([&](auto& z, int n) {
      for (int j = 2; j < q_; ++j)
        for (int i = 0; i < n; ++i) z[j][i] -= l[j] * z[q_][i];
    });
  }

  static double alt_sum(int iend, const double* a, int k) {
    if (iend < 0) return 0.0;
    double sum = 0.0;
    int sign = 1;
    for (int i = 0; i <= iend; ++i) {
      sum += sign * (a[i] / (i + k));
      sign = -sign;
    }
    return sum;
  }
  // cvSetAdams: l (the corrector polynomial) and tq (error constants) from the step history.
  // The coefficients depend on q, L, h and the step history tau_1..tau_{q-1} alone (tq_1 and tq_3 are
  // updated only when qwait = 1): while those repeat, as they do while the step size stays put, the last
  // ones are reused, unchanged to the bit (the O(q^2) recurrence and its ~25 divisions were a third of
  // the step's own cost on the planar walkers).
  bool coefficients_current() const {
    if (q_ != coef_q_ || L_ != coef_L_ || h_ != coef_h_ || (qwait_ == 1 && !coef_qwait1_)) return false;
    for (int j = 1; j < q_; ++j)
      if (tau_[j] != coef_tau_[j]) return false;
    return true;
  }
  void set_coefficients() {
    if (coefficients_current()) return;
    coef_q_ = q_;
    coef_L_ = L_;
    coef_h_ = h_;
    coef_qwait1_ = qwait_ == 1;
    for (int j = 1; j < q_; ++j) coef_tau_[j] = tau_[j];
    if (q_ == 1) {
      l_[0] = l_[1] = tq_[1] = tq_[5] = 1.0;
      tq_[2] = 0.5;
      tq_[3] = 1.0 / 12.0;
      tq_[4] = kNlsCoef / tq_[2];
    } else {
      double m[kQmax + 2] = {0.0}, M[3];
      double hsum = h_;
      m[0] = 1.0;
      for (int j = 1; j < q_; ++j) {
        if (j == q_ - 1 && qwait_ == 1) {
          const double sum = alt_sum(q_ - 2, m, 2);
          tq_[1] = q_ * sum / m[q_ - 2];
        }
        const double xi_inv = h_ / hsum;
        for (int i = j; i >= 1; --i) m[i] += m[i - 1] * xi_inv;
        hsum += tau_[j];
      }
      M[0] = alt_sum(q_ - 1, m, 1);
      M[1] = alt_sum(q_ - 1, m, 2);
      const double M0_inv = 1.0 / M[0];
      l_[0] = 1.0;
      for (int i = 1; i <= q_; ++i) l_[i] = M0_inv * (m[i - 1] / i);
      const double xi = hsum / h_, xi_inv = 1.0 / xi;
      tq_[2] = M[1] * M0_inv / xi;
      tq_[5] = xi / l_[q_];
      if (qwait_ == 1) {
        for (int i = q_; i >= 1; --i) m[i] += m[i - 1] * xi_inv;
        M[2] = alt_sum(q_, m, 2);
        tq_[3] = M[2] * M0_inv / L_;
      }
      tq_[4] = kNlsCoef / tq_[2];
    }
    rl1_ = 1.0 / l_[1];
  }

  // Fixed-point corrector (cvNlsFunctional): 0 converged, 1 no convergence, 2 recoverable
  // right-hand-side failure, -1 unrecoverable.
  int correct() {
    double* f = f_;
    double* corr = corr_;
    int r = rhs_(tn_, z_[0], f, ud_);
    ++stats_.rhs_evals;
    if (r != 0) return r < 0 ? -1 : 2;
    for (int i = 0; i < N; ++i) acor_[i] = 0.0;
    CorrectorTest test{N * tq_[4] * tq_[4]};
    for (int m = 0;; ) {
      // the norm's sum taken as the differences are formed (sum_squares_n's order): stored and read
      // back, 8-byte stores under 16-byte loads, they stalled the step
      double sq = 0.0;
      for (int i = 0; i < N; ++i) {
        corr[i] = rl1_ * (h_ * f[i] - z_[1][i]);
        y_[i] = z_[0][i] + corr[i];
        const double a = (corr[i] - acor_[i]) * ewt_[i];
        sq += a * a;
      }
      for (int i = 0; i < N; ++i) acor_[i] = corr[i];
      if (test.converged(m, sq)) {
        acnrm_ = m == 0 ? std::sqrt(sq / N) : wrms(acor_);
        return 0;
      }
      if (test.give_up(++m, sq)) return 1;
      r = rhs_(tn_, y_, f, ud_);
      ++stats_.rhs_evals;
      if (r != 0) return r < 0 ? -1 : 2;
    }
  }

  // The sensitivities' fixed-point corrector with J = df/dy at the corrected (t_n, y_n): the same
  // convergence test as the state's, on the sensitivities' norm. Codes as correct().
  int correct_sensitivities() {
    if constexpr (Sens) {
      const int r = jac_(tn_, y_, jac_buf_, ud_);
      ++stats_.jac_evals;
      if (r != 0) return r < 0 ? -1 : 2;
      double* S = s_iterate_;
      double* f = s_field_;
      CorrectorTest test{N * tq_[4] * tq_[4]};
      for (int m = 0;;) {
        multiply(jac_buf_, m == 0 ? zs_[0] : S, f);  // the first iterate is the prediction
        ++stats_.sens_rhs_evals;
        double sq = 0.0;  // sum_squares_s, taken as the differences are formed (as in correct())
        for (int c = 0; c < N; ++c) {
          double col = 0.0;
          for (int k = c * N; k < (c + 1) * N; ++k) {
            const double corr = rl1_ * (h_ * f[k] - zs_[1][k]);
            S[k] = zs_[0][k] + corr;
            const double a = (m == 0 ? corr : corr - acors_[k]) * ewts_[k];
            acors_[k] = corr;
            col += a * a;
          }
          sq = std::max(sq, col);
        }
        if (test.converged(m, sq)) {
          acnrm_s_ = m == 0 ? std::sqrt(sq / N) : wrms_s(acors_);
          return 0;
        }
        if (test.give_up(++m, sq)) return 1;
      }
    }
    return 0;
  }

  void complete_step() {
    ++nst_;
    for (int i = q_; i >= 2; --i) tau_[i] = tau_[i - 1];
    if (q_ == 1 && nst_ > 1) tau_[2] = tau_[1];
    tau_[1] = h_;
    for (int j = 0; j <= q_; ++j)
      for (int i = 0; i < N; ++i) z_[j][i] += l_[j] * acor_[i];
    if constexpr (Sens)
      for (int j = 0; j <= q_; ++j)
        for (int k = 0; k < NS; ++k) zs_[j][k] += l_[j] * acors_[k];
    --qwait_;
    if (qwait_ == 1 && q_ != qmax_) {
      for (int i = 0; i < N; ++i) z_[qmax_][i] = acor_[i];
      if constexpr (Sens) std::memcpy(zs_[qmax_], acors_, sizeof(double) * NS);
      saved_tq5_ = tq_[5];
    }
  }

  void prepare_next_step(double dsm) {
    if (etamax_ == 1.0) {
      qwait_ = std::max(qwait_, 2);
      qprime_ = q_;
      hprime_ = h_;
      eta_ = 1.0;
      return;
    }
    if (qwait_ != 0) {
      qprime_ = q_;
      // eta_q = 1 / ((6 dsm)^(1/L) + 1e-6) below kThresh keeps the step: decided without the power
      // where 6 dsm is above (1 / kThresh - 1e-6)^L by more than the power's rounding (most steps)
      if (kBias2 * dsm > keep_step_bound(L_)) {
        eta_ = 1.0;
        hprime_ = h_;
        return;
      }
      eta_ = 1.0 / (std::pow(kBias2 * dsm, 1.0 / L_) + kAddon);
      set_eta();
      return;
    }
    // The order-selection step: the three candidates' etas (q - 1, q, q + 1; an absent one is 0), each
    // eta = 1 / (base^(1/L) + 1e-6) for its own base and L. When every base clears its bound, all are
    // below kThresh and the step and order are kept, without the powers.
    qwait_ = 2;
    double base_m1 = -1.0, base_p1 = -1.0;  // < 0: no such candidate
    if (q_ > 1) {
      double ddn = wrms(z_[q_]) * tq_[1];
      if constexpr (Sens)  // compiled only where zs_ holds N x N sensitivities
        if (errcon_s_) ddn = std::max(ddn, wrms_s(zs_[q_]) * tq_[1]);
      base_m1 = kBias1 * ddn;
    }
    if (q_ != qmax_ && saved_tq5_ != 0.0) {
      const double ratio = h_ / tau_[2];  // 1 while the step size stays put: pow(1, L) is exactly 1
      const double cquot = (tq_[5] / saved_tq5_) * (ratio == 1.0 ? 1.0 : std::pow(ratio, L_));
      double* d = corr_;  // free between steps
      for (int i = 0; i < N; ++i) d[i] = acor_[i] - cquot * z_[qmax_][i];
      double dup = wrms(d) * tq_[3];
      if constexpr (Sens)
        if (errcon_s_) {
          double* ds = s_field_;  // free between steps
          for (int k = 0; k < NS; ++k) ds[k] = acors_[k] - cquot * zs_[qmax_][k];
          dup = std::max(dup, wrms_s(ds) * tq_[3]);
        }
      base_p1 = kBias3 * dup;
    }
    const double base_q = kBias2 * dsm;
    if (base_q > keep_step_bound(L_) && (base_m1 < 0.0 || base_m1 > keep_step_bound(q_)) &&
        (base_p1 < 0.0 || base_p1 > keep_step_bound(L_ + 1))) {
      eta_ = 1.0;
      qprime_ = q_;
      hprime_ = h_;
      return;
    }
    const double etaq = 1.0 / (std::pow(base_q, 1.0 / L_) + kAddon);
    const double etaqm1 = base_m1 < 0.0 ? 0.0 : 1.0 / (std::pow(base_m1, 1.0 / q_) + kAddon);
    const double etaqp1 = base_p1 < 0.0 ? 0.0 : 1.0 / (std::pow(base_p1, 1.0 / (L_ + 1)) + kAddon);
    const double etam = std::max(etaqm1, std::max(etaq, etaqp1));
    if (etam < kThresh) {
      eta_ = 1.0;
      qprime_ = q_;
    } else if (etam == etaq) {
      eta_ = etaq;
      qprime_ = q_;
    } else if (etam == etaqm1) {
      eta_ = etaqm1;
      qprime_ = q_ - 1;
    } else {
      eta_ = etaqp1;
      qprime_ = q_ + 1;
    }
    set_eta();
  }
  void set_eta() {
    if (eta_ < kThresh) {
      eta_ = 1.0;
      hprime_ = h_;
    } else {
      eta_ = std::min(eta_, etamax_);
      hprime_ = h_ * eta_;
    }
  }

  // Roots on [tlo, thi] (glo at tlo, ghi at thi): the Illinois method on the dense output, as
  // CVODES's cvRootfind. On a root, tlo_ is set to the located time (just past the crossing) and
  // found_ marks the functions that crossed in [old tlo, root].
  bool crossed(int i, double ga, double gb) const {
    if (!active_[i]) return false;
    if (!(ga * gb < 0.0 || (gb == 0.0 && ga != 0.0))) return false;
    return dirs_[i] == 0 || dirs_[i] * ga < 0.0;
  }
  bool find_root(double thi, const double* ghi_in) {
    // the usual step has no crossing: it is found on the caller's values, element by element (copying
    // them first, in 16-byte loads of the event function's 8-byte stores, stalled the step)
    int imax = -1;
    double maxfrac = 0.0;
    for (int i = 0; i < NR; ++i)
      if (crossed(i, glo_[i], ghi_in[i])) {
        const double frac = std::abs(ghi_in[i] / (ghi_in[i] - glo_[i]));
        if (imax < 0 || frac > maxfrac) {
          maxfrac = frac;
          imax = i;
        }
      }
    if (imax < 0) return false;
    double ghi[NR], gmid[NR], ymid[N];
    for (int i = 0; i < NR; ++i) ghi[i] = ghi_in[i];
    double tlo = tlo_, glo[NR];
    for (int i = 0; i < NR; ++i) glo[i] = glo_[i];
    const double ttol = (std::abs(tn_) + std::abs(h_)) * kUround * 100.0;
    double alpha = 1.0;
    int side = 0, sideprev = -1;  // which end moved last (1: thi, 2: tlo)
    while (std::abs(thi - tlo) > ttol) {
      // Illinois: when the same end moves twice, weight the secant towards the other end
      if (sideprev == side) alpha = side == 2 ? 2.0 * alpha : 0.5 * alpha;
      else alpha = 1.0;
      double tmid = thi - (thi - tlo) * ghi[imax] / (ghi[imax] - alpha * glo[imax]);
      // keep tmid at least ttol / 2 inside the bracket, so that every iteration shrinks it
      const double fracint = std::abs(thi - tlo) / ttol;
      const double fracsub = fracint > 5.0 ? 0.1 : 0.5 / fracint;
      if (!(std::abs(tmid - tlo) >= 0.5 * ttol)) tmid = tlo + fracsub * (thi - tlo);
      if (!(std::abs(thi - tmid) >= 0.5 * ttol)) tmid = thi - fracsub * (thi - tlo);
      interpolate(tmid, ymid);
      roots_(tmid, ymid, gmid, ud_);
      ++stats_.root_evals;
      int jmax = -1;
      maxfrac = 0.0;
      bool zero = false;
      for (int i = 0; i < NR; ++i)
        if (crossed(i, glo[i], gmid[i])) {
          if (gmid[i] == 0.0) zero = true;
          const double frac = std::abs(gmid[i] / (gmid[i] - glo[i]));
          if (jmax < 0 || frac > maxfrac) {
            maxfrac = frac;
            jmax = i;
          }
        }
      sideprev = side;
      if (jmax >= 0) {  // a crossing in [tlo, tmid]
        thi = tmid;
        for (int i = 0; i < NR; ++i) ghi[i] = gmid[i];
        imax = jmax;
        if (zero) break;  // an exact zero: located
        side = 1;
        continue;
      }
      tlo = tmid;  // no crossing in [tlo, tmid]: it is in [tmid, thi]
      for (int i = 0; i < NR; ++i) glo[i] = gmid[i];
      side = 2;
    }
    for (int i = 0; i < NR; ++i) found_[i] = crossed(i, glo[i], ghi[i]) ? 1 : 0;
    tlo_ = thi;
    for (int i = 0; i < NR; ++i) glo_[i] = ghi[i];
    return true;
  }

  RhsFn rhs_;
  RootFn roots_;
  JacFn jac_;
  void* ud_;
  double rtol_, atol_;
  long max_steps_;
  bool errcon_s_;
  int qmax_ = kQmax;
  int dirs_[NR > 0 ? NR : 1];
  // Nordsieck array (z_[qmax_] also keeps the last correction for the order-increase test)
  double z_[kQmax + 1][N];
  double ewt_[N], acor_[N], y_[N];
  // Scratch of the step's hot loops, kept here rather than on the stack: a stack array whose address
  // matched a Nordsieck row's modulo 4096 (as address-space randomisation decides at each start) made
  // its loads wait on unrelated stores, and the compass step map took 36 instead of 25 us in about
  // half of all runs.
  double f_[N], corr_[N];  // the corrector's field value and correction
  double yhi_[N], ghi_[NR > 0 ? NR : 1];  // the state and the event functions at a root search's end
  double s_iterate_[NS], s_field_[NS];  // the sensitivities' corrector
  // the sensitivities' Nordsieck array, weights, correction and the field's Jacobian (Sens only)
  double zs_[kQmax + 1][NS];
  double ewts_[NS], acors_[NS], jac_buf_[Sens ? N * N : 1];
  double acnrm_s_ = 0.0;
  double l_[kQmax + 1] = {0.0}, tq_[6] = {0.0}, tau_[kQmax + 2] = {0.0};
  // the inputs of the last set_coefficients (coefficients_current)
  double coef_h_ = 0.0, coef_tau_[kQmax + 2] = {0.0};
  int coef_q_ = 0, coef_L_ = 0;
  bool coef_qwait1_ = false;
  double tn_ = 0.0, h_ = 0.0, hscale_ = 0.0, hprime_ = 0.0, eta_ = 1.0, etamax_ = kEtaMx1, rl1_ = 1.0,
         acnrm_ = 0.0, saved_tq5_ = 0.0;
  int q_ = 1, L_ = 2, qprime_ = 1, qwait_ = 2;
  long nst_ = 0;
  bool started_ = false;
  // root finding
  double tlo_ = 0.0, glo_[NR > 0 ? NR : 1];
  bool active_[NR > 0 ? NR : 1];
  int found_[16] = {0};
  bool have_root_ = false;
  IntegratorStats stats_;
  std::string error_;
};

}  // namespace stridemap
