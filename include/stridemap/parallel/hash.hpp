// The one stable hash of the project: FNV-1a, 64 bit, for every fingerprint (what a resumable command
// computes) and every journal checksum. Unlike std::hash its value is fixed by its definition, so a
// journal or checkpoint written by one build (or standard library) is read back by another.
#pragma once

#include <cstdint>
#include <string>

namespace stridemap {

std::uint64_t fnv1a64(const std::string& s);

// 16 lower-case hex digits, zero-padded.
std::string hex64(std::uint64_t v);

// hex64(fnv1a64(s)).
std::string fnv1a64_hex(const std::string& s);

}  // namespace stridemap
