// biped3d's controller from the config: which of the paper's terms act (control.terms) and their
// parameters (keys declared in scenario/control_options.cpp).
#pragma once

#include <string>

#include "stridemap/config/keys.hpp"
#include "stridemap/hybrid/biped3d_system.hpp"

namespace stridemap {

Biped3dControl build_biped3d_control(const Config& config);
// "decoupling + gravity + ..." in the paper's order, or "passive".
std::string control_description(const Biped3dControl& control);

KeyGroup control_keys();

}  // namespace stridemap
