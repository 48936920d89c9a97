// The compass gait (model/compass_gait.hpp) described through the walker interface
// (model/walker_description.hpp): three point masses, the toe as the next contact, the leg swap as the
// relabelling. Its hand-written M, C, g and impact are tested equal to the derived ones
// (tests/test_derived_models.cpp).
#pragma once

#include <cmath>

#include "stridemap/config/keys.hpp"
#include "stridemap/model/compass_gait.hpp"
#include "stridemap/model/walker_description.hpp"

namespace stridemap {

struct CompassGaitDescription {
  static constexpr int nq = 2;
  static constexpr int dim = 2;
  static const char* name() { return "compass_gait"; }
  static const char* summary() { return "the planar compass gait"; }
  static std::vector<Coordinate> coordinates() {
    return {{"q_stance", "rad", "qd_stance"}, {"q_hip", "rad", "qd_hip"}};
  }
  static KeyGroup parameters();  // model.leg_mass, hip_mass, a, b, g (src/model/compass_gait.cpp)

  CompassGaitParams p;
  CompassGaitDescription() = default;
  explicit CompassGaitDescription(const CompassGaitParams& params) : p(params) {}
  explicit CompassGaitDescription(const Config& c);
  double gravity() const { return p.g; }
  Eigen::Vector2d default_q() const { return {-0.2, 0.4}; }
  Eigen::Vector2d default_qd() const { return {1.0, -0.5}; }

  template <class T, class B>
  void bodies(const Eigen::Matrix<T, 2, 1>& q, int, B& b) const {
    using std::cos;
    using std::sin;
    const double l = p.leg_length();
    const Eigen::Matrix<T, 2, 1> stance_dir(sin(q[0]), cos(q[0])), swing_dir(sin(q[0] + q[1]), cos(q[0] + q[1]));
    const Eigen::Matrix<T, 2, 1> hip = l * stance_dir;
    b.point(p.m, p.a * stance_dir);        // stance-leg mass, a from the foot
    b.point(p.mh, hip);                    // hip
    b.point(p.m, hip - p.b * swing_dir);   // swing-leg mass, b below the hip
  }
  template <class T>
  Eigen::Matrix<T, 2, 1> swing_contact(const Eigen::Matrix<T, 2, 1>& q, int) const {
    using std::sin;
    const double l = p.leg_length();
    // height as a product (the difference of cosines cancels near q = 0; hybrid/planar_systems.hpp)
    return {l * (sin(q[0]) - sin(q[0] + q[1])), 2.0 * l * sin(q[0] + 0.5 * q[1]) * sin(0.5 * q[1])};
  }
  template <class T>
  Eigen::Matrix<T, 2, 1> relabel(const Eigen::Matrix<T, 2, 1>& q) const {
    return {q[0] + q[1], -q[1]};  // the swing leg becomes the stance leg
  }
  template <class T>
  T hip_height(const Eigen::Matrix<T, 2, 1>& q) const {
    using std::cos;
    return p.leg_length() * cos(q[0]);
  }
  template <class T>
  Eigen::Matrix<T, 2, 1> push_point(const Eigen::Matrix<T, 2, 1>& q, int) const {
    using std::cos;
    using std::sin;
    return p.leg_length() * Eigen::Matrix<T, 2, 1>(sin(q[0]), cos(q[0]));
  }
  static void rotate_frame(Eigen::Vector2d& q, double angle) { q[0] -= angle; }
  template <class B>
  void drawing(const Eigen::Vector2d& q, int side, B& b) const {
    const Eigen::Vector2d hip = push_point<double>(q, side);
    b.limb(Eigen::Vector2d::Zero(), hip, LimbPart::stance);
    b.limb(hip, swing_contact<double>(q, side), LimbPart::swing);
    b.joint(hip);
  }
};

}  // namespace stridemap
