// One step of the hybrid simulator as the model-independent StepSummary the analyses report.
#pragma once

#include "stridemap/hybrid/simulator.hpp"
#include "stridemap/returnmap/return_map.hpp"

namespace stridemap {

template <int N>
StepSummary summarize_step(const StepResult<N>& r) {
  StepSummary s;
  s.outcome = r.outcome;
  s.detail = r.detail;
  s.side = r.mode_start.side;
  s.duration = r.duration;
  s.step_length = r.step_length;
  s.lock_time = r.lock_time;
  s.legs_pass_time = r.arm_time;
  s.ef_denominator_crossings = r.counter_crossings;
  s.events = r.events;
  s.x_start = r.x_start;
  s.x_minus = r.x_minus;
  s.x_plus = r.outcome == Outcome::kWalking ? Eigen::VectorXd(r.x_plus) : Eigen::VectorXd();  // none after a fall
  s.impulse = r.impulse;
  s.kinetic_energy_loss = r.kinetic_energy_loss;
  return s;
}

}  // namespace stridemap
