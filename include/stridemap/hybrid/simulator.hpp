// Hybrid simulation of a walking system (Biped3dSystem, CompassGaitSystem, SimplestWalkerSystem):
// one step is a sequence of continuous modes integrated with root finding (by default the inline
// Adams integrator, hybrid/adams_integrator.hpp, with its own sensitivities for Jacobians; CVODES or
// ARKODE on request, CVODES sensitivities for their Jacobians), separated by the
// events of hybrid/events.hpp, and ended by heel strike (impact + relabelling) or a labelled fall.
//
// Optionally the step also returns its exact Jacobian d x+(next step) / d x0: forward sensitivities of
// every mode composed with the saltation matrix of every event inside the step,
//     S = D_Delta + (f+ - D_Delta f-) grad_h^T / (grad_h . f-),
// with grad_h the event function's gradient, f- and f+ the vector fields before and after the event
// (at the same step time) and D_Delta the reset's Jacobian (identity for arming; for the lock and a
// control term's own event, automatic differentiation of the reset the system declares, event_reset:
// the hip lock term's qd3 = 0, a plastic knee lock, a term's switch), and at
// the heel strike that ends the step, D_impact (I - f- grad_h^T / (grad_h . f-)): the step stops at
// the event, so no flow follows it (D_impact by automatic differentiation of the impact). The next
// step starts its own clock at 0, so time-dependent controllers need no further term.
//
// The system is a template parameter: no virtual call per right-hand side; state vectors are
// fixed-size; nothing is allocated per step unless a recorder is attached.
//
// A step can be disturbed (hybrid/disturbance.hpp): the system is changed for that step only (landing
// height, slope, controller noise) and restored afterwards; a push stops the integration at its time,
// changes the rates and restarts. Without a disturbance (nullptr or a default StepDisturbance) the
// step is exactly the undisturbed one. Jacobians of pushed steps are not provided.
#pragma once

#include <ceres/jet.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "stridemap/hybrid/adams_integrator.hpp"
#include "stridemap/hybrid/cvodes_integrator.hpp"
#include "stridemap/hybrid/disturbance.hpp"
#include "stridemap/hybrid/events.hpp"

namespace stridemap {

// Samples along a trajectory: time, step index, mode, side, state, and the system's channels.
struct TrajectoryRecorder {
  double dt = 0.005;                 // sampling interval [model time units]
  std::vector<std::string> columns;  // set by the simulator
  std::vector<std::vector<double>> rows;
  double time_offset = 0.0;          // global time at the start of the current step
  int step_index = 0;
};

template <int N> struct StepResult {
  using State = Eigen::Matrix<double, N, 1>;
  Outcome outcome = Outcome::kWalking;
  std::string detail;            // human-readable cause of a fall
  double duration = 0.0;         // step time
  double lock_time = -1.0;       // step time of the hip lock (-1: none)
  double arm_time = -1.0;        // step time at which the legs passed
  double term_event_time = -1.0; // step time of a control term's own event (-1: none)
  int counter_crossings = 0;     // zeros of the energy-feedback denominator
  State x_start, x_minus, x_plus;
  Mode mode_start, mode_minus, mode_plus;
  Eigen::Vector3d impulse = Eigen::Vector3d::Zero();
  double step_length = 0.0;
  double kinetic_energy_loss = 0.0;
  IntegratorStats stats;
  bool has_jacobian = false;
  Eigen::Matrix<double, N, N> jacobian;  // d x_plus / d x_start (exact: sensitivities + saltation)
  int events = 0;                        // number of events handled (arming, lock, heel strike)
  bool push_applied = false;             // a push of the step's disturbance happened before heel strike
  // shooting segments (HybridSimulator::segment): start and end step time, and with a Jacobian the
  // derivatives of the end state and end time with respect to the start time and state
  double t_start = 0.0, t_end = 0.0;
  Eigen::Matrix<double, N, 1> dx_dt0 = Eigen::Matrix<double, N, 1>::Zero();
  Eigen::Matrix<double, 1, N> dt_dx0 = Eigen::Matrix<double, 1, N>::Zero();
  double dt_dt0 = 0.0;
};


template <class System>
class HybridSimulator {
 public:
  static constexpr int N = System::N;
  using State = Eigen::Matrix<double, N, 1>;
  using Jacobian = Eigen::Matrix<double, N, N>;
  using Jet = ceres::Jet<double, N>;
  using JetState = Eigen::Matrix<Jet, N, 1>;

