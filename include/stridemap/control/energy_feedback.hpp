// Energy feedback control tau_ef3, Eqs. (10)-(18) (Asano et al., virtual passive dynamic walking).
// E is the pitch-plane mechanical energy of the decoupled walker (Biped3d::pitch_energy) and r_Cx the
// CoM position along the walking direction relative to the stance foot. The torque ratio tau2 = mu tau3
// (Eq. 16) gives Eq. (17):
//     tau_ef = [mu, 1]^T (m_t g rdot_Cx tan(phi) - zeta (E - E_d(r_Cx))) / (mu qd2 + qd3).
// The denominator passes through zero; only near a crossing do we regularise it:
//     num / den  ->  num den / (den^2 + eps^2 w),  w = (1 - den^2 / (3 eps)^2)^3 for |den| < 3 eps, else 0,
// which is exactly Eq. (17) for |den| >= 3 eps (a global Tikhonov term would move a gait whose
// denominator never comes near zero by O((eps/den)^2)), C^2 in den (w, w', w'' vanish at 3 eps, so
// the AD Jacobians stay smooth), and bounded by 0.6 |num| / eps at a crossing. The simulator counts
// the crossings (events).
#pragma once

#include "stridemap/model/biped3d.hpp"

namespace stridemap {

struct EnergyFeedbackParams {
  double zeta = 10.0;          // feedback gain zeta of Eq. (13) [1/s]
  double mu = -1.0;            // torque ratio mu of Eq. (16) [-]
  double E0 = 0.0;             // desired energy at r_Cx = 0, Eq. (12) [J]
  double eps = 0.01;           // regularisation of the denominator, acting for |den| < 3 eps [rad/s]
  // phi in Eqs. (10)-(17) [rad], kept with its tangent, which the field uses on every call
  void set_virtual_slope(double phi) {
    phi_ = phi;
    tan_phi_ = std::tan(phi);
  }
  double virtual_slope() const { return phi_; }
  double tan_virtual_slope() const { return tan_phi_; }

 private:
  double phi_ = 0.02, tan_phi_ = std::tan(0.02);
};

template <class T> struct PitchPlaneState {
  T energy;  // E_p
  T rcx;     // CoM x from the stance foot
  T rcx_dot;
};

template <class T>
PitchPlaneState<T> pitch_plane_state(const Biped3d& model, const Vec3T<T>& q, const Vec3T<T>& qd) {
  using std::cos;
  using std::sin;
  const Biped3dParams& p = model.params();
  const double mt = p.total_mass(), be = model.beta(), ga = model.gamma();
  const T S2 = sin(q[1]), C2 = cos(q[1]), S23 = sin(q[1] + q[2]), C23 = cos(q[1] + q[2]);
  const double cp = model.cos_slope(), sp = model.sin_slope();
  // planar kinetic energy: the pitch block of M does not depend on q1 or on the side
  const Mat3T<T> M = model.mass_matrix(q, 1);
  const T K = 0.5 * (M(1, 1) * qd[1] * qd[1] + 2.0 * M(1, 2) * qd[1] * qd[2] + M(2, 2) * qd[2] * qd[2]);
  const T sx = be * S2 - ga * S23, sz = be * C2 - ga * C23;  // sum m x, sum m z at q1 = 0
  PitchPlaneState<T> s;
  s.energy = K + p.g * (cp * sz - sp * sx);
  s.rcx = sx / mt;
  s.rcx_dot = (sz * qd[1] - ga * C23 * qd[2]) / mt;
  return s;
}

// 1/den regularised near den = 0 as described above (exactly 1/den for |den| >= 3 eps).
template <class T> T regularised_reciprocal(const T& den, double eps) {
  const double c2 = 9.0 * eps * eps;  // (3 eps)^2
  const T d2 = den * den;
  if (!(d2 < c2)) return T(1.0) / den;
  const T s = T(1.0) - d2 / c2;
  return den / (d2 + eps * eps * s * s * s);
}

// Returns tau_ef3 = [0, tau_ef]; `denominator` receives mu qd2 + qd3.
template <class T>
Vec3T<T> energy_feedback_torque(const Biped3d& model, const EnergyFeedbackParams& ef, const Vec3T<T>& q,
                                const Vec3T<T>& qd, T* denominator = nullptr) {
  const PitchPlaneState<T> s = pitch_plane_state(model, q, qd);
  const double mt = model.params().total_mass(), g = model.params().g;
  const double tanphi = ef.tan_virtual_slope();
  const T Ed = mt * g * s.rcx * tanphi + ef.E0;                           // Eq. (12)
  const T num = mt * g * s.rcx_dot * tanphi - ef.zeta * (s.energy - Ed);  // Eq. (15)
  const T den = ef.mu * qd[1] + qd[2];
  if (denominator) *denominator = den;
  const T quotient = num * regularised_reciprocal(den, ef.eps);          // Eq. (17), regularised
  return Vec3T<T>(T(0.0), ef.mu * quotient, quotient);                    // Eq. (18)
}

}  // namespace stridemap
