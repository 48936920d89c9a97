// Garcia's simplest walker (model/simplest_walker.hpp) described through the walker interface
// (model/walker_description.hpp): the hip mass (order 0) and a foot mass of order epsilon (the limit
// m/M -> 0), lengths in leg lengths, time in sqrt(l/g). The derived equations are Garcia's eq. (3):
// the stance row at order 0 (the hip alone, an inverted pendulum), the swing row at order 1 (the foot
// hanging from the moving hip); the derived impact is the uneven-ground form of eq. (5), Garcia's on
// the guard phi = 2 theta (tests/test_derived_models.cpp).
#pragma once

#include <cmath>

#include "stridemap/config/keys.hpp"
#include "stridemap/model/walker_description.hpp"

namespace stridemap {

struct SimplestWalkerDescription {
  static constexpr int nq = 2;
  static constexpr int dim = 2;
  static constexpr bool dimensionless = true;
  static const char* name() { return "simplest_walker"; }
  static const char* summary() { return "Garcia's simplest walker"; }
  static std::vector<Coordinate> coordinates() { return {{"theta", "rad", "theta_dot"}, {"phi", "rad", "phi_dot"}}; }
  static KeyGroup parameters() { return {}; }  // none: the slope is ground.slope

  SimplestWalkerDescription() = default;
  explicit SimplestWalkerDescription(const Config&) {}
  double gravity() const { return 1.0; }
  Eigen::Vector2d default_q() const { return {0.2003, 0.4006}; }
  Eigen::Vector2d default_qd() const { return {-0.1998, -0.0158}; }

  // theta: stance leg from the slope normal, the walker moving toward decreasing theta (x forward);
  // phi: angle between the legs, the swing leg at theta - phi.
  template <class T, class B>
  void bodies(const Eigen::Matrix<T, 2, 1>& q, int, B& b) const {
    using std::cos;
    using std::sin;
    const Eigen::Matrix<T, 2, 1> hip(-sin(q[0]), cos(q[0]));
    b.point(1.0, hip);                                                                    // hip mass M = 1
    b.point(1.0, hip + Eigen::Matrix<T, 2, 1>(sin(q[0] - q[1]), -cos(q[0] - q[1])), 1);  // foot, m/M -> 0
  }
  template <class T>
  Eigen::Matrix<T, 2, 1> swing_contact(const Eigen::Matrix<T, 2, 1>& q, int) const {
    using std::sin;
    return {-sin(q[0]) + sin(q[0] - q[1]), -2.0 * sin(q[0] - 0.5 * q[1]) * sin(0.5 * q[1])};
  }
  template <class T>
  Eigen::Matrix<T, 2, 1> relabel(const Eigen::Matrix<T, 2, 1>& q) const {
    return {q[0] - q[1], -q[1]};
  }
  template <class T>
  T hip_height(const Eigen::Matrix<T, 2, 1>& q) const {
    using std::cos;
    return cos(q[0]);
  }
  // the legs pass when phi crosses zero downward (hybrid/planar_systems.hpp)
  template <class T>
  T arming(const Eigen::Matrix<T, 2, 1>& q, int) const {
    return -q[1];
  }
  static void rotate_frame(Eigen::Vector2d& q, double angle) { q[0] += angle; }
  template <class B>
  void drawing(const Eigen::Vector2d& q, int side, B& b) const {
    const Eigen::Vector2d hip(-std::sin(q[0]), std::cos(q[0]));
    b.limb(Eigen::Vector2d::Zero(), hip, LimbPart::stance);
    b.limb(hip, swing_contact<double>(q, side), LimbPart::swing);
    b.joint(hip);
  }
};

}  // namespace stridemap