  HybridSimulator(const System& system, const IntegratorOptions& opt);
  const System& system() const { return sys_; }
  System& system() { return sys_; }
  const IntegratorOptions& options() const { return opt_; }

  // One step from the post-impact state x0 (step time 0) to the next post-impact state, optionally
  // disturbed (x0 is then in the previous step's ground frame, see hybrid/disturbance.hpp).
  StepResult<N> step(const State& x0, const Mode& m0, bool with_jacobian = false,
                     TrajectoryRecorder* rec = nullptr, const StepDisturbance* dist = nullptr) {
    Mode m = m0;
    m.armed = false;
    m.locked = false;
    return run(x0, m, 0.0, SegmentEnd::kStep, 0.0, with_jacobian, rec, dist);
  }

  // One shooting segment (multiple shooting with a node per mode or per time slice,
  // fixedpoint/fixed_point.hpp): from (x0, step time t0) in mode m0 (its armed and locked flags are
  // taken as given) until
  //   kHipLock     the hip lock (result: the locked state, qd3 = 0, and mode), or
  //   kHeelStrike  heel strike (result: the post-impact state and mode), or
  //   kDuration    step time t0 + duration (events other than arming and falls are ignored: the
  //                segment stays in its mode).
  // A lock or heel strike other than the one that ends the segment is a change of the mode sequence
  // and fails the segment. With a Jacobian, also the derivatives with respect to the start time
  // (time-dependent controllers): with Phi = dx(t)/dx0, dx(t)/dt0 = -Phi f(t0, x0); at an event,
  // P = I - f- grad_h^T / (grad_h . f-), dx_end/dx0 = D P Phi, dx_end/dt0 = -D P Phi f0,
  // dt_end/dx0 = -grad_h^T Phi / (grad_h . f-), dt_end/dt0 = grad_h^T Phi f0 / (grad_h . f-); at a
  // fixed duration, dx_end/dt0 = f(t_end, x_end) - Phi f0 and dt_end/dt0 = 1. Composing segments
  // through the hip lock gives back the saltation matrix of step() (the test checks it).
  StepResult<N> segment(const State& x0, const Mode& m0, double t0, SegmentEnd end, double duration,
                        bool with_jacobian = false) {
    return run(x0, m0, t0, end, duration, with_jacobian, nullptr, nullptr);
  }

  // Number of right-hand-side evaluations is in StepResult::stats.
  static JetState seed(const State& x) {
    JetState xj;
    for (int i = 0; i < N; ++i) xj[i] = Jet(x[i], i);
    return xj;
  }
  static Jacobian jacobian_of(const JetState& y) {
    Jacobian J;
    for (int i = 0; i < N; ++i) J.row(i) = y[i].v.transpose();
    return J;
  }
  // Jacobian of the closed-loop vector field at (t, x) in a mode (automatic differentiation).
  Jacobian field_jacobian(double t, const State& x, const Mode& m) const;
  State field(double t, const State& x, const Mode& m) const;

 private:
  // The integration loop shared by step() and segment().
  StepResult<N> run(const State& x0, const Mode& m0, double t0, SegmentEnd end, double duration, bool sens,
                    TrajectoryRecorder* rec, const StepDisturbance* dist);

  // An event's reset x+ = Delta(x-), mode+ (into `mode`) as the system declares it (event_reset<T>:
  // the lock term's, a knee lock, a control term's own) and (D non-null) its Jacobian by automatic
  // differentiation. (The hip lock's D has a 0 for qd3 where the identity would do: qd3 is 0 on the
  // guard, and the saltation's guard term gives the same matrix either way.)
  State event_reset(int root, const State& x, Mode& mode, Jacobian* D) const {
    if (D) {
      JetState xj = seed(x);
      Mode m = mode;
      sys_.template event_reset<Jet>(root, xj, m);
      *D = jacobian_of(xj);
    }
    State xa = x;
    sys_.template event_reset<double>(root, xa, mode);
    return xa;
  }

  bool finish_sensitivities(StepResult<N>& res, double t, const State& x, Jacobian& Phi) {
    double S[N * N];
    if (!current_->sensitivities(t, S)) {
      fail(res, Outcome::kIntegratorError, current_->last_error(), t, x);
      return false;
    }
    Phi = Eigen::Map<const Jacobian>(S);
    return true;
  }

