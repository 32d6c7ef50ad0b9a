#pragma once
// FNV-1a, 64 bit: a hash of bytes (or of 64-bit words) that is the same in every process and
// every build, so it can name things across the network (DDS instance keys of worker names,
// result-cache keys, test domains). Header-only: the transport layer uses it without linking
// evo_algorithms.

#include <cstdint>
#include <string_view>

namespace evo::algorithms {

inline constexpr std::uint64_t kFnv1aOffsetBasis = 0xcbf29ce484222325ULL;
inline constexpr std::uint64_t kFnv1aPrime = 0x100000001b3ULL;

/// One FNV-1a round: folds `x` (a byte, or a whole 64-bit word) into the hash `h`.
constexpr std::uint64_t fnv1a_step(std::uint64_t h, std::uint64_t x) {
  return (h ^ x) * kFnv1aPrime;
}

/// FNV-1a over the bytes of `bytes`.
constexpr std::uint64_t fnv1a(std::string_view bytes) {
  std::uint64_t h = kFnv1aOffsetBasis;
  for (const char c : bytes) h = fnv1a_step(h, static_cast<unsigned char>(c));
  return h;
}

}  // namespace evo::algorithms
