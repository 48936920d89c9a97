// Energy feedback control tau_ef3, Eqs. (10)-(18) (Asano et al., virtual passive dynamic walking).
// E is the pitch-plane mechanical energy of the decoupled walker (Biped3d::pitch_energy) and r_Cx the
// CoM position along the walking direction relative to the stance foot. The torque ratio tau2 = mu tau3
// (Eq. 16) gives Eq. (17):
//     tau_ef = [mu, 1]^T (m_t g rdot_Cx tan(phi) - zeta (E - E_d(r_Cx))) / (mu qd2 + qd3).
// The denominator passes through zero; we use the Tikhonov-regularised quotient
//     num / den  ->  num den / (den^2 + eps^2),
// which equals Eq. (17) to relative accuracy (eps/den)^2 away from zero and stays bounded (by
// |num| / (2 eps)) at a crossing. The simulator counts the crossings (events).
#pragma once

#include "stridemap/model/biped3d.hpp"

namespace stridemap {

struct EnergyFeedbackParams {
  double zeta = 10.0;          // feedback gain zeta of Eq. (13) [1/s]
  double mu = -1.0;            // torque ratio mu of Eq. (16) [-]
  double virtual_slope = 0.02; // phi in Eqs. (10)-(17) [rad]
  double E0 = 0.0;             // desired energy at r_Cx = 0, Eq. (12) [J]
  double eps = 0.01;           // regularisation of the denominator [rad/s]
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
  const double cp = std::cos(model.slope()), sp = std::sin(model.slope());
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

// Returns tau_ef3 = [0, tau_ef]; `denominator` receives mu qd2 + qd3.
template <class T>
Vec3T<T> energy_feedback_torque(const Biped3d& model, const EnergyFeedbackParams& ef, const Vec3T<T>& q,
                                const Vec3T<T>& qd, T* denominator = nullptr) {
  const PitchPlaneState<T> s = pitch_plane_state(model, q, qd);
  const double mt = model.params().total_mass(), g = model.params().g;
  const double tanphi = std::tan(ef.virtual_slope);
  const T Ed = mt * g * s.rcx * tanphi + ef.E0;                           // Eq. (12)
  const T num = mt * g * s.rcx_dot * tanphi - ef.zeta * (s.energy - Ed);  // Eq. (15)
  const T den = ef.mu * qd[1] + qd[2];
  if (denominator) *denominator = den;
  const T quotient = num * den / (den * den + ef.eps * ef.eps);           // Eq. (17), regularised
  return Vec3T<T>(T(0.0), ef.mu * quotient, quotient);                    // Eq. (18)
}

}  // namespace stridemap