  // An event at (t, x-) in mode m-: the guard's gradient, the field before it, and the rate at which
  // the guard crosses zero (grad_h . f-); shared by every event derivative below.
  struct EventGeometry {
    State grad, fm;
    double rate;
  };
  EventGeometry event_geometry(int root, double t, const State& xm, const Mode& mm) const {
    const Jet h = sys_.template guard<Jet>(root, seed(xm), mm);
    EventGeometry e;
    e.grad = h.v;
    e.fm = field(t, xm, mm);
    e.rate = e.grad.dot(e.fm);
    return e;
  }

  // Start-time derivatives of an event-terminated segment (see segment()).
  void segment_time_derivatives(StepResult<N>& res, const EventGeometry& e, const Jacobian& Phi, const State& f0,
                                const Jacobian& D) const {
    const State phi_t = -Phi * f0;  // dx(t)/dt0 at fixed t
    res.dt_dx0 = -e.grad.transpose() * Phi / e.rate;
    res.dt_dt0 = -e.grad.dot(phi_t) / e.rate;
    res.dx_dt0 = D * (phi_t + e.fm * res.dt_dt0);
  }

  // Keeps a copy of the system while a step disturbance changes it; restores it on every return.
  struct SystemRestore {
    HybridSimulator& sim;
    bool changed = false;
    explicit SystemRestore(HybridSimulator& s) : sim(s) {}
    void change(const StepDisturbance& d) {
      sim.saved_sys_ = sim.sys_;
      changed = true;
      sim.sys_.apply_step_disturbance(d);
    }
    ~SystemRestore() {
      if (changed) sim.sys_ = sim.saved_sys_;
    }
  };
  void apply_push(State& x, const Eigen::Vector3d& P) const {
    x.template tail<N / 2>() += sys_.push_velocity_change(x, mode_, P);
  }

  // The step ends at heel strike, so its final time is the event time itself: the state just after
  // impact is Delta(x(tau(x0))) and d/dx0 = D_Delta (I - f- grad_h^T / (grad_h . f-)) Phi. (The
  // saltation matrix proper, with f+, belongs to events after which the flow goes on.)
  Jacobian terminal_projection(const EventGeometry& e) const {
    return Jacobian::Identity() - e.fm * e.grad.transpose() / e.rate;
  }

  Jacobian saltation(const EventGeometry& e, double t_plus, const State& xp, const Mode& mp, const Jacobian& D) const {
    const State fp = field(t_plus, xp, mp);
    return D + (fp - D * e.fm) * e.grad.transpose() / e.rate;
  }

  StepResult<N>& fail(StepResult<N>& res, Outcome o, const std::string& detail, double t, const State& x) {
    flush_stats();
    res.outcome = o;
    res.detail = detail;
    res.duration = t - res.t_start;
    res.x_minus = x;
    res.mode_minus = mode_;
    return res;
  }

  // Adds the finished segment's counters (CVODES counts from the last reinit).
  void flush_stats() {
    if (!first_segment_) stats_->add(current_->stats());
    first_segment_ = false;
  }

  void start_recording(TrajectoryRecorder& rec) {
    if (!rec.columns.empty()) return;
    rec.columns = {"t", "step", "step_time", "locked", "side"};
    for (const std::string& c : System::coordinate_names()) rec.columns.push_back(c);
    for (const std::string& c : System::channel_names()) rec.columns.push_back(c);
  }
  void record(TrajectoryRecorder& rec, double t, const State& x) {
    std::vector<double> row = {rec.time_offset + t, double(rec.step_index), t, mode_.locked ? 1.0 : 0.0,
                               double(mode_.side)};
    for (int i = 0; i < N; ++i) row.push_back(x[i]);
    const size_t k = row.size();
    row.resize(k + System::channel_names().size());
    sys_.channels(t, x, mode_, row.data() + k);
    rec.rows.push_back(std::move(row));
  }

