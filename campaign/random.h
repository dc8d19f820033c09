// counter-based random numbers: every draw is a pure function of its
// coordinates (seed, run, stream, draw), so shards, resumes and reruns of a
// campaign see the same numbers whatever order the runs execute in.
#pragma once

#include <cstdint>
#include <string>

namespace cablesim::campaign {

// splitmix64 finaliser: a bijective 64-bit mix
inline uint64_t mix64(uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// FNV-1a of a text: names streams (parameter keys) and fingerprints files
inline uint64_t hash64(const std::string& s, uint64_t h = 0xcbf29ce484222325ULL) {
  for (unsigned char c : s) h = (h ^ c) * 0x100000001b3ULL;
  return h;
}

// 64 random bits at the given coordinates
inline uint64_t random_bits(uint64_t seed, uint64_t run, uint64_t stream, uint64_t draw) {
  return mix64(mix64(mix64(mix64(seed) ^ run) ^ stream) ^ draw);
}

// uniform in [0, 1) with 53 random bits
inline double unit_draw(uint64_t seed, uint64_t run, uint64_t stream, uint64_t draw) {
  return static_cast<double>(random_bits(seed, run, stream, draw) >> 11) * 0x1p-53;
}

}  // namespace cablesim::campaign
