// Reconstruction of the gravity environment tau_g, Eq. (9): the pitch rows of g(q) - g(q)|_{q1=0}.
// On level ground this is exactly Eq. (9) (with the corrected constants of Eq. 8); on a slope the same
// definition removes every roll dependence of the pitch gravity torques.
#pragma once

#include "stridemap/model/biped3d.hpp"

namespace stridemap {

template <class T>
Vec3T<T> gravity_reconstruction_torque(const Biped3d& model, const Vec3T<T>& q, int sigma) {
  const Vec3T<T> g = model.gravity(q, sigma);
  const Vec3T<T> g0 = model.gravity(Vec3T<T>(T(0.0), q[1], q[2]), sigma);
  return Vec3T<T>(T(0.0), g[1] - g0[1], g[2] - g0[2]);
}

}  // namespace stridemap
