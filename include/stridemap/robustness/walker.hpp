// Walking under disturbances, for any model: a type-erased owner of one HybridSimulator (one per
// thread: a simulator is not thread-safe), stepping from post-impact states with per-step
// disturbances (hybrid/disturbance.hpp). One virtual call per step, none per right-hand side.
//
// States are the simulator's own (world roll sense for biped3d, support side alternating); nothing
// is mirrored. The reference orbit of a gait (GaitReference) is expressed the same way.
#pragma once

#include <Eigen/Dense>
#include <complex>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "stridemap/config/config.hpp"
#include "stridemap/hybrid/integrator.hpp"
#include "stridemap/hybrid/disturbance.hpp"
#include "stridemap/hybrid/events.hpp"
#include "stridemap/returnmap/return_map.hpp"
#include "stridemap/robustness/disturbance.hpp"

namespace stridemap {

struct WalkOutcome {
  Outcome outcome = Outcome::kWalking;
  std::string detail;
  long steps_completed = 0;
  Eigen::VectorXd x_last;  // post-impact state after the last completed step (x0 if none)
  int side_last = 1;       // its support side
};

class DisturbedWalker {
 public:
  virtual ~DisturbedWalker() = default;
  virtual int dim() const = 0;
  virtual std::string model_type() const = 0;
  virtual bool has_support_side() const = 0;  // heel strike switches the support side (hybrid/walker_traits.hpp)
  virtual std::vector<std::string> coordinate_names() const = 0;
  virtual int initial_side() const = 0;   // initial.side (planar: +1)
  virtual Eigen::VectorXd initial_state() const = 0;
  virtual Eigen::VectorXd mirror(const Eigen::VectorXd& x) const = 0;
  virtual void set_integrator(const IntegratorOptions& opt) = 0;
  // One step from the post-impact state x with support `side` (d: nullptr for none).
  virtual StepSummary step(const Eigen::VectorXd& x, int side, const StepDisturbance* d) = 0;

  using DisturbanceFn = std::function<const StepDisturbance*(long step)>;
  using StepFn = std::function<bool(long step, const StepSummary& s)>;  // false: stop the walk
  // Up to n steps from (x0, side0); step k is disturbed by disturbance(k) (empty: none); on_step is
  // called after each step (also the failed one) and may end the walk early.
  WalkOutcome walk(const Eigen::VectorXd& x0, int side0, long n, const DisturbanceFn& disturbance = {},
                   const StepFn& on_step = {});
};

std::unique_ptr<DisturbedWalker> make_walker(const Config& config);

// The gait the measures refer to: the limit cycle of the config's return map found from its
// initial state (robustness.start = cycle), or the initial state itself (initial).
struct GaitReference {
  bool on_cycle = false;
  Eigen::VectorXd x;                   // start of every walk
  int side = 1;
  std::vector<Eigen::VectorXd> orbit;  // post-impact states of one period of walking from x
  std::vector<int> orbit_sides;
  std::vector<double> step_times, step_lengths;  // of the orbit's steps
  double step_time = 0.0;              // mean step time of the orbit
  double fixed_point_residual = 0.0;
  std::vector<std::complex<double>> multipliers;  // of the return map (on_cycle only)
  double spectral_radius = 0.0;
  // Max-norm distance of a walk's post-impact state after step k (0-based, the state that starts
  // step k + 1) from the orbit's.
  double distance(long k, const Eigen::VectorXd& x) const;
};

// No limit cycle was found where one was asked for.
struct NoCycleError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Throws NoCycleError when no cycle is found, std::runtime_error when the reference gait falls (the
// message says why).
GaitReference find_gait_reference(const Config& config, bool need_cycle);

// The reference at a known fixed point x of the config's return map (found elsewhere, e.g. by
// continuation): multipliers from the map's Jacobian at x, the orbit walked from x.
GaitReference gait_reference_on_cycle(const Config& config, const Eigen::VectorXd& x);

// disturbance.push.nominal_step_time = 0: the push phase refers to the reference gait's mean step time.
void resolve_push_time(DisturbanceSpec& spec, const GaitReference& ref);

}  // namespace stridemap
