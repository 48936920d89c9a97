// compass_gait: the planar compass biped on a slope (Goswami, Thuilot, Espiau 1998; Garcia et al.).
// Two rigid legs of length l = a + b with point masses m at distance a from the foot (b from the hip)
// and a hip point mass mh. Computes M, Christoffel C, g, energies, toe position and the impact by
// conservation of angular momentum (about the impact point for the whole walker, about the hip for the
// trailing leg), written independently of biped3d so that "biped3d with roll held at zero equals
// compass_gait" is a real check.
//
// Coordinates match biped3d's pitch coordinates: q[0] = stance-leg pitch (positive: hip ahead of the
// stance foot), q[1] = hip angle (swing leg relative to stance leg, swing pitch q[0] + q[1]).
// Ground frame: x downhill along the slope, z normal to it; gravity (g sin slope, -g cos slope).
#pragma once

#include <Eigen/Dense>
#include <cmath>

namespace stridemap {

struct CompassGaitParams {
  double m = 5.0;    // leg mass [kg]
  double mh = 10.0;  // hip mass [kg]
  double a = 0.5;    // foot to leg mass [m]
  double b = 0.5;    // leg mass to hip [m]
  double g = 9.81;   // gravity [m/s^2]
  double leg_length() const { return a + b; }
  double total_mass() const { return 2.0 * m + mh; }
};

template <class T> using Vec2T = Eigen::Matrix<T, 2, 1>;
template <class T> using Mat2T = Eigen::Matrix<T, 2, 2>;

struct CompassImpactResult {
  Eigen::Vector2d q_plus, qd_plus;
  Eigen::Vector2d impulse;                 // ground impulse on the new stance foot (x, z) [N s]
  Eigen::Vector2d trailing_foot_velocity;  // old stance foot just after impact [m/s]
};

class CompassGait {
 public:
  static constexpr int nq = 2;
  CompassGait() = default;
  CompassGait(const CompassGaitParams& p, double slope)
      : p_(p), slope_(slope), cos_slope_(std::cos(slope)), sin_slope_(std::sin(slope)) {}
  const CompassGaitParams& params() const { return p_; }
  double slope() const { return slope_; }

  template <class T>
  Mat2T<T> mass_matrix(const Vec2T<T>& q) const {
    using std::cos;
    const double l = p_.leg_length(), a = p_.a, b = p_.b, m = p_.m, mh = p_.mh;
    const T C2 = cos(q[1]);
    Mat2T<T> M;
    M(0, 0) = m * a * a + mh * l * l + m * (l * l + b * b - 2.0 * l * b * C2);
    M(0, 1) = m * (b * b - l * b * C2);
    M(1, 0) = M(0, 1);
    M(1, 1) = T(m * b * b);
    return M;
  }
  // Christoffel-symbol C (derived by hand; tests check Mdot - 2C skew and agreement with biped3d).
  template <class T>
  Mat2T<T> coriolis(const Vec2T<T>& q, const Vec2T<T>& qd) const {
    using std::sin;
    const T h = p_.m * p_.leg_length() * p_.b * sin(q[1]);
    Mat2T<T> C;
    C(0, 0) = h * qd[1];
    C(0, 1) = h * (qd[0] + qd[1]);
    C(1, 0) = -h * qd[0];
    C(1, 1) = T(0.0);
    return C;
  }
  template <class T>
  Vec2T<T> gravity(const Vec2T<T>& q) const {
    using std::cos;
    using std::sin;
    const double K = p_.m * p_.a + (p_.mh + p_.m) * p_.leg_length(), mb = p_.m * p_.b, g = p_.g;
    const double cp = cos_slope_, sp = sin_slope_;  // taken once: the field uses them on every call
    const T S1 = sin(q[0]), C1 = cos(q[0]), S12 = sin(q[0] + q[1]), C12 = cos(q[0] + q[1]);
    Vec2T<T> G;
    G[0] = g * (cp * (-K * S1 + mb * S12) - sp * (K * C1 - mb * C12));
    G[1] = g * (cp * mb * S12 + sp * mb * C12);
    return G;
  }
  // Positions (x, z) relative to the stance foot: stance-leg mass, hip, swing-leg mass, toe.
  template <class T>
  void points(const Vec2T<T>& q, Vec2T<T>& stance, Vec2T<T>& hip, Vec2T<T>& swing, Vec2T<T>& toe) const {
    using std::cos;
    using std::sin;
    const double l = p_.leg_length();
    const T S1 = sin(q[0]), C1 = cos(q[0]), S12 = sin(q[0] + q[1]), C12 = cos(q[0] + q[1]);
    stance = Vec2T<T>(p_.a * S1, p_.a * C1);
    hip = Vec2T<T>(l * S1, l * C1);
    swing = hip - p_.b * Vec2T<T>(S12, C12);
    toe = hip - l * Vec2T<T>(S12, C12);
  }
  template <class T>
  T potential_energy(const Vec2T<T>& q) const {
    Vec2T<T> s, h, w, t;
    points(q, s, h, w, t);
    const Vec2T<T> mz = p_.m * s + p_.mh * h + p_.m * w;
    return p_.g * (cos_slope_ * mz[1] - sin_slope_ * mz[0]);
  }
  template <class T>
  T kinetic_energy(const Vec2T<T>& q, const Vec2T<T>& qd) const {
    return T(0.5) * qd.dot(mass_matrix(q) * qd);
  }
  Eigen::Vector2d com(const Eigen::Vector2d& q) const;
  double toe_height(const Eigen::Vector2d& q) const;
  double toe_forward(const Eigen::Vector2d& q) const;
  double hip_height(const Eigen::Vector2d& q) const { return p_.leg_length() * std::cos(q[0]); }
  // Angular momentum (about +y; positive for forward rotation of a leg about its foot... see .cpp)
  // of all masses about the point `about`, and of the swing leg alone about the hip.
  double angular_momentum(const Eigen::Vector2d& q, const Eigen::Vector2d& qd, const Eigen::Vector2d& about) const;
  double swing_leg_angular_momentum_about_hip(const Eigen::Vector2d& q, const Eigen::Vector2d& qd) const;
  double stance_leg_angular_momentum_about_hip(const Eigen::Vector2d& q, const Eigen::Vector2d& qd) const;

