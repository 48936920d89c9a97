// Roll tracking by the spline PD law, Eqs. (26)-(27): a quintic reference q1d(t) from the boundary
// conditions of the text (q1, qd1, qdd1 at t = 0 and t = t_f), PD gains growing with the step time,
// k_p(t) = kp_rate t and k_d(t) = kd_rate t, t reset at each leg switch.
//
// The coefficients are computed from the boundary conditions, not copied: the printed ones
// (a1 = 0.51, a3 = -0.99, a4 = -0.96, a5 = 1.36) satisfy the same conditions with the opposite sign
// (qd1d(0) = +0.51, qd1d(t_f) = -0.636), i.e. they describe left support in the roll sense in which
// the text's qd1(0) = -0.51, qd1(t_f) = +0.63 describe right support (docs/conventions.md).
// The reference is written for right support; for left support it is mirrored (q1 -> -q1).
// Beyond t_f the reference continues as a straight line with the final rate.
#pragma once

#include <array>
#include <cmath>

namespace stridemap {

struct SplineRollParams {
  double q1_start = 0.0;    // q1d(0) [rad]
  double qd1_start = -0.51; // qd1d(0) [rad/s]
  double q1_end = 0.0;      // q1d(t_f) [rad]
  double qd1_end = 0.63;    // qd1d(t_f) [rad/s]
  double duration = 0.725;  // t_f [s]
  double kp_rate = 1000.0;  // k_p(t) = kp_rate t [N m/(rad s)]
  double kd_rate = 1000.0;  // k_d(t) = kd_rate t [N m s/(rad s)]
};

class SplineRollReference {
 public:
  SplineRollReference() { set(SplineRollParams{}); }
  explicit SplineRollReference(const SplineRollParams& p) { set(p); }
  void set(const SplineRollParams& p);
  const std::array<double, 6>& coefficients() const { return a_; }
  const SplineRollParams& params() const { return p_; }
  // Reference angle and rate for right support at step time t.
  void evaluate(double t, double& q1d, double& qd1d) const {
    if (t > p_.duration) {
      q1d = p_.q1_end + p_.qd1_end * (t - p_.duration);
      qd1d = p_.qd1_end;
      return;
    }
    q1d = a_[0] + t * (a_[1] + t * (a_[2] + t * (a_[3] + t * (a_[4] + t * a_[5]))));
    qd1d = a_[1] + t * (2.0 * a_[2] + t * (3.0 * a_[3] + t * (4.0 * a_[4] + t * 5.0 * a_[5])));
  }

 private:
  SplineRollParams p_;
  std::array<double, 6> a_{};
};

// tau_spl of Eq. (27): roll torque for support side sigma at step time t.
template <class T>
T spline_roll_torque(const SplineRollReference& ref, double t, int sigma, const T& q1, const T& qd1) {
  double q1d, qd1d;
  ref.evaluate(t, q1d, qd1d);
  const double kp = ref.params().kp_rate * t, kd = ref.params().kd_rate * t;
  return kp * (sigma * q1d - q1) + kd * (sigma * qd1d - qd1);
}

}  // namespace stridemap
