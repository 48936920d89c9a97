// The hybrid simulators of the walkers described by their Lagrangian (the rimless wheel, the kneed
// walker), compiled once (scenario/models.hpp declares them extern).
#include "stridemap/scenario/models.hpp"

namespace stridemap {
template class HybridSimulator<DerivedSystem<RimlessWheelDescription>>;
template class HybridSimulator<DerivedSystem<KneedWalkerDescription>>;
}  // namespace stridemap
