// Concrete return maps: a hybrid simulator per model, composed step after step with the mirror
// (step map) or without (stride map), and the exact Jacobian as the product of the steps' Jacobians
// (sensitivities and saltation matrices, hybrid/simulator.hpp) and of the mirror.
#include "stridemap/returnmap/return_map.hpp"

#include "stridemap/config/scenario.hpp"
#include "stridemap/hybrid/simulator.hpp"
#include "stridemap/returnmap/step_summary.hpp"

namespace stridemap {

namespace {

template <class System>
class ConcreteMap final : public ReturnMap {
 public:
  static constexpr int N = System::N;
  using State = Eigen::Matrix<double, N, 1>;
  using Jacobian = Eigen::Matrix<double, N, N>;

  explicit ConcreteMap(const Config& c) : config_(c) { rebuild(); }

  int dim() const override { return N; }
  std::string model_type() const override { return sc_.model_type; }
  std::string kind() const override { return sc_.map; }
  int period() const override { return sc_.period; }
  int steps_per_evaluation() const override { return (sc_.map == "stride" ? 2 : 1) * sc_.period; }
  std::vector<std::string> coordinate_names() const override { return System::coordinate_names(); }
  const Config& config() const override { return config_; }
  Eigen::VectorXd initial_state() const override { return sc_.x0; }
  const IntegratorOptions& integrator() const override { return sc_.integrator; }
  void set_integrator(const IntegratorOptions& opt) override {
    sc_.integrator = opt;
    sim_ = std::make_unique<HybridSimulator<System>>(std::get<System>(sc_.system), sc_.integrator);
  }
  void set_parameter(const std::string& key, double value) override {
    const IntegratorOptions keep = sc_.integrator;
    config_.set_value(key, value);
    rebuild();
    sc_.integrator = keep;
    sim_ = std::make_unique<HybridSimulator<System>>(std::get<System>(sc_.system), sc_.integrator);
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
    MapEvaluation ev;
    const bool stride = sc_.map == "stride";
    Mode m = sc_.mode0;
    if (stride && k % 2 == 1) m.side = -m.side;
    const StepResult<N> r = sim_->step(State(x0), m, with_jacobian);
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
    if (!stride && r.mode_plus.side != sc_.mode0.side) {  // step map: mirror back to the starting side
      x = System::mirror(x);
      if (with_jacobian) J = mirror_matrix() * J;
    }
    ev.x_next = x;
    if (with_jacobian) ev.jacobian = J;
    return ev;
  }

  MapEvaluation evaluate(const Eigen::VectorXd& x0, bool with_jacobian) override {
    MapEvaluation ev;
    const int n = steps_per_evaluation();
    Eigen::VectorXd x = x0;
    Eigen::MatrixXd J = Eigen::MatrixXd::Identity(N, N);
    for (int k = 0; k < n; ++k) {
      MapEvaluation seg = evaluate_segment(k, x, with_jacobian);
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
    int z = std::is_same_v<System, SimplestWalkerSystem> ? 2 : 1;
    bool locked = !at.steps.empty();
    for (const StepSummary& s : at.steps) locked = locked && s.lock_time >= 0.0;
    if (locked) ++z;
    return z;
  }
  std::string structural_zero_explanation(const MapEvaluation& at) const override {
    std::string s = std::is_same_v<System, SimplestWalkerSystem>
                        ? "2 from the impact map (theta+, phi+ depend on theta- alone: the image is 2-dimensional)"
                        : "1 from the section (the post-impact state lies on the heel-strike guard)";
    if (structural_zero_count(at) > (std::is_same_v<System, SimplestWalkerSystem> ? 2 : 1))
      s += "; 1 from the hip lock (qd3 = 0 is imposed, its pre-lock value is forgotten)";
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
  void rebuild() {
    sc_ = build_scenario(config_);
    sim_ = std::make_unique<HybridSimulator<System>>(std::get<System>(sc_.system), sc_.integrator);
  }

  Config config_;
  Scenario sc_;
  std::unique_ptr<HybridSimulator<System>> sim_;
};

}  // namespace

std::unique_ptr<ReturnMap> make_return_map(const Config& config) {
  const std::string type = config.string("model.type");
  if (type == "biped3d") return std::make_unique<ConcreteMap<Biped3dSystem>>(config);
  if (type == "compass_gait") return std::make_unique<ConcreteMap<CompassGaitSystem>>(config);
  return std::make_unique<ConcreteMap<SimplestWalkerSystem>>(config);
}

}  // namespace stridemap
