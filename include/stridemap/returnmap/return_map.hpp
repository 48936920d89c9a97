// The stride-to-stride return map of a walking model, the object every analysis works on.
//
// Poincare section: the instant just after heel strike. A point of the section is the post-impact state
// x = (q+, qd+) in the joint coordinates of the new support leg (the models' own coordinates, listed by
// coordinate_names()). Maps (config `section.map`, `section.period`):
//   step    P(x) = mirror(step(x)): one step, then the left/right mirror, so that a fixed point is a
//           symmetric gait (for the planar models the mirror is the identity);
//   stride  P(x) = step(step(x)): two steps, right then left, no mirror (fixed points: any period-1
//           stride, symmetric or not);
//   period k: the k-fold composition of the chosen map (period-k gaits).
// The map is evaluated on the whole state space (any x, not only points of the section); its image lies
// on the section, so its Jacobian has structural zero multipliers (see structural_zero_count()).
//
// Algorithms (fixed points, Floquet, continuation) see only this interface: a map R^n -> R^n with an
// exact Jacobian and named numeric parameters. The concrete maps are in src/returnmap/.
#pragma once

#include <Eigen/Dense>
#include <memory>
#include <string>
#include <vector>

#include "stridemap/config/config.hpp"
#include "stridemap/hybrid/integrator.hpp"
#include "stridemap/hybrid/events.hpp"

namespace stridemap {

struct StepSummary {
  Outcome outcome = Outcome::kWalking;
  std::string detail;
  int side = 1;
  double duration = 0.0, step_length = 0.0, lock_time = -1.0, legs_pass_time = -1.0;
  int ef_denominator_crossings = 0;
  int events = 0;
  Eigen::VectorXd x_start, x_minus, x_plus;
  Eigen::Vector3d impulse = Eigen::Vector3d::Zero();
  double kinetic_energy_loss = 0.0;
};

struct MapEvaluation {
  bool ok = false;
  Outcome outcome = Outcome::kWalking;
  std::string detail;
  Eigen::VectorXd x_next;
  Eigen::MatrixXd jacobian;  // d x_next / d x (only when requested)
  double time = 0.0;         // duration of the map (sum of step times)
  double length = 0.0;       // distance walked (sum of step lengths)
  std::vector<StepSummary> steps;
  IntegratorStats stats;
};

// Multiple shooting with a node per mode or per time slice (fixedpoint/fixed_point.hpp). A map
// evaluation is cut into segments; a segment starts in a given mode (armed, locked) at a step time
// that is either 0 (the segment starts a step: the clock restarts at heel strike) or an unknown of
// the shooting problem (after the hip lock, or inside a mode: time-dependent controllers see it).
struct ShootingSegment {
  int step = 0;                       // index of the step in the map's chain (support side, mirror)
  SegmentEnd end = SegmentEnd::kStep;  // whole step, hip lock, heel strike, or after `duration`
  bool armed = false, locked = false;  // mode at the segment's start
  double duration = 0.0;              // kDuration: length of the time slice [s]
  bool starts_step = true;            // starts at step time 0 (no time unknown)
};

// The segments of one evaluation and, from the guess, the nodes: state and step time at each start.
struct ShootingPlan {
  bool ok = false;
  std::string detail;  // why no plan (the guess falls before the mode sequence is known)
  std::vector<ShootingSegment> segments;
  std::vector<Eigen::VectorXd> states;
  std::vector<double> times;
};

struct SegmentEvaluation {
  bool ok = false;
  Outcome outcome = Outcome::kWalking;
  std::string detail;
  Eigen::VectorXd x_end;  // state at the end (after the lock or the impact and the step map's mirror)
  double t_end = 0.0;     // step time at the end (before the clock restarts)
  Eigen::MatrixXd dx_dx0;
  Eigen::VectorXd dx_dt0;
  Eigen::RowVectorXd dt_dx0;
  double dt_dt0 = 0.0;
  IntegratorStats stats;
};

class ReturnMap {
 public:
  virtual ~ReturnMap() = default;
  virtual int dim() const = 0;
  virtual std::string model_type() const = 0;
  // A left and a right support, mirror images (hybrid/walker_traits.hpp): the step map mirrors back.
  virtual bool has_support_side() const = 0;
  virtual std::string kind() const = 0;  // "step" or "stride"
  // An independent copy (same config, parameters and integrator) for another thread.
  virtual std::unique_ptr<ReturnMap> clone() const = 0;
  virtual int period() const = 0;
  virtual int steps_per_evaluation() const = 0;
  virtual std::vector<std::string> coordinate_names() const = 0;
  // Evaluates P(x); with `jacobian`, also dP/dx from sensitivities and saltation matrices.
  virtual MapEvaluation evaluate(const Eigen::VectorXd& x, bool jacobian) = 0;
  // The k-th of the steps_per_evaluation() steps alone (k = 0 starts the map); evaluate() is their
  // composition. Multiple shooting uses one node per step.
  virtual MapEvaluation evaluate_segment(int k, const Eigen::VectorXd& x, bool jacobian) = 0;
  // Segments of one evaluation: per = "step" (one per step) or "mode" (one per continuous mode: the
  // hip lock starts a new one), each mode cut into `slices` time slices of equal length (from the
  // guess). Nodes from simulating the guess.
  virtual ShootingPlan shooting_plan(const Eigen::VectorXd& x, const std::string& per, int slices) = 0;
  virtual SegmentEvaluation evaluate_shooting_segment(const ShootingSegment& s, const Eigen::VectorXd& x0, double t0,
                                                      bool jacobian) = 0;
  // Number of multipliers that vanish for structural reasons at a gait with the given events
  // (image on the heel-strike guard: 1 per step map evaluation chain; hip lock: 1; simplest walker: 2).
  virtual int structural_zero_count(const MapEvaluation& at) const = 0;
  virtual std::string structural_zero_explanation(const MapEvaluation& at) const = 0;
  // Numeric config keys can be changed (continuation, design); the map rebuilds its system.
  virtual void set_parameter(const std::string& key, double value) = 0;
  virtual double parameter(const std::string& key) const = 0;
  virtual void set_integrator(const IntegratorOptions& opt) = 0;
  virtual const IntegratorOptions& integrator() const = 0;
  virtual const Config& config() const = 0;
  // Initial state from the config (initial.q, initial.qd or the model default).
  virtual Eigen::VectorXd initial_state() const = 0;
  // Values recorded along one evaluation (for phase portraits): columns and rows.
  virtual void trajectory(const Eigen::VectorXd& x, double dt, std::vector<std::string>& columns,
                          std::vector<std::vector<double>>& rows) = 0;
  // Jacobian of the vector field / the mirror are model details the report may want to name.
  virtual Eigen::MatrixXd mirror_matrix() const = 0;
};

// Builds the map described by a config (model, control, section.map, section.period, integrator).
std::unique_ptr<ReturnMap> make_return_map(const Config& config);

}  // namespace stridemap