  // the closed-loop field and the event functions on plain arrays (the inline integrator) and on
  // N_Vectors (CVODES, ARKODE)
  static int inline_rhs_cb(double t, const double* y, double* ydot, void* ud) {
    const auto* self = static_cast<const HybridSimulator*>(ud);
    State out;
    self->sys_.template rhs<double>(t, Eigen::Map<const State>(y), self->mode_, out);
    std::memcpy(ydot, out.data(), sizeof(double) * N);
    return out.allFinite() ? 0 : 1;  // recoverable: the integrator retries with a smaller step
  }
  static int inline_jac_cb(double t, const double* y, double* J, void* ud) {
    const auto* self = static_cast<const HybridSimulator*>(ud);
    const Jacobian Jx = self->field_jacobian(t, Eigen::Map<const State>(y), self->mode_);
    Eigen::Map<Jacobian> out(J);
    out = Jx;
    return Jx.allFinite() ? 0 : 1;
  }
  static void inline_root_cb(double, const double* y, double* g, void* ud) {
    const auto* self = static_cast<const HybridSimulator*>(ud);
    self->sys_.guards(State(Eigen::Map<const State>(y)), self->mode_, g);
  }
  static int rhs_cb(double t, N_Vector y, N_Vector ydot, void* ud) {
    return inline_rhs_cb(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot), ud);
  }
  static int root_cb(double t, N_Vector y, double* g, void* ud) {
    inline_root_cb(t, N_VGetArrayPointer(y), g, ud);
    return 0;
  }
  static int sens_cb(int ns, double t, N_Vector y, N_Vector, N_Vector* yS, N_Vector* ySdot, void* ud, N_Vector,
                     N_Vector) {
    const auto* self = static_cast<const HybridSimulator*>(ud);
    const State x = Eigen::Map<const State>(N_VGetArrayPointer(y));
    const Jacobian J = self->field_jacobian(t, x, self->mode_);
    for (int j = 0; j < ns; ++j)
      Eigen::Map<State>(N_VGetArrayPointer(ySdot[j])) = J * Eigen::Map<const State>(N_VGetArrayPointer(yS[j]));
    return J.allFinite() ? 0 : 1;
  }

  System sys_;
  System saved_sys_;  // the undisturbed system while a step disturbance changes sys_
  IntegratorOptions opt_;
  int dirs_[System::kRoots];
  Mode mode_;
  std::unique_ptr<ModeIntegrator> integ_;       // ERK or inline Adams, when chosen
  std::unique_ptr<ModeIntegrator> sens_integ_;  // inline Adams with sensitivities (made in run())
  std::unique_ptr<CvodesIntegrator> cvodes_;    // Adams/BDF, and every Jacobian
  ModeIntegrator* current_ = nullptr;
  IntegratorStats* stats_ = nullptr;
  bool first_segment_ = true;
};

// The members below are defined out of the class, so that a translation unit which sees an explicit
// instantiation declaration (the registered walkers', scenario/models.hpp) does not instantiate them:
// each registered system's simulator is compiled once, in src/hybrid/registered_simulators_*.cpp.
template <class System>
HybridSimulator<System>::HybridSimulator(const System& system, const IntegratorOptions& opt)
    : sys_(system), opt_(opt) {
  System::root_directions(dirs_);
  if (opt.method == IntegratorMethod::kERK) {
    integ_ = std::make_unique<ArkodeErkIntegrator>(N, System::kRoots, &rhs_cb, &root_cb, dirs_, this, opt);
  } else if (opt.method == IntegratorMethod::kAdamsInline) {
    integ_ = std::make_unique<AdamsIntegrator<N, System::kRoots>>(&inline_rhs_cb, &inline_root_cb, dirs_, this, opt);
  } else {
    cvodes_ = std::make_unique<CvodesIntegrator>(N, System::kRoots, &rhs_cb, &root_cb, dirs_, this, opt);
  }
}

template <class System>
typename HybridSimulator<System>::Jacobian HybridSimulator<System>::field_jacobian(double t, const State& x,
                                                                                const Mode& m) const {
  JetState xd;
  sys_.template rhs<Jet>(t, seed(x), m, xd);
  return jacobian_of(xd);
}

template <class System>
typename HybridSimulator<System>::State HybridSimulator<System>::field(double t, const State& x,
                                                                      const Mode& m) const {
  State xd;
  sys_.template rhs<double>(t, x, m, xd);
  return xd;
}

