// Per-item seeds from splitmix64 (see the header).
#include "stridemap/parallel/seeds.hpp"

namespace stridemap {

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

std::uint64_t stream_seed(std::uint64_t seed, std::uint64_t item, std::uint64_t stream) {
  return splitmix64(splitmix64(splitmix64(seed) ^ item) ^ (stream * 0xd1b54a32d192ed03ULL));
}

}  // namespace stridemap
