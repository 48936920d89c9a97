// FNV-1a 64 (Fowler, Noll, Vo) and its hex form.
#include "stridemap/parallel/hash.hpp"

#include <cstdio>

namespace stridemap {

std::uint64_t fnv1a64(const std::string& s) {
  std::uint64_t h = 0xcbf29ce484222325ULL;  // offset basis
  for (unsigned char c : s) {
    h ^= c;
    h *= 0x100000001b3ULL;  // FNV prime
  }
  return h;
}

std::string hex64(std::uint64_t v) {
  char b[17];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(v));
  return b;
}

std::string fnv1a64_hex(const std::string& s) { return hex64(fnv1a64(s)); }

}  // namespace stridemap
