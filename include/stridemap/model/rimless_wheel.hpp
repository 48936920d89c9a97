// rimless_wheel: a point mass on N massless spokes of length l (McGeer 1990; Coleman, Chatterjee &
// Ruina 1997), rolling down a slope. Described only through the walker interface
// (model/walker_description.hpp); its equations, impact and every derivative are derived
// (model/derived_dynamics.hpp) and it runs as hybrid/derived_system.hpp.
//
// q = theta, the stance spoke's angle from the ground normal, positive with the hub ahead of (downhill
// from) the stance foot; spokes 2 alpha = 2 pi / N apart. A step starts at theta+ = -alpha and ends when
// the next spoke touches down at theta = alpha; the relabelling is theta -> theta - 2 alpha. The hub
// passing over the stance foot (theta = 0) arms the touchdown.
//
// Closed form (docs/conventions.md, tests/test_rimless_wheel.cpp): the swing conserves
// theta_dot^2 / 2 + (g/l) cos(theta + slope); angular momentum about the new foot gives
// theta_dot+ = cos(2 alpha) theta_dot-. The gait's post-impact rate w* solves
// w*^2 = cos^2(2 alpha) (w*^2 + 4 (g/l) sin(alpha) sin(slope)), its multiplier is cos^2(2 alpha), and it
// rolls on while w*^2 / 2 >= (g/l) (1 - cos(slope - alpha)) (the hub clears the top of its arc).
#pragma once

#include <cmath>

#include "stridemap/config/keys.hpp"
#include "stridemap/model/walker_description.hpp"

namespace stridemap {

struct RimlessWheelDescription {
  static constexpr int nq = 1;
  static constexpr int dim = 2;
  static const char* name() { return "rimless_wheel"; }
  static const char* summary() { return "the rimless wheel"; }
  static std::vector<Coordinate> coordinates() { return {{"theta", "rad", "theta_dot"}}; }
  static KeyGroup parameters();  // model.spokes, spoke_length, wheel_mass, g (src/model/rimless_wheel.cpp)

  int spokes = 8;
  double l = 1.0, mass = 1.0, g = 9.81;
  RimlessWheelDescription() = default;
  explicit RimlessWheelDescription(const Config& c);
  double alpha() const { return M_PI / spokes; }  // half the inter-spoke angle
  double gravity() const { return g; }
  Eigen::Matrix<double, 1, 1> default_q() const { return Eigen::Matrix<double, 1, 1>(-alpha()); }
  Eigen::Matrix<double, 1, 1> default_qd() const { return Eigen::Matrix<double, 1, 1>(1.0); }

  template <class T, class B>
  void bodies(const Eigen::Matrix<T, 1, 1>& q, int, B& b) const {
    using std::cos;
    using std::sin;
    b.point(mass, l * Eigen::Matrix<T, 2, 1>(sin(q[0]), cos(q[0])));  // the hub
  }
  // foot of the spoke ahead: hub + l (sin(2 alpha - theta), -cos(2 alpha - theta)); its height
  // l (cos theta - cos(2 alpha - theta)) written as the product 2 l sin(alpha) sin(alpha - theta)
  template <class T>
  Eigen::Matrix<T, 2, 1> swing_contact(const Eigen::Matrix<T, 1, 1>& q, int) const {
    using std::sin;
    const double a = alpha();
    return {l * (sin(q[0]) + sin(2.0 * a - q[0])), 2.0 * l * std::sin(a) * sin(a - q[0])};
  }
  template <class T>
  Eigen::Matrix<T, 1, 1> relabel(const Eigen::Matrix<T, 1, 1>& q) const {
    return Eigen::Matrix<T, 1, 1>(q[0] - 2.0 * alpha());
  }
  template <class T>
  T hip_height(const Eigen::Matrix<T, 1, 1>& q) const {
    using std::cos;
    return l * cos(q[0]);
  }
  // the hub passes over the stance foot
  template <class T>
  T arming(const Eigen::Matrix<T, 1, 1>& q, int) const {
    using std::sin;
    return l * sin(q[0]);
  }
  // the hub (drawn as the hip; a push acts there)
  template <class T>
  Eigen::Matrix<T, 2, 1> hip_position(const Eigen::Matrix<T, 1, 1>& q, int) const {
    using std::cos;
    using std::sin;
    return l * Eigen::Matrix<T, 2, 1>(sin(q[0]), cos(q[0]));
  }
  template <class T>
  Eigen::Matrix<T, 2, 1> push_point(const Eigen::Matrix<T, 1, 1>& q, int side) const {
    return hip_position<T>(q, side);
  }
  static void rotate_frame(Eigen::Matrix<double, 1, 1>& q, double angle) { q[0] -= angle; }
  // All N spokes from the hub: spoke k at 2 alpha k ahead of the stance spoke (k = 0 on the ground,
  // k = 1 the next to touch down, at swing_contact).
  template <class B>
  void drawing(const Eigen::Matrix<double, 1, 1>& q, int, B& b) const {
    const Eigen::Vector2d hub = l * Eigen::Vector2d(std::sin(q[0]), std::cos(q[0]));
    for (int k = 0; k < spokes; ++k) {
      const double down = 2.0 * alpha() * k - q[0];  // the spoke's angle from the hub's downward normal
      const LimbPart part = k == 0 ? LimbPart::stance : k == 1 ? LimbPart::swing : LimbPart::idle;
      b.limb(hub, Eigen::Vector2d(hub + l * Eigen::Vector2d(std::sin(down), -std::cos(down))), part);
    }
    b.joint(hub);
  }
};

}  // namespace stridemap
