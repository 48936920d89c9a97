// The compass gait's and the simplest walker's hybrid simulators, compiled once (scenario/models.hpp
// declares them extern).
#include "stridemap/scenario/models.hpp"

namespace stridemap {
template class HybridSimulator<CompassGaitSystem>;
template class HybridSimulator<SimplestWalkerSystem>;
}  // namespace stridemap
