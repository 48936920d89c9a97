// The empirical roll law, Eqs. (28)-(29): tau_1 = k (E_{d-f}(r_Cx) - E_f) with the sixth-order
// polynomial E_{d-f} of Eq. (28) and the frontal energy E_f = m_t rdot_Cy^2 / 2. The paper prints
// E_f = m_t r_Cy^2 / 2, which is not an energy: "includes the frontal plane velocity only" says it is
// the lateral CoM velocity, which we use. The paper gives no side convention; `sign` (+1 or -1) is
// applied for right support and mirrored for left (torque sign sigma * sign), and the shipped config
// documents which sign and which gain walk (see data/controlled_empirical.yaml).
#pragma once

#include <array>

#include "stridemap/model/biped3d.hpp"

namespace stridemap {

struct EmpiricalRollParams {
  double k = 3000.0;  // gain k of Eq. (29) [N m / J]
  double sign = 1.0;  // torque sign for right support
  // E_{d-f}(r) = c0 + c1 r + ... + c6 r^6, Eq. (28), ascending powers [J]
  std::array<double, 7> coefficients{-0.0024, -0.5337, 46.79, 151.42, 657.95, -2087.1, -11926.0};
  double desired(double r) const {
    double v = 0.0;
    for (int i = 6; i >= 0; --i) v = v * r + coefficients[i];
    return v;
  }
};

template <class T>
T empirical_roll_torque(const Biped3d& model, const EmpiricalRollParams& e, int sigma, const Vec3T<T>& q,
                        const Vec3T<T>& qd) {
  // r_Cx and rdot_Cy in the ground frame, relative to the stance foot.
  const Biped3dParams& p = model.params();
  const double mt = p.total_mass();
  using std::cos;
  using std::sin;
  const T S1 = sin(q[0]), C1 = cos(q[0]), S2 = sin(q[1]), C2 = cos(q[1]);
  const T S23 = sin(q[1] + q[2]), C23 = cos(q[1] + q[2]);
  const double be = model.beta(), ga = model.gamma(), al = model.alpha();
  const T rcx = (be * S2 - ga * S23) / mt;
  // world y of the CoM: (C1 * sigma alpha + S1 (beta C2 - gamma C23)) / mt
  const T sz = be * C2 - ga * C23;
  const T ydot = (-S1 * (double(sigma) * al) + C1 * sz) * qd[0] + S1 * ((-be * S2 + ga * S23) * qd[1] + ga * S23 * qd[2]);
  const T rcy_dot = ydot / mt;
  const T Ef = 0.5 * mt * rcy_dot * rcy_dot;
  // Horner on the Jet-valued r_Cx
  T Ed = T(e.coefficients[6]);
  for (int i = 5; i >= 0; --i) Ed = Ed * rcx + e.coefficients[i];
  return (sigma * e.sign * e.k) * (Ed - Ef);
}

}  // namespace stridemap
