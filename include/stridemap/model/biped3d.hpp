// biped3d: the simplest 3D biped of "Three-Dimensional Limit Cycle Walking with Joint Actuation"
// (paper Fig. 1, Table I). Three links (stance leg, pelvis, swing leg) with point masses at their
// midpoints, three joints: ankle roll q1, ankle pitch q2, hip pitch q3. Computes the kinematics, the
// Lagrangian terms of Eq. (1) (M, Christoffel C, g), energies, centre of mass, toe position and
// angular momentum. Knows nothing of integrators, controllers or files.
//
// Conventions (docs/conventions.md has the derivation):
//   ground frame: x downhill along the slope (walking direction), y to the walker's left, z normal
//   to the ground, up. Gravity is (g sin(slope), 0, -g cos(slope)) in this frame.
//   q1: roll of the whole body about the stance ankle, positive when the stance leg leans to the
//       left (rotation by q1 about -x). All links share this frontal-plane orientation R(q1).
//   q2: stance-leg pitch, positive when the hip is ahead of the stance foot (rotation about y').
//   q3: hip pitch, the swing leg relative to the stance leg; the swing leg's absolute pitch is
//       q2 + q3, positive when the swing toe is behind the hip.
//   side sigma: +1 right-leg support (the pelvis points from the stance hip to the left, +y),
//       -1 left-leg support (pelvis points right). The two are mirror images (y -> -y, q1 -> -q1).
//
// Eq. (8) corrections found by differentiating the potential (see tests/test_biped3d.cpp):
//   alpha = (m2 + 2 m3) l2 / 2        (printed: l3)
//   beta  = (m1 + 2 m2 + 2 m3) l1 / 2 (printed: m1 + 2 m2 + m3)
//   gamma = m3 l3 / 2                 (printed: l2)
//   g1 = -sigma alpha C1 - (beta C2 - gamma C23) S1   (printed: +alpha C1, and S23 where C23 belongs)
// The printed sign of alpha is that of sigma = -1 in our roll sense.
#pragma once

#include <Eigen/Dense>
#include <array>
#include <cmath>

namespace stridemap {

struct Biped3dParams {
  double m1 = 5.0;   // stance-leg mass [kg]
  double m2 = 10.0;  // pelvis mass [kg]
  double m3 = 5.0;   // swing-leg mass [kg]
  double l1 = 1.0;   // stance-leg length [m]
  double l2 = 0.3;   // pelvis length [m]
  double l3 = 1.0;   // swing-leg length [m]
  double g = 9.81;   // gravity [m/s^2]
  double total_mass() const { return m1 + m2 + m3; }
};

template <class T> using Vec3T = Eigen::Matrix<T, 3, 1>;
template <class T> using Mat3T = Eigen::Matrix<T, 3, 3>;

// Positions of the bodies in the ground frame, origin at the stance ankle.
template <class T> struct Biped3dPoints {
  Vec3T<T> stance_leg;  // mass m1, midpoint of the stance leg
  Vec3T<T> hip;         // stance hip (top of the stance leg)
  Vec3T<T> pelvis;      // mass m2, pelvis midpoint
  Vec3T<T> swing_hip;   // far end of the pelvis, where the swing leg hangs
  Vec3T<T> swing_leg;   // mass m3, midpoint of the swing leg
  Vec3T<T> toe;         // swing toe
};

class Biped3d {
 public:
  static constexpr int nq = 3;
  using Vec = Eigen::Vector3d;
  using Mat = Eigen::Matrix3d;

  Biped3d() = default;
  Biped3d(const Biped3dParams& p, double slope)
      : p_(p), slope_(slope), cos_slope_(std::cos(slope)), sin_slope_(std::sin(slope)) {}
  const Biped3dParams& params() const { return p_; }
  double slope() const { return slope_; }
  double cos_slope() const { return cos_slope_; }  // taken once: the field uses them on every call
  double sin_slope() const { return sin_slope_; }

  // Forward kinematics, templated so that it can be differentiated (tests, impact, saltation).
  template <class T>
  Biped3dPoints<T> points(const Vec3T<T>& q, int sigma) const {
    using std::cos;
    using std::sin;
    const T S1 = sin(q[0]), C1 = cos(q[0]);
    const T S2 = sin(q[1]), C2 = cos(q[1]);
    const T S23 = sin(q[1] + q[2]), C23 = cos(q[1] + q[2]);
    const double s = sigma;
    // rolled-frame (before roll) coordinates (x, y, z); y is constant for each body.
    auto roll = [&](const T& x, const T& y, const T& z) {
      return Vec3T<T>(x, C1 * y + S1 * z, -S1 * y + C1 * z);
    };
    Biped3dPoints<T> b;
    b.stance_leg = roll(0.5 * p_.l1 * S2, T(0.0), 0.5 * p_.l1 * C2);
    b.hip = roll(p_.l1 * S2, T(0.0), p_.l1 * C2);
    b.pelvis = roll(p_.l1 * S2, T(0.5 * s * p_.l2), p_.l1 * C2);
    b.swing_hip = roll(p_.l1 * S2, T(s * p_.l2), p_.l1 * C2);
    b.swing_leg = roll(p_.l1 * S2 - 0.5 * p_.l3 * S23, T(s * p_.l2), p_.l1 * C2 - 0.5 * p_.l3 * C23);
    b.toe = roll(p_.l1 * S2 - p_.l3 * S23, T(s * p_.l2), p_.l1 * C2 - p_.l3 * C23);
    return b;
  }

