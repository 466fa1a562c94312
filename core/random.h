#pragma once
// Seeds: every random choice in evtrack takes a seed from the options and
// derives independent streams from it with MixSeed, so the same seed gives
// the same output bit for bit.
#include <cstdint>

namespace evtrack {

// Deterministic 64-bit mixing of a seed and a stream index (splitmix64
// finaliser of seed + golden-ratio * (stream + 1)).
inline uint64_t MixSeed(uint64_t seed, uint64_t stream) {
  uint64_t z = seed + 0x9E3779B97F4A7C15ULL * (stream + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

}  // namespace evtrack
