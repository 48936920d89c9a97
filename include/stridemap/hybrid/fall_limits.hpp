// Fall criteria shared by the walking models (config section `falls`).
#pragma once

namespace stridemap {

struct FallLimits {
  double min_hip_height = 0.5;  // hip height below which the walker has fallen [m or leg lengths]
  double max_roll = 0.6;        // |q1| beyond which biped3d has fallen sideways [rad]
  double max_step_time = 3.0;   // no heel strike within this step time is a fall [s or sqrt(l/g)]
};

}  // namespace stridemap