  // Inertia matrix M(q) of Eq. (1) (closed form; tests compare with sum m J^T J).
  template <class T>
  Mat3T<T> mass_matrix(const Vec3T<T>& q, int sigma) const {
    using std::cos;
    using std::sin;
    const double a = 0.5 * p_.l1, b = 0.5 * p_.l3, l1 = p_.l1, l2 = p_.l2;
    const double m1 = p_.m1, m2 = p_.m2, m3 = p_.m3;
    const T S2 = sin(q[1]), C2 = cos(q[1]), C3 = cos(q[2]);
    const T S23 = sin(q[1] + q[2]), C23 = cos(q[1] + q[2]);
    const T z3 = l1 * C2 - b * C23;  // swing-leg mass height in the rolled frame
    Mat3T<T> M;
    M(0, 0) = m1 * a * a * C2 * C2 + m2 * (0.25 * l2 * l2 + l1 * l1 * C2 * C2) + m3 * (l2 * l2 + z3 * z3);
    const double k1 = (0.5 * m2 + m3) * l2 * l1, k2 = m3 * l2 * b;
    M(0, 1) = double(sigma) * (k1 * S2 - k2 * S23);
    M(0, 2) = -double(sigma) * k2 * S23;
    M(1, 1) = m1 * a * a + m2 * l1 * l1 + m3 * (l1 * l1 + b * b - 2.0 * l1 * b * C3);
    M(1, 2) = m3 * (b * b - l1 * b * C3);
    M(2, 2) = T(m3 * b * b);
    M(1, 0) = M(0, 1);
    M(2, 0) = M(0, 2);
    M(2, 1) = M(1, 2);
    return M;
  }

  // dM/dq_k for k = 0, 1, 2 (M does not depend on q1: dM/dq1 = 0).
  template <class T>
  void mass_matrix_derivatives(const Vec3T<T>& q, int sigma, std::array<Mat3T<T>, 3>& dM) const {
    using std::cos;
    using std::sin;
    const double a = 0.5 * p_.l1, b = 0.5 * p_.l3, l1 = p_.l1, l2 = p_.l2;
    const double m1 = p_.m1, m2 = p_.m2, m3 = p_.m3;
    const T S2 = sin(q[1]), C2 = cos(q[1]), S3 = sin(q[2]);
    const T S23 = sin(q[1] + q[2]), C23 = cos(q[1] + q[2]);
    const T z3 = l1 * C2 - b * C23;
    const double k1 = (0.5 * m2 + m3) * l2 * l1, k2 = m3 * l2 * b;
    dM[0].setZero();
    Mat3T<T>& d2 = dM[1];
    Mat3T<T>& d3 = dM[2];
    d2(0, 0) = -2.0 * (m1 * a * a + m2 * l1 * l1) * C2 * S2 + 2.0 * m3 * z3 * (-l1 * S2 + b * S23);
    d3(0, 0) = 2.0 * m3 * z3 * (b * S23);
    d2(0, 1) = double(sigma) * (k1 * C2 - k2 * C23);
    d3(0, 1) = -double(sigma) * k2 * C23;
    d2(0, 2) = -double(sigma) * k2 * C23;
    d3(0, 2) = -double(sigma) * k2 * C23;
    d2(1, 1) = T(0.0);
    d3(1, 1) = 2.0 * m3 * l1 * b * S3;
    d2(1, 2) = T(0.0);
    d3(1, 2) = m3 * l1 * b * S3;
    d2(2, 2) = T(0.0);
    d3(2, 2) = T(0.0);
    for (Mat3T<T>* d : {&d2, &d3}) {
      (*d)(1, 0) = (*d)(0, 1);
      (*d)(2, 0) = (*d)(0, 2);
      (*d)(2, 1) = (*d)(1, 2);
    }
  }

