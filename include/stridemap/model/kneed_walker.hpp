// kneed_walker: McGeer's passive walker with knees (McGeer 1990, "Passive walking with knees"), in the
// point-foot, point-mass form of Hsu Chen (2007, "Passive dynamic walking with knees: a point foot
// model", MIT thesis, ch. 3): planar, a hip mass, each leg a thigh and a shank with a point mass each.
// Described only through the walker interface (model/walker_description.hpp); M, C, g, both impacts
// and every derivative are derived (model/derived_dynamics.hpp); it runs as hybrid/derived_system.hpp.
//
// A step: knee free after heel strike (three links: stance leg, swing thigh, swing shank), knee strike
// when the swing knee returns to its stop (plastic: the knee locks), knee locked (two links, the
// compass gait with distributed masses), heel strike (plastic, the knee held locked through it, as in
// McGeer and Hsu Chen; the new stance leg is straight). The stance knee is locked throughout.
//
// q = (q_stance, q_thigh, q_knee): q_stance the stance leg from the ground normal, positive with the
// hip ahead of (downhill from) the stance foot; q_thigh the swing thigh's absolute angle, positive
// with the knee behind the hip (the segment from knee to hip pitched forward); q_knee >= 0 the swing
// knee's flexion, the shank's absolute angle minus the thigh's (positive: foot behind the straight-leg
// position). Knee strike: q_knee returns to 0; heel strike: the swing foot's touchdown with the knee
// locked, at q_thigh = -q_stance. Hsu Chen's angles are from the vertical with the other sign:
// q_stance = -(q1_HC + slope), q_thigh = -(q2_HC + slope), q_knee = -(q3_HC - q2_HC); rates negated.
// docs/conventions.md section 13.
#pragma once

#include <cmath>

#include "stridemap/config/keys.hpp"
#include "stridemap/model/walker_description.hpp"

namespace stridemap {

struct KneedWalkerDescription {
  static constexpr int nq = 3;
  static constexpr int dim = 2;
  static constexpr int locking_joint = 2;  // the swing knee
  static const char* name() { return "kneed_walker"; }
  static const char* summary() { return "McGeer's kneed walker"; }
  static std::vector<Coordinate> coordinates() {
    return {{"q_stance", "rad", "qd_stance"}, {"q_thigh", "rad", "qd_thigh"}, {"q_knee", "rad", "qd_knee"}};
  }
  static KeyGroup parameters();  // model.pelvis_mass, thigh_mass, shank_mass, thigh_a/b, shank_a/b, g

  // Hsu Chen (2007) Table 3.1: masses [kg]; a: from the segment's lower end to its mass, b: from the
  // mass to its upper end [m] (shank: foot to knee, thigh: knee to hip)
  double mh = 0.5, mt = 0.5, ms = 0.05;
  double a1 = 0.375, b1 = 0.125, a2 = 0.175, b2 = 0.325;
  double g = 9.81;
  KneedWalkerDescription() = default;
  explicit KneedWalkerDescription(const Config& c);
  double shank() const { return a1 + b1; }
  double thigh() const { return a2 + b2; }
  double leg() const { return shank() + thigh(); }
  double gravity() const { return g; }
  // Hsu Chen's stable gait on 0.0504 rad (table 3.2), in these coordinates
  Eigen::Vector3d default_q() const { return {-0.2381, 0.2380, 0.0}; }
  Eigen::Vector3d default_qd() const { return {1.1014, 0.0399, 0.0}; }

  template <class T>
  static Eigen::Matrix<T, 2, 1> dir(const T& angle) {
    using std::cos;
    using std::sin;
    return {sin(angle), cos(angle)};  // from a segment's lower end to its upper end
  }
  template <class T, class B>
  void bodies(const Eigen::Matrix<T, 3, 1>& q, int, B& b) const {
    const Eigen::Matrix<T, 2, 1> up = dir(q[0]), thigh_dir = dir(q[1]), shank_dir = dir(T(q[1] + q[2]));
    const Eigen::Matrix<T, 2, 1> hip = leg() * up, knee = hip - thigh() * thigh_dir;
    b.point(ms, a1 * up);                      // stance shank
    b.point(mt, (shank() + a2) * up);          // stance thigh
    b.point(mh, hip);
    b.point(mt, hip - b2 * thigh_dir);         // swing thigh
    b.point(ms, knee - b1 * shank_dir);        // swing shank
  }
  template <class T>
  Eigen::Matrix<T, 2, 1> swing_contact(const Eigen::Matrix<T, 3, 1>& q, int) const {
    return leg() * dir(q[0]) - thigh() * dir(q[1]) - shank() * dir(T(q[1] + q[2]));
  }
  // The new stance leg is the old swing leg (straight: its knee is locked at heel strike), the new
  // swing thigh the old stance leg; the new swing knee, the old stance knee, is straight. Written as
  // the permutation (q_thigh, q_stance, q_knee), invertible, equal to (q_thigh, q_stance, 0) on the
  // locked states where heel strike happens.
  template <class T>
  Eigen::Matrix<T, 3, 1> relabel(const Eigen::Matrix<T, 3, 1>& q) const {
    return {q[1], q[0], q[2]};
  }
  template <class T>
  T hip_height(const Eigen::Matrix<T, 3, 1>& q) const {
    using std::cos;
    return leg() * cos(q[0]);
  }
  template <class T>
  Eigen::Matrix<T, 2, 1> hip_position(const Eigen::Matrix<T, 3, 1>& q, int) const {
    return leg() * dir(q[0]);
  }
  template <class T>
  Eigen::Matrix<T, 2, 1> push_point(const Eigen::Matrix<T, 3, 1>& q, int side) const {
    return hip_position<T>(q, side);  // a push acts on the hip
  }
  template <class B>
  void drawing(const Eigen::Vector3d& q, int side, B& b) const {
    const Eigen::Vector2d hip = leg() * dir(q[0]), knee = hip - thigh() * dir(q[1]);
    b.limb(Eigen::Vector2d::Zero(), hip, LimbPart::stance);  // the stance knee is locked: one segment
    b.limb(hip, knee, LimbPart::swing);
    b.limb(knee, swing_contact<double>(q, side), LimbPart::swing);
    b.joint(hip);
    b.joint(knee);
  }
  static void rotate_frame(Eigen::Vector3d& q, double angle) {
    q[0] -= angle;  // absolute angles turn with the ground; the knee's is relative
    q[1] -= angle;
  }
};

}  // namespace stridemap
