// The return map of one walking system type: a hybrid simulator composed step after step with the
// mirror (step map) or without (stride map), and the exact Jacobian as the product of the steps'
// Jacobians (sensitivities and saltation matrices, hybrid/simulator.hpp) and of the mirror. A header
// so that a walker registered at run time (scenario/runtime_models.hpp) instantiates it in its own
// program; make_return_map (returnmap/return_map.hpp) is the way to get one.
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "stridemap/hybrid/simulator.hpp"
#include "stridemap/returnmap/compute_budget.hpp"
#include "stridemap/returnmap/return_map.hpp"
#include "stridemap/returnmap/step_summary.hpp"
#include "stridemap/scenario/runtime_models.hpp"
#include "stridemap/scenario/scenario.hpp"

namespace stridemap::detail {

template <class System>
class ConcreteMap final : public ReturnMap {
 public:
  static constexpr int N = System::N;
  using State = Eigen::Matrix<double, N, 1>;
  using Jacobian = Eigen::Matrix<double, N, N>;

  explicit ConcreteMap(const Config& c) : config_(c) { rebuild(); }

  std::unique_ptr<ReturnMap> clone() const override {
    auto copy = std::make_unique<ConcreteMap>(config_);
    copy->set_integrator(sc_.integrator);
    return copy;
  }
  int dim() const override { return N; }
  std::string model_type() const override { return sc_.model_type; }
  bool has_support_side() const override { return System::has_support_side; }
  std::string kind() const override { return sc_.map; }
  int period() const override { return sc_.period; }
  int steps_per_evaluation() const override { return (sc_.map == "stride" ? 2 : 1) * sc_.period; }
  std::vector<std::string> coordinate_names() const override { return System::coordinate_names(); }
  const Config& config() const override { return config_; }
  Eigen::VectorXd initial_state() const override { return sc_.x0; }
  const IntegratorOptions& integrator() const override { return sc_.integrator; }
  void set_integrator(const IntegratorOptions& opt) override {
    sc_.integrator = opt;
    sim_ = std::make_unique<HybridSimulator<System>>(scenario_system<System>(sc_), sc_.integrator);
  }
  void set_parameter(const std::string& key, double value) override {
    const IntegratorOptions keep = sc_.integrator;
    config_.set_value(key, value);
    sc_ = build_scenario(config_);
    sc_.integrator = keep;
    // the new system in the same simulator: a run starts from the system and the options alone, so
    // this is a new simulator's result without allocating its integrators again (continuation sets
    // the parameter three times per evaluation with dF/dp)
    sim_->system() = scenario_system<System>(sc_);
  }
  double parameter(const std::string& key) const override { return config_.number(key); }

  Eigen::MatrixXd mirror_matrix() const override {
    Jacobian M = Jacobian::Identity();
    for (int i = 0; i < N; ++i) M.col(i) = System::mirror(Jacobian::Identity().col(i));
    return M;
  }

  // The k-th step of the chain: support side mode0.side * (-1)^k for the stride map; for the step map
  // always mode0.side, followed by the mirror.
  MapEvaluation evaluate_segment(int k, const Eigen::VectorXd& x0, bool with_jacobian) override {
    charge_map_evaluation();
    return step_segment(k, x0, with_jacobian);
  }
  MapEvaluation step_segment(int k, const Eigen::VectorXd& x0, bool with_jacobian) {
    MapEvaluation ev;
    const StepResult<N> r = sim_->step(State(x0), chain_mode(k), with_jacobian);
    ev.stats.add(r.stats);
    ev.steps.push_back(summarize_step(r));
    if (r.outcome != Outcome::kWalking) {
      ev.ok = false;
      ev.outcome = r.outcome;
      ev.detail = r.detail;
      return ev;
    }
    ev.ok = true;
    ev.time = r.duration;
    ev.length = r.step_length;
    State x = r.x_plus;
    Jacobian J = r.jacobian;
    if (mirrors_back(r.mode_plus)) {  // step map: mirror back to the starting side
      x = System::mirror(x);
      if (with_jacobian) J = mirror_matrix() * J;
    }
    ev.x_next = x;
    if (with_jacobian) ev.jacobian = J;
    return ev;
  }

