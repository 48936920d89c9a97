// The rod-legged compass gait of examples/own_walker, described once (docs/own_walker.md): legs as
// uniform rods (mass m, length l, inertia m l^2 / 12 about the centre) and a point mass at the hip;
// stridemap derives M, C, g, the impact and every derivative. Two programs use it: own_walker (the
// command line, own_walker.cpp) and the library rod_leg_walker that the Python module loads
// (rod_leg_walker_library.cpp).
//
// Coordinates: q_stance, the stance leg from the ground normal (positive with the hip ahead of the
// foot); q_swing, the swing leg's absolute angle (positive with its foot behind the hip).
#pragma once

#include <cmath>

#include "stridemap/hybrid/derived_system.hpp"
#include "stridemap/register_walker.hpp"

namespace own_walker {

struct RodLegWalker {
  static constexpr int nq = 2;
  static constexpr int dim = 2;
  static const char* name() { return "rod_leg_walker"; }
  static const char* summary() { return "the compass gait with rod legs (examples/own_walker)"; }
  static std::vector<stridemap::Coordinate> coordinates() {
    return {{"q_stance", "rad", "qd_stance"}, {"q_swing", "rad", "qd_swing"}};
  }
  // its model.* keys: name, unit, default, bounds, meaning (they appear in `own_walker keys`)
  static stridemap::KeyGroup parameters() {
    return {stridemap::number_key("model.rod_mass", "kg", 5.0, 1e-6, 1e4, "rod_leg_walker: mass of each leg"),
            stridemap::number_key("model.rod_length", "m", 1.0, 1e-3, 100, "rod_leg_walker: leg length"),
            stridemap::number_key("model.pelvis", "kg", 10.0, 0.0, 1e4, "rod_leg_walker: hip point mass"),
            stridemap::number_key("model.g", "m/s^2", 9.81, 1e-6, 1e3, "gravitational acceleration")};
  }

  double m = 5.0, l = 1.0, mh = 10.0, g = 9.81;
  RodLegWalker() = default;
  explicit RodLegWalker(const stridemap::Config& c)
      : m(c.number("model.rod_mass")), l(c.number("model.rod_length")), mh(c.number("model.pelvis")),
        g(c.number("model.g")) {}
  double gravity() const { return g; }
  Eigen::Vector2d default_q() const { return {-0.2, 0.2}; }
  Eigen::Vector2d default_qd() const { return {1.2, 0.1}; }

  template <class T>
  static Eigen::Matrix<T, 2, 1> up(const T& a) {  // from a leg's foot toward its hip
    using std::cos;
    using std::sin;
    return {sin(a), cos(a)};
  }
  // the bodies, as functions of q written once for any scalar type
  template <class T, class B>
  void bodies(const Eigen::Matrix<T, 2, 1>& q, int, B& b) const {
    const Eigen::Matrix<T, 2, 1> hip = l * up(q[0]);
    const double I = m * l * l / 12.0;
    b.rigid(m, I, Eigen::Matrix<T, 2, 1>(0.5 * hip), q[0]);                  // stance leg
    b.point(mh, hip);                                                      // hip
    b.rigid(m, I, Eigen::Matrix<T, 2, 1>(hip - 0.5 * l * up(q[1])), q[1]);  // swing leg
  }
  // the point that lands next, and the coordinates from there
  template <class T>
  Eigen::Matrix<T, 2, 1> swing_contact(const Eigen::Matrix<T, 2, 1>& q, int) const {
    return l * (up(q[0]) - up(q[1]));
  }
  template <class T>
  Eigen::Matrix<T, 2, 1> relabel(const Eigen::Matrix<T, 2, 1>& q) const {
    return {q[1], q[0]};
  }
  template <class T>
  T hip_height(const Eigen::Matrix<T, 2, 1>& q) const {
    using std::cos;
    return l * cos(q[0]);
  }
  template <class T>  // where `report` draws the hip
  Eigen::Matrix<T, 2, 1> hip_position(const Eigen::Matrix<T, 2, 1>& q, int) const {
    return l * up(q[0]);
  }
  static void rotate_frame(Eigen::Vector2d& q, double angle) { q.array() -= angle; }
};

}  // namespace own_walker
