// The paper's 3D biped's hybrid simulator, compiled once (scenario/models.hpp declares it extern).
#include "stridemap/scenario/models.hpp"

namespace stridemap {
template class HybridSimulator<Biped3dSystem>;
}  // namespace stridemap