  SegmentEvaluation evaluate_shooting_segment(const ShootingSegment& seg, const Eigen::VectorXd& x0, double t0,
                                              bool with_jacobian) override {
    charge_map_evaluation();
    SegmentEvaluation ev;
    if (seg.end == SegmentEnd::kStep) {  // a whole step (starts at step time 0)
      const MapEvaluation m = step_segment(seg.step, x0, with_jacobian);
      ev.ok = m.ok;
      ev.outcome = m.outcome;
      ev.detail = m.detail;
      ev.stats = m.stats;
      ev.x_end = m.x_next;
      ev.t_end = m.time;
      if (with_jacobian && m.ok) {
        ev.dx_dx0 = m.jacobian;
        ev.dx_dt0 = Eigen::VectorXd::Zero(N);
        ev.dt_dx0 = Eigen::RowVectorXd::Zero(N);
      }
      return ev;
    }
    Mode m = chain_mode(seg.step);
    m.armed = seg.armed;
    m.locked = seg.locked;
    const StepResult<N> r = sim_->segment(State(x0), m, t0, seg.end, seg.duration, with_jacobian);
    ev.stats = r.stats;
    ev.outcome = r.outcome;
    ev.detail = r.detail;
    ev.ok = r.outcome == Outcome::kWalking;
    if (!ev.ok) return ev;
    State x = r.x_plus;
    Jacobian J = r.jacobian;
    State dt0 = r.dx_dt0;
    if (seg.end == SegmentEnd::kHeelStrike && mirrors_back(r.mode_plus)) {
      x = System::mirror(x);
      if (with_jacobian) {
        J = mirror_matrix() * J;
        dt0 = System::mirror(dt0);
      }
    }
    ev.x_end = x;
    ev.t_end = r.t_end;
    if (with_jacobian) {
      ev.dx_dx0 = J;
      ev.dx_dt0 = dt0;
      ev.dt_dx0 = r.dt_dx0;
      ev.dt_dt0 = r.dt_dt0;
    }
    return ev;
  }

  ShootingPlan shooting_plan(const Eigen::VectorXd& x0, const std::string& per, int slices) override {
    ShootingPlan plan;
    const int n = steps_per_evaluation();
    Eigen::VectorXd x = x0;
    auto add = [&](const ShootingSegment& s, const Eigen::VectorXd& at, double t) {
      plan.segments.push_back(s);
      plan.states.push_back(at);
      plan.times.push_back(t);
    };
    if (per == "step") {  // nodes by simulation where it succeeds, else the previous node
      for (int k = 0; k < n; ++k) {
        add(ShootingSegment{k, SegmentEnd::kStep, false, false, 0.0, true}, x, 0.0);
        const MapEvaluation ev = evaluate_segment(k, x, false);
        if (ev.ok) x = ev.x_next;
      }
      plan.ok = true;
      return plan;
    }
    for (int k = 0; k < n; ++k) {
      const StepResult<N> r = sim_->step(State(x), chain_mode(k), false);
      if (r.outcome != Outcome::kWalking) {
        plan.detail = "the guess falls in step " + std::to_string(k + 1) + " (" + outcome_name(r.outcome) +
                      "): no mode sequence";
        return plan;
      }
      // the step's modes [a, b): before and after the hip lock
      std::vector<std::pair<double, double>> modes;
      if (r.lock_time >= 0.0) {
        modes = {{0.0, r.lock_time}, {r.lock_time, r.duration}};
      } else {
        modes = {{0.0, r.duration}};
      }
      double t = 0.0;
      for (size_t j = 0; j < modes.size(); ++j) {
        const auto [a, b] = modes[j];
        const bool locked = j == 1;
        for (int i = 0; i < slices; ++i) {
          ShootingSegment s;
          s.step = k;
          s.locked = locked;
          s.starts_step = j == 0 && i == 0;
          const double start = a + (b - a) * i / slices;
          s.armed = locked || (r.arm_time >= 0.0 && start > r.arm_time);
          if (i + 1 < slices) {
            s.end = SegmentEnd::kDuration;
            s.duration = (b - a) / slices;
          } else {
            s.end = locked || r.lock_time < 0.0 ? SegmentEnd::kHeelStrike : SegmentEnd::kHipLock;
          }
          add(s, x, s.starts_step ? 0.0 : t);
          const SegmentEvaluation ev = evaluate_shooting_segment(s, x, s.starts_step ? 0.0 : t, false);
          if (!ev.ok) {
            plan.detail = "segment " + std::to_string(plan.segments.size()) + " of the guess fails (" +
                          outcome_name(ev.outcome) + ": " + ev.detail + ")";
            return plan;
          }
          x = ev.x_end;
          t = ev.t_end;
        }
      }
    }
    plan.ok = true;
    return plan;
  }

