// rimless_wheel: its keys (model/rimless_wheel.hpp); everything else is derived.
#include "stridemap/model/rimless_wheel.hpp"

namespace stridemap {

KeyGroup RimlessWheelDescription::parameters() {
  return {
      integer_key("model.spokes", 8, 3, 360, "rimless_wheel: number of spokes N (2 pi / N between neighbours)"),
      number_key("model.spoke_length", "m", 1.0, 1e-3, 100, "rimless_wheel: spoke length l"),
      number_key("model.wheel_mass", "kg", 1.0, 1e-6, 1e4, "rimless_wheel: point mass at the hub"),
      number_key("model.g", "m/s^2", 9.81, 1e-6, 1e3, "gravitational acceleration"),
  };
}

RimlessWheelDescription::RimlessWheelDescription(const Config& c) {
  spokes = static_cast<int>(c.integer("model.spokes"));
  l = c.number("model.spoke_length");
  mass = c.number("model.wheel_mass");
  g = c.number("model.g");
}

}  // namespace stridemap