  CompassImpactResult impact(const Eigen::Vector2d& q_minus, const Eigen::Vector2d& qd_minus) const;
  // The post-impact rates alone, templated for the reset Jacobian (same equations as impact()).
  template <class T>
  Vec2T<T> impact_rates(const Vec2T<T>& qm, const Vec2T<T>& qdm) const;

  // Positions of the stance mass, hip and swing mass, and their Jacobians d r / d q.
  template <class T> struct Kinematics {
    Vec2T<T> stance, hip, swing, toe;
    Mat2T<T> Js, Jh, Jw, Jt;
  };
  template <class T>
  Kinematics<T> kinematics(const Vec2T<T>& q) const {
    using std::cos;
    using std::sin;
    const double l = p_.leg_length();
    const T S1 = sin(q[0]), C1 = cos(q[0]), S12 = sin(q[0] + q[1]), C12 = cos(q[0] + q[1]);
    Kinematics<T> k;
    k.stance = Vec2T<T>(p_.a * S1, p_.a * C1);
    k.hip = Vec2T<T>(l * S1, l * C1);
    k.swing = k.hip - p_.b * Vec2T<T>(S12, C12);
    k.toe = k.hip - l * Vec2T<T>(S12, C12);
    k.Js << p_.a * C1, T(0.0), -p_.a * S1, T(0.0);
    k.Jh << l * C1, T(0.0), -l * S1, T(0.0);
    k.Jw << l * C1 - p_.b * C12, -p_.b * C12, -l * S1 + p_.b * S12, p_.b * S12;
    k.Jt << l * C1 - l * C12, -l * C12, -l * S1 + l * S12, l * S12;
    return k;
  }

 private:
  CompassGaitParams p_;
  double slope_ = 0.0, cos_slope_ = 1.0, sin_slope_ = 0.0;
};

// y-component of the planar cross product r x v for r = (x, z), v = (vx, vz): z vx - x vz,
// positive for a forward (downhill) rotation of a leg about its foot.
template <class T>
T planar_cross(const Vec2T<T>& r, const Vec2T<T>& v) {
  return r[1] * v[0] - r[0] * v[1];
}

// Conservation of angular momentum (Goswami et al. 1998): across the impact, (i) the whole walker's
// angular momentum about the impact point and (ii) the trailing leg's about the hip are unchanged,
// because the only impulses act at the impact point and, on the trailing leg, at the hip. Both are
// linear in the rates, L = Q(q) qd, which gives Q+(q+) qd+ = Q-(q-) qd- (the paper's Eq. 2).
template <class T>
Vec2T<T> CompassGait::impact_rates(const Vec2T<T>& qm, const Vec2T<T>& qdm) const {
  const Vec2T<T> qp(qm[0] + qm[1], -qm[1]);  // relabelling: the trailing leg becomes the swing leg
  const Kinematics<T> km = kinematics(qm), kp = kinematics(qp);
  const double m = p_.m, mh = p_.mh;
  Mat2T<T> Qm, Qp;
  for (int j = 0; j < 2; ++j) {
    const Vec2T<T> e = Vec2T<T>::Unit(j);
    Qm(0, j) = m * planar_cross<T>(km.stance - km.toe, km.Js * e) + mh * planar_cross<T>(km.hip - km.toe, km.Jh * e) +
               m * planar_cross<T>(km.swing - km.toe, km.Jw * e);
    Qm(1, j) = m * planar_cross<T>(km.stance - km.hip, km.Js * e);
    Qp(0, j) = m * planar_cross<T>(kp.stance, kp.Js * e) + mh * planar_cross<T>(kp.hip, kp.Jh * e) +
               m * planar_cross<T>(kp.swing, kp.Jw * e);
    Qp(1, j) = m * planar_cross<T>(kp.swing - kp.hip, kp.Jw * e);
  }
  return Qp.inverse() * (Qm * qdm);
}

}  // namespace stridemap
