// The paper's 3D biped (model/biped3d.hpp) described through the walker interface
// (model/walker_description.hpp): the three point masses of Biped3d::points, the swing toe as the next
// contact, Eq. (24) as the relabelling with the support side switched, the left/right mirror
// (q1 -> -q1). Its closed forms (M, Christoffel C, Eq. 8's g, the Eq. 2 impact) stay the fast path
// and are tested equal to the derived ones (tests/test_derived_models.cpp).
#pragma once

#include "stridemap/config/keys.hpp"
#include "stridemap/model/biped3d.hpp"
#include "stridemap/model/biped3d_impact.hpp"
#include "stridemap/model/walker_description.hpp"

namespace stridemap {

struct Biped3dDescription {
  static constexpr int nq = 3;
  static constexpr int dim = 3;
  static const char* name() { return "biped3d"; }
  static const char* summary() { return "the paper's 3D biped"; }
  static std::vector<Coordinate> coordinates() {
    return {{"q1", "rad", "qd1"}, {"q2", "rad", "qd2"}, {"q3", "rad", "qd3"}};
  }
  static KeyGroup parameters();  // model.m1..m3, l1..l3, g (src/model/biped3d.cpp)

  Biped3dParams p;
  Biped3dDescription() = default;
  explicit Biped3dDescription(const Biped3dParams& params) : p(params) {}
  explicit Biped3dDescription(const Config& c);
  double gravity() const { return p.g; }
  Eigen::Vector3d default_q() const { return {0.0, -0.19, 0.38}; }
  Eigen::Vector3d default_qd() const { return {-0.51, 0.86, -0.4}; }

  template <class T, class B>
  void bodies(const Eigen::Matrix<T, 3, 1>& q, int side, B& b) const {
    const Biped3dPoints<T> pts = Biped3d(p, 0.0).points(q, side);
    b.point(p.m1, pts.stance_leg);
    b.point(p.m2, pts.pelvis);
    b.point(p.m3, pts.swing_leg);
  }
  template <class T>
  Eigen::Matrix<T, 3, 1> swing_contact(const Eigen::Matrix<T, 3, 1>& q, int side) const {
    return Biped3d(p, 0.0).points(q, side).toe;
  }
  template <class T>
  Eigen::Matrix<T, 3, 1> relabel(const Eigen::Matrix<T, 3, 1>& q) const {
    return biped3d_relabel<T>(q);
  }
  static int side_after(int side) { return -side; }
  static Eigen::Vector3d mirror_signs() { return {-1.0, 1.0, 1.0}; }
  template <class T>
  T hip_height(const Eigen::Matrix<T, 3, 1>& q) const {
    using std::cos;
    return cos(q[0]) * p.l1 * cos(q[1]);
  }
  template <class T>
  Eigen::Matrix<T, 3, 1> push_point(const Eigen::Matrix<T, 3, 1>& q, int side) const {
    return Biped3d(p, 0.0).points(q, side).pelvis;
  }
  static void rotate_frame(Eigen::Vector3d& q, double angle) { q[1] -= angle; }
  // The axes about which the impact conserves the angular momentum about the new contact: the roll
  // axis x and the rolled pitch axis R(q1) y (the flat foot holds yaw; model/biped3d_impact.hpp).
  Eigen::Matrix<double, 3, 2> momentum_axes(const Eigen::Vector3d& q_plus) const {
    Eigen::Matrix<double, 3, 2> a;
    a << 1.0, 0.0, 0.0, std::cos(q_plus[0]), 0.0, -std::sin(q_plus[0]);
    return a;
  }
};

}  // namespace stridemap
