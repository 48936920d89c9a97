// simplest_walker: the simplest walking model of Garcia, Chatterjee, Ruina and Coleman (1998),
// "The simplest walking model: stability, complexity, and scaling", J. Biomech. Eng. 120.
// A point hip mass M on massless legs of length l, in the limit of vanishing foot mass m/M -> 0,
// time in units of sqrt(l/g). State x = (theta, phi, theta_dot, phi_dot): theta is the stance-leg
// angle from the slope normal, phi the angle between the legs (swing-leg angle theta - phi), the walker
// moves in the direction of decreasing theta (as in the paper). Equations (Garcia eq. 3):
//   theta'' = sin(theta - gamma)
//   phi''   = sin(theta - gamma) + (theta'^2 - cos(theta - gamma)) sin(phi)
// Heel strike (Garcia eq. 4): phi - 2 theta = 0 once the legs have passed (phi < 0), reached as a
// touchdown (phi - 2 theta increasing: the toe moving down; hybrid/events.hpp); the impact
// (Garcia eq. 5): theta+ = -theta-, phi+ = -2 theta-, theta'+ = cos(2 theta-) theta'-,
// phi'+ = cos(2 theta-) (1 - cos(2 theta-)) theta'-.
// Passive swing conserves E = theta'^2 / 2 + cos(theta - gamma) (the swing leg is massless).
#pragma once

#include <Eigen/Dense>
#include <cmath>

namespace stridemap {

class SimplestWalker {
 public:
  static constexpr int nq = 2;
  SimplestWalker() = default;
  explicit SimplestWalker(double slope) : slope_(slope) {}
  double slope() const { return slope_; }

  template <class T>
  Eigen::Matrix<T, 2, 1> acceleration(const Eigen::Matrix<T, 2, 1>& q, const Eigen::Matrix<T, 2, 1>& qd) const {
    using std::cos;
    using std::sin;
    const T s = sin(q[0] - slope_);
    return Eigen::Matrix<T, 2, 1>(s, s + (qd[0] * qd[0] - cos(q[0] - slope_)) * sin(q[1]));
  }
  double energy(const Eigen::Vector2d& q, const Eigen::Vector2d& qd) const {
    return 0.5 * qd[0] * qd[0] + std::cos(q[0] - slope_);
  }
  // Heel-strike function of Garcia's eq. (4); zero with the toe on the ground (away from phi = 0).
  template <class T>
  T heel_strike_function(const Eigen::Matrix<T, 2, 1>& q) const {
    return q[1] - 2.0 * q[0];
  }
  // Toe height above the slope and position along it, in leg lengths.
  double toe_height(const Eigen::Vector2d& q) const { return std::cos(q[0]) - std::cos(q[0] - q[1]); }
  double toe_forward(const Eigen::Vector2d& q) const { return -std::sin(q[0]) + std::sin(q[0] - q[1]); }
  double hip_height(const Eigen::Vector2d& q) const { return std::cos(q[0]); }

  template <class T>
  void impact(const Eigen::Matrix<T, 4, 1>& xm, Eigen::Matrix<T, 4, 1>& xp) const {
    using std::cos;
    const T c = cos(2.0 * xm[0]);
    xp[0] = -xm[0];
    xp[1] = -2.0 * xm[0];
    xp[2] = c * xm[2];
    xp[3] = c * (1.0 - c) * xm[2];
  }
  // Normal impulse along the new stance leg (per unit hip mass, dimensionless; > 0 is a valid
  // compressive impact) and the rate at which the trailing foot leaves the ground (>= 0 is valid).
  void impact_validity(const Eigen::Vector4d& xm, double& normal_impulse, double& trailing_lift) const;

 private:
  double slope_ = 0.0;
};

}  // namespace stridemap