  // Coriolis/centrifugal matrix from the Christoffel symbols of the first kind:
  // C_ij = sum_k Gamma_ijk qd_k, Gamma_ijk = (dM_ij/dq_k + dM_ik/dq_j - dM_jk/dq_i) / 2.
  // This choice makes Mdot - 2C skew-symmetric (tests) and, for this model, makes the paper's
  // decoupling (Eqs. 5-7) exact: every qd1-dependent term of the pitch rows sits in column 1
  // (Gamma_ik1 = 0 for pitch i, k because M_1j = -d(sum m y z)/dq_j is a gradient).
  template <class T>
  Mat3T<T> coriolis(const Vec3T<T>& q, const Vec3T<T>& qd, int sigma) const {
    std::array<Mat3T<T>, 3> dM;
    mass_matrix_derivatives(q, sigma, dM);
    Mat3T<T> C = Mat3T<T>::Zero();
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        for (int k = 0; k < 3; ++k)  // dM/dq1 = 0, but dM_i1/dq_j is not: k = 0 contributes
          C(i, j) += 0.5 * (dM[k](i, j) + dM[j](i, k) - dM[i](j, k)) * qd[k];
    return C;
  }

  // Gravity term g(q) = dV/dq (Eq. 8 with corrected constants, generalised to a slope).
  template <class T>
  Vec3T<T> gravity(const Vec3T<T>& q, int sigma) const {
    using std::cos;
    using std::sin;
    const T S1 = sin(q[0]), C1 = cos(q[0]), S2 = sin(q[1]), C2 = cos(q[1]);
    const T S23 = sin(q[1] + q[2]), C23 = cos(q[1] + q[2]);
    const double cp = cos_slope_, sp = sin_slope_, g = p_.g;
    const double al = alpha(), be = beta(), ga = gamma();
    Vec3T<T> G;
    G[0] = g * cp * (-S1 * (be * C2 - ga * C23) - double(sigma) * al * C1);
    G[1] = g * (cp * C1 * (ga * S23 - be * S2) - sp * (be * C2 - ga * C23));
    G[2] = g * ga * (cp * C1 * S23 + sp * C23);
    return G;
  }

  // Eq. (8) constants, corrected.
  double alpha() const { return 0.5 * (p_.m2 + 2.0 * p_.m3) * p_.l2; }
  double beta() const { return 0.5 * (p_.m1 + 2.0 * p_.m2 + 2.0 * p_.m3) * p_.l1; }
  double gamma() const { return 0.5 * p_.m3 * p_.l3; }

  // Potential energy relative to the stance foot, gravity tilted by the slope.
  template <class T>
  T potential_energy(const Vec3T<T>& q, int sigma) const {
    const Vec3T<T> c = com(q, sigma);
    return p_.total_mass() * p_.g * (cos_slope_ * c[2] - sin_slope_ * c[0]);
  }
  template <class T>
  T kinetic_energy(const Vec3T<T>& q, const Vec3T<T>& qd, int sigma) const {
    return T(0.5) * qd.dot(mass_matrix(q, sigma) * qd);
  }

  template <class T>
  Vec3T<T> com(const Vec3T<T>& q, int sigma) const {
    const Biped3dPoints<T> b = points(q, sigma);
    return (p_.m1 * b.stance_leg + p_.m2 * b.pelvis + p_.m3 * b.swing_leg) / p_.total_mass();
  }
  // CoM velocity: d(com)/dq qd, with the Jacobian written out from the rolled-frame form.
  Vec com_velocity(const Vec& q, const Vec& qd, int sigma) const;
  // Jacobian of a point (0 stance_leg, 1 hip, 2 pelvis, 3 swing_hip, 4 swing_leg, 5 toe).
  Mat point_jacobian(const Vec& q, int sigma, int which) const;
  Mat com_jacobian(const Vec& q, int sigma) const;

  // Angular momentum of the three point masses about a point of the ground frame.
  Vec angular_momentum(const Vec& q, const Vec& qd, int sigma, const Vec& about) const;

  // Swing-toe height above the ground plane and its position along the walking direction.
  template <class T>
  T toe_height(const Vec3T<T>& q, int sigma) const {
    return points(q, sigma).toe[2];
  }
  template <class T>
  T toe_forward(const Vec3T<T>& q, int sigma) const {
    return points(q, sigma).toe[0];
  }
  double hip_height(const Vec& q) const { return std::cos(q[0]) * p_.l1 * std::cos(q[1]); }

  // Pitch-plane ("sagittal") quantities of the equivalent planar walker: the model with q1 = 0.
  // The paper's decoupling makes the pitch motion obey exactly these dynamics (Section III-A).
  // E_p = qd_p^T M_pp qd_p / 2 + V(q2, q3; q1 = 0); with tau_dcp and tau_g applied, dE_p/dt equals
  // the power of the remaining pitch torques (Eq. 14), which the roll torque does not enter.
  double pitch_energy(const Vec& q, const Vec& qd, int sigma) const;

 private:
  Biped3dParams p_;
  double slope_ = 0.0, cos_slope_ = 1.0, sin_slope_ = 0.0;
};

}  // namespace stridemap