  MapEvaluation evaluate(const Eigen::VectorXd& x0, bool with_jacobian) override {
    charge_map_evaluation();
    MapEvaluation ev;
    const int n = steps_per_evaluation();
    Eigen::VectorXd x = x0;
    Eigen::MatrixXd J = Eigen::MatrixXd::Identity(N, N);
    for (int k = 0; k < n; ++k) {
      MapEvaluation seg = step_segment(k, x, with_jacobian);
      ev.stats.add(seg.stats);
      ev.steps.push_back(seg.steps.front());
      if (!seg.ok) {
        ev.ok = false;
        ev.outcome = seg.outcome;
        ev.detail = "step " + std::to_string(k + 1) + " of " + std::to_string(n) + ": " + seg.detail;
        return ev;
      }
      ev.time += seg.time;
      ev.length += seg.length;
      x = seg.x_next;
      if (with_jacobian) J = seg.jacobian * J;
    }
    ev.ok = true;
    ev.x_next = x;
    if (with_jacobian) ev.jacobian = J;
    return ev;
  }

  int structural_zero_count(const MapEvaluation& at) const override {
    int z = System::impact_structural_zeros();
    bool locked = !at.steps.empty();
    for (const StepSummary& s : at.steps) locked = locked && s.lock_time >= 0.0;
    if (locked) ++z;
    return z;
  }
  std::string structural_zero_explanation(const MapEvaluation& at) const override {
    std::string s = System::impact_structural_zero_explanation();
    if (structural_zero_count(at) > System::impact_structural_zeros())
      s += "; " + System::lock_structural_zero_explanation();
    return s;
  }

  void trajectory(const Eigen::VectorXd& x0, double dt, std::vector<std::string>& columns,
                  std::vector<std::vector<double>>& rows) override {
    TrajectoryRecorder rec;
    rec.dt = dt;
    State x = x0;
    Mode m = sc_.mode0;
    for (int k = 0; k < steps_per_evaluation(); ++k) {
      const StepResult<N> r = sim_->step(x, m, false, &rec);
      if (r.outcome != Outcome::kWalking) break;
      x = r.x_plus;  // recorded in world coordinates: the side alternates, no mirror
      m = r.mode_plus;
    }
    columns = rec.columns;
    rows = std::move(rec.rows);
  }

 private:
  // The mode the k-th step of the chain starts in: support side mode0.side * (-1)^k for the stride
  // map, always mode0.side for the step map (whose steps end with the mirror).
  Mode chain_mode(int k) const {
    Mode m = sc_.mode0;
    if (sc_.map == "stride" && k % 2 == 1) m.side = -m.side;
    return m;
  }
  // The step map mirrors a step that ends on the other side back to the starting side.
  bool mirrors_back(const Mode& after) const { return sc_.map != "stride" && after.side != sc_.mode0.side; }

  void rebuild() {
    sc_ = build_scenario(config_);
    sim_ = std::make_unique<HybridSimulator<System>>(scenario_system<System>(sc_), sc_.integrator);
  }

  Config config_;
  Scenario sc_;
  std::unique_ptr<HybridSimulator<System>> sim_;
};

}  // namespace stridemap::detail
