// Deterministic per-item seeds: the seed of random stream `stream` of work item `item` is a hash
// (splitmix64) of (run seed, item, stream), so an item's random numbers depend on its index alone,
// never on which thread or process computed it or in which order.
#pragma once

#include <cstdint>

namespace stridemap {

// splitmix64 (Steele, Lea, Flood 2014): the finaliser used as the seed hash.
std::uint64_t splitmix64(std::uint64_t x);

std::uint64_t stream_seed(std::uint64_t seed, std::uint64_t item, std::uint64_t stream);

}  // namespace stridemap