template <class System>
auto HybridSimulator<System>::run(const State& x0, const Mode& m0, double t0, SegmentEnd end, double duration,
                                  bool sens, TrajectoryRecorder* rec, const StepDisturbance* dist) -> StepResult<N> {
  StepResult<N> res;
  res.x_start = x0;
  res.mode_start = m0;
  res.t_start = t0;
  SystemRestore restore(*this);
  if (dist && dist->changes_system()) restore.change(*dist);
  bool push_pending = dist && dist->push;
  if (push_pending && sens) throw std::logic_error("HybridSimulator: no Jacobian for a pushed step");
  const bool inline_sens = sens && opt_.method == IntegratorMethod::kAdamsInline && opt_.inline_sensitivities;
  if (inline_sens && !sens_integ_)
    sens_integ_ = std::make_unique<AdamsIntegrator<N, System::kRoots, true>>(
        &inline_rhs_cb, &inline_root_cb, dirs_, this, opt_, &inline_jac_cb, opt_.sensitivity_error_control);
  if ((sens && !inline_sens) || !integ_) {
    // sensitivities (and the Adams/BDF methods) come from CVODES; with ERK it is created on demand
    if (!cvodes_) {
      IntegratorOptions o = opt_;
      o.method = IntegratorMethod::kAdams;
      cvodes_ = std::make_unique<CvodesIntegrator>(N, System::kRoots, &rhs_cb, &root_cb, dirs_, this, o);
    }
    if (sens) cvodes_->enable_sensitivities(&sens_cb);
    cvodes_->set_sensitivities_active(sens);
  }
  ModeIntegrator* integ = inline_sens           ? static_cast<ModeIntegrator*>(sens_integ_.get())
                          : (sens || !integ_) ? static_cast<ModeIntegrator*>(cvodes_.get())
                                              : integ_.get();
  current_ = integ;
  stats_ = &res.stats;
  first_segment_ = true;
  Jacobian Phi = Jacobian::Identity();
  State x = x0;
  if (dist && dist->frame_rotation != 0.0) System::rotate_frame(x, dist->frame_rotation);
  mode_ = m0;
  double t = t0;
  const bool timed = end == SegmentEnd::kDuration;
  const double t_max = timed ? t0 + duration : sys_.falls().max_step_time;
  const bool segment = end != SegmentEnd::kStep;
  State f0 = State::Zero();
  if (segment && sens) f0 = field(t0, x0, m0);
  if (push_pending && dist->push_time <= 0.0) {
    apply_push(x, dist->push_impulse);
    push_pending = false;
    res.push_applied = true;
  }
  if (rec) start_recording(*rec);
  bool restart = true;
  double next_sample = t0;
  while (true) {
    if (restart) {
      flush_stats();
      if (!integ->reinit(t, x.data(), sens ? Phi.data() : nullptr))
        return fail(res, Outcome::kIntegratorError, integ->last_error(), t, x);
      restart = false;
    }
    if (rec && next_sample <= t + 1e-15) {
      record(*rec, t, x);
      next_sample = t + rec->dt;
    }
    double tout = rec ? std::min(next_sample, t_max) : t_max;
    if (push_pending && dist->push_time < tout) tout = dist->push_time;
    double tr;
    const auto status = integ->advance(tout, tr, x.data());
    if (status == ModeIntegrator::Status::kError)
      return fail(res, Outcome::kIntegratorError, integ->last_error(), tr, x);
    if (!x.allFinite()) return fail(res, Outcome::kNonFinite, "state is not finite", tr, x);
    t = tr;
    if (status == ModeIntegrator::Status::kReachedTime) {
      if (push_pending && t >= dist->push_time) {  // the push: new rates, a new mode segment
        if (rec) record(*rec, t, x);
        apply_push(x, dist->push_impulse);
        push_pending = false;
        res.push_applied = true;
        restart = true;
        continue;
      }
      if (timed && t >= t_max) {  // a time slice ends: same mode, no reset
        res.duration = t - t0;
        res.t_end = t;
        res.x_minus = res.x_plus = x;
        res.mode_minus = res.mode_plus = mode_;
        if (sens) {
          if (!finish_sensitivities(res, t, x, Phi)) return res;
          res.jacobian = Phi;
          res.dx_dt0 = field(t, x, mode_) - Phi * f0;
          res.dt_dx0.setZero();
          res.dt_dt0 = 1.0;
          res.has_jacobian = true;
        }
        flush_stats();
        return res;
      }
      if (t >= t_max * (1.0 - 1e-14))
        return fail(res, Outcome::kNoHeelStrike, "no heel strike within falls.max_step_time", t, x);
      continue;  // a sampling time
    }
    // A root: take the most significant event (falls first, then heel strike, lock, a term's
    // event, arming).
    const int* found = integ->roots_found();
    if (rec) record(*rec, t, x);
    if (found[System::kHipLow]) return fail(res, Outcome::kHipTooLow, "hip below falls.min_hip_height", t, x);
    if (found[System::kRollLimit]) return fail(res, Outcome::kRollLimit, "|q1| beyond falls.max_roll", t, x);
    int event = -1;
    for (int r : {int(System::kHeelStrike), int(System::kHipLock), int(System::kTermEvent), int(System::kLegsPass)})
      if (found[r] && !(timed && r != System::kLegsPass)) {  // a time slice stays in its mode
        event = r;
        break;
      }
    if (found[System::kCounter]) ++res.counter_crossings;
    if (event < 0) continue;  // only the counter (energy-feedback denominator) crossed: the field is smooth
    ++res.events;
    if (event == System::kLegsPass) {
      // Arming changes event functions only, not the vector field: no saltation (S = I) and no
      // restart. After a root return CVODES re-evaluates every event function at the root before
      // going on (cvRcheck2), so the new definition is picked up consistently; a function that is
      // exactly zero there is masked until it moves away from zero.
      mode_.armed = true;
      res.arm_time = t;
      continue;
    }
    if ((end == SegmentEnd::kHipLock && event == System::kHeelStrike) ||
        (end == SegmentEnd::kHeelStrike && event == System::kHipLock))
      return fail(res, Outcome::kModeSequence,
                  event == System::kHeelStrike ? "heel strike before the hip lock that ends the segment"
                                               : "hip lock before the heel strike that ends the segment",
                  t, x);
    if (sens) {
      if (!finish_sensitivities(res, t, x, Phi)) return res;
    }
    if (event == System::kHeelStrike) {
      const auto imp = sys_.impact(x, mode_);
      res.duration = t - t0;
      res.t_end = t;
      res.x_minus = x;
      res.mode_minus = mode_;
      res.x_plus = imp.x_plus;
      res.mode_plus = imp.mode_plus;
      res.impulse = imp.impulse;
      res.step_length = imp.step_length;
      res.kinetic_energy_loss = imp.kinetic_energy_loss;
      if (!imp.valid) return fail(res, Outcome::kInvalidImpact, imp.invalid_reason, t, x);
      if (sens) {
        const JetState xj = seed(x);
        const JetState xpj = sys_.template reset<Jet>(xj, mode_);
        const Jacobian D = jacobian_of(xpj);
        const EventGeometry e = event_geometry(event, t, x, mode_);
        if (segment) segment_time_derivatives(res, e, Phi, f0, D);
        Phi = D * terminal_projection(e) * Phi;
        res.jacobian = Phi;
        res.has_jacobian = true;
      }
      if (rec) {
        rec->time_offset += t;
        rec->step_index += 1;
      }
      flush_stats();
      return res;
    }
    // the lock (the hip lock term's, a knee strike) or a term's own event: the declared reset
    Mode after = mode_;
    Jacobian D_event = Jacobian::Identity();
    const State xa = event_reset(event, x, after, sens ? &D_event : nullptr);
    (event == System::kHipLock ? res.lock_time : res.term_event_time) = t;
    if (end == SegmentEnd::kHipLock && event == System::kHipLock) {  // the segment ends at the lock
      res.duration = t - t0;
      res.t_end = t;
      res.x_minus = x;
      res.mode_minus = mode_;
      res.x_plus = xa;
      res.mode_plus = after;
      if (sens) {
        const EventGeometry e = event_geometry(event, t, x, mode_);
        segment_time_derivatives(res, e, Phi, f0, D_event);
        res.jacobian = D_event * terminal_projection(e) * Phi;
        res.has_jacobian = true;
      }
      mode_ = after;
      flush_stats();
      return res;
    }
    if (sens) Phi = saltation(event_geometry(event, t, x, mode_), t, xa, after, D_event) * Phi;
    mode_ = after;
    x = xa;
    restart = true;
  }
}

}  // namespace stridemap
