// The integrator of every continuous mode from the config (integrator.*; keys declared in
// scenario/integrator_options.cpp).
#pragma once

#include "stridemap/config/keys.hpp"
#include "stridemap/hybrid/integrator.hpp"

namespace stridemap {

IntegratorOptions integrator_options_from_config(const Config& config);

KeyGroup integrator_keys();

}  // namespace stridemap
