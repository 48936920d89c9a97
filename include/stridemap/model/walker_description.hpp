// A walker described once: the interface a model implements so that stridemap derives its equations
// (model/derived_dynamics.hpp) and runs every analysis on it (hybrid/derived_system.hpp). The three
// shipped walkers are re-expressed this way (model/*_description.hpp) and their hand-written closed
// forms are tested equal to the derived ones; the rimless wheel exists only as a description.
//
// A description D is a class with
//
//   static constexpr int nq;    generalised coordinates q (angles, relative to the stance contact)
//   static constexpr int dim;   2: planar, positions (x, z); 3: spatial, (x, y, z). Ground frame: x
//                               forward (downhill), y left, z up from the ground; origin at the stance
//                               contact (the stance foot, the spoke on the ground).
//   static const char* name();  its model.type
//   static const char* summary();  one line for the model.type key's documentation
//   static std::vector<Coordinate> coordinates();  name, unit and rate name of each q
//   static KeyGroup parameters();  its model.* keys (config/keys.hpp): name, unit, default, bounds, doc.
//                               They appear in `stridemap keys` and docs/config.md through the model
//                               registry. A key several models read (model.g) is declared by each alike.
//   explicit D(const Config&);  reads those keys (ConfigError naming the key for a bad combination)
//   double gravity() const;     |g| (1 for a dimensionless model)
//   Eigen::Matrix<double, nq, 1> default_q() const, default_qd() const;  initial post-impact state
//
//   template <class T, class B> void bodies(const Eigen::Matrix<T, nq, 1>& q, int side, B& b) const;
//       calls, for every body,  b.point(mass, position)  or  b.point(mass, position, order)
//       or (planar)  b.rigid(mass, inertia about the centre of mass, position, angle[, order]);
//       position: Eigen vector of T (dim entries, relative to the stance contact); angle: the body's
//       orientation, increasing when it pitches forward (from +z toward +x). `order` k > 0 declares the
//       mass as of order epsilon^k: the massless limit (the simplest walker's feet). Each row of the
//       equations is then taken at the lowest order that contributes to it (derived_dynamics.hpp).
//   template <class T> Eigen::Matrix<T, dim, 1> swing_contact(const Eigen::Matrix<T, nq, 1>& q, int side) const;
//       the point that touches down next (swing foot, next spoke); its height is the heel-strike guard
//   template <class T> Eigen::Matrix<T, nq, 1> relabel(const Eigen::Matrix<T, nq, 1>& q) const;
//       the coordinates of the same configuration described from the new contact (affine in q: leg
//       swap, spoke advance); the rates map by its Jacobian
//   template <class T> T hip_height(const Eigen::Matrix<T, nq, 1>& q) const;  for falls.min_hip_height
//
// and optionally
//
//   static int side_after(int side);   the support side after a heel strike (default: unchanged; a
//                                      spatial walker with a left and a right leg returns -side, and
//                                      then has a support side: initial.side, the stride map)
//   static Eigen::Matrix<double, nq, 1> mirror_signs();  the left/right mirror on q and qd (default:
//                                      the identity, no mirror); declared mirrors are tested
//   template <class T> T arming(q, side) const;  upward zero arms heel strike (default: the swing
//                                      contact's x, "legs pass")
//   template <class T> Eigen::Matrix<T, dim, 1> hip_position(q, side) const;  the hip, as `stridemap
//                                      report` draws it (default: hip_height above the stance contact)
//   template <class T> Eigen::Matrix<T, dim, 1> push_point(q, side) const;  where a push acts
//                                      (default: none, the model has no push model)
//   static void rotate_frame(Eigen::Matrix<double, nq, 1>& q, double angle);  the same configuration
//                                      on ground turned by `angle` (slope changes; default: none)
//   template <class B> void drawing(const Eigen::Matrix<double, nq, 1>& q, int side, B& b) const;
//                                      how `stridemap report` draws it: b.limb(from, to, part) for
//                                      each segment (leg, thigh, shank, spoke; positions as in
//                                      bodies, part LimbPart::stance / swing / idle) and b.joint(p)
//                                      for each joint (hip, knee, hub; the first is the one the view
//                                      follows). Default: each body of bodies() a joint, no limbs.
//   static constexpr bool dimensionless = true;  time in sqrt(l/g), lengths in leg lengths
//   Eigen::Matrix<double, 3, k> momentum_axes(q_plus) const;  spatial: the axes about which the impact
//                                      conserves the angular momentum about the new contact (the
//                                      physics suite checks them; planar: the y axis, always)
//   static constexpr int locking_joint = j;  coordinate j is a joint angle with a stop at 0 (values
//                                      >= 0 flexed), the swing knee: free after heel strike, it locks
//                                      when it returns to 0 (knee strike, the simulator's lock event:
//                                      a plastic impulse on row j, qd_j+ = 0, the other rows' momenta
//                                      kept), stays locked (q_j = 0 a constraint: row j's equation
//                                      carries the stop's torque) and is held locked through heel
//                                      strike, which only a locked walker can reach. Three modes a
//                                      step then: heel strike, knee free, knee strike, knee locked.
//
// The impact at heel strike is rigid and plastic, the new contact sticks and the old one is released
// (derived_dynamics.hpp: DerivedModel::impact). Mode and guard layout is the shared one of
// hybrid/events.hpp (legs pass arms heel strike; falls).
#pragma once

#include <Eigen/Dense>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "stridemap/config/keys.hpp"

namespace stridemap {

// A drawn segment's part in the gait (report/gait_animation.cpp colours them): the one carrying the
// walker, the one that touches down next, any other (the rimless wheel's spokes in the air).
enum class LimbPart { stance, swing, idle };

struct Coordinate {
  std::string name;       // e.g. "theta"
  std::string unit;       // e.g. "rad"
  std::string rate_name;  // e.g. "theta_dot"
};

namespace description_detail {
template <class D>
using QVec = Eigen::Matrix<double, D::nq, 1>;

template <class D, class = void>
struct has_side_after : std::false_type {};
template <class D>
struct has_side_after<D, std::void_t<decltype(D::side_after(1))>> : std::true_type {};

template <class D, class = void>
struct has_mirror_signs : std::false_type {};
template <class D>
struct has_mirror_signs<D, std::void_t<decltype(D::mirror_signs())>> : std::true_type {};

template <class D, class = void>
struct has_arming : std::false_type {};
template <class D>
struct has_arming<D, std::void_t<decltype(std::declval<const D&>().template arming<double>(std::declval<const QVec<D>&>(), 1))>>
    : std::true_type {};

template <class D, class = void>
struct has_push_point : std::false_type {};
template <class D>
struct has_push_point<
    D, std::void_t<decltype(std::declval<const D&>().template push_point<double>(std::declval<const QVec<D>&>(), 1))>>
    : std::true_type {};

template <class D, class = void>
struct has_drawing : std::false_type {};
template <class D>
struct has_drawing<D, std::void_t<decltype(std::declval<const D&>().drawing(std::declval<const QVec<D>&>(), 1,
                                                                             std::declval<int&>()))>>
    : std::true_type {};

// A body sink (bodies()) that marks every body as a joint of the drawing: the default drawing.
template <class B>
struct BodiesAsJoints {
  B& b;
  template <class V>
  void point(double, const V& r, int = 0) {
    b.joint(r);
  }
  template <class V>
  void rigid(double, double, const V& r, double, int = 0) {
    b.joint(r);
  }
};

template <class D, class = void>
struct has_hip_position : std::false_type {};
template <class D>
struct has_hip_position<
    D, std::void_t<decltype(std::declval<const D&>().template hip_position<double>(std::declval<const QVec<D>&>(), 1))>>
    : std::true_type {};

template <class D, class = void>
struct is_dimensionless : std::false_type {};
template <class D>
struct is_dimensionless<D, std::void_t<decltype(D::dimensionless)>> : std::bool_constant<D::dimensionless> {};

template <class D, class = void>
struct locking_joint_of : std::integral_constant<int, -1> {};
template <class D>
struct locking_joint_of<D, std::void_t<decltype(D::locking_joint)>> : std::integral_constant<int, D::locking_joint> {};

template <class D, class = void>
struct has_rotate_frame : std::false_type {};
template <class D>
struct has_rotate_frame<D, std::void_t<decltype(D::rotate_frame(std::declval<QVec<D>&>(), 0.0))>> : std::true_type {};
}  // namespace description_detail

// The optional parts of a description, with their defaults.
template <class D>
struct DescriptionTraits {
  static constexpr bool has_push_model = description_detail::has_push_point<D>::value;
  static constexpr bool can_rotate_frame = description_detail::has_rotate_frame<D>::value;
  static constexpr bool declares_mirror = description_detail::has_mirror_signs<D>::value;
  // declares side_after (a left and a right support, swapped at every heel strike)
  static constexpr bool alternates_side = description_detail::has_side_after<D>::value;
  static constexpr bool dimensionless = description_detail::is_dimensionless<D>::value;
  // the coordinate of a joint with a stop (the swing knee), -1 for none
  static constexpr int locking_joint = description_detail::locking_joint_of<D>::value;
  static constexpr bool has_locking_joint = locking_joint >= 0;
  static_assert(locking_joint < D::nq, "locking_joint must name a coordinate");
  static int side_after(int side) {
    if constexpr (description_detail::has_side_after<D>::value) {
      return D::side_after(side);
    } else {
      return side;
    }
  }
  // The description's drawing of configuration q (see drawing above), into b.
  template <class B>
  static void draw(const D& d, const Eigen::Matrix<double, D::nq, 1>& q, int side, B& b) {
    if constexpr (description_detail::has_drawing<D>::value) {
      d.drawing(q, side, b);
    } else {
      description_detail::BodiesAsJoints<B> sink{b};
      d.template bodies<double>(q, side, sink);
    }
  }
  static Eigen::Matrix<double, D::nq, 1> mirror_signs() {
    if constexpr (declares_mirror) {
      return D::mirror_signs();
    } else {
      return Eigen::Matrix<double, D::nq, 1>::Ones();
    }
  }
};

}  // namespace stridemap
