#pragma once
// Rng: the one random number generator of evo's algorithms (xoshiro256**).
//
// Models: a deterministic, explicitly seeded stream. Same seed => same sequence on every
// build and platform (the distributions below are written out here rather than taken from
// <random>, whose distributions are implementation-defined). The whole state is four words,
// so snapshots to protobuf are exact.
// Thread-safety: none; each owner (engine, island model) holds its own Rng.

#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>

#include "algorithms/contracts.hpp"

namespace evo::algorithms {

/// A seeded xoshiro256** generator with the few distributions evo needs.
class Rng {
 public:
  // Values: copying an Rng forks the stream (both copies produce the same numbers).
  Rng() : Rng(0) {}
  /// Seeds the four state words from `seed` with splitmix64, as the xoshiro authors advise.
  explicit Rng(std::uint64_t seed) {
    std::uint64_t x = seed;
    for (auto& word : state_) word = splitmix64(x);
  }

  /// Restores a generator from its raw state (see state()).
  static Rng from_state(const std::array<std::uint64_t, 4>& state) {
    Rng rng;
    rng.state_ = state;
    EVO_DEMAND(state[0] | state[1] | state[2] | state[3]);  // all-zero state is absorbing
    return rng;
  }
  const std::array<std::uint64_t, 4>& state() const { return state_; }

  /// The next 64 random bits.
  std::uint64_t next_u64() {
    const std::uint64_t result = rotl(state_[1] * 5, 7) * 9;
    const std::uint64_t t = state_[1] << 17;
    state_[2] ^= state_[0];
    state_[3] ^= state_[1];
    state_[1] ^= state_[2];
    state_[0] ^= state_[3];
    state_[2] ^= t;
    state_[3] = rotl(state_[3], 45);
    return result;
  }

  /// Uniform in [0, 1) with 53 random bits.
  double uniform01() { return static_cast<double>(next_u64() >> 11) * 0x1.0p-53; }

  /// Uniform in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform01(); }

  /// Uniform integer in [0, n), unbiased (Lemire's method). @pre n > 0.
  std::uint64_t below(std::uint64_t n) {
    EVO_DEMAND(n > 0);
    Wide m = static_cast<Wide>(next_u64()) * n;
    auto low = static_cast<std::uint64_t>(m);
    if (low < n) {
      const std::uint64_t threshold = (0 - n) % n;
      while (low < threshold) {
        m = static_cast<Wide>(next_u64()) * n;
        low = static_cast<std::uint64_t>(m);
      }
    }
    return static_cast<std::uint64_t>(m >> 64);
  }

  /// Uniform integer in [lo, hi] (both inclusive). @pre lo <= hi.
  std::int64_t uniform_int(std::int64_t lo, std::int64_t hi) {
    EVO_DEMAND(lo <= hi);
    const auto span = static_cast<std::uint64_t>(hi - lo) + 1;
    return span == 0 ? static_cast<std::int64_t>(next_u64())  // the full 64-bit range
                     : lo + static_cast<std::int64_t>(below(span));
  }

  /// True with probability p.
  bool bernoulli(double p) { return uniform01() < p; }

  /// Standard normal by Box-Muller (no cached second value, so the state stays four words).
  double normal() {
    double u1 = uniform01();
    while (u1 <= 0.0) u1 = uniform01();
    const double u2 = uniform01();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
  }
  double normal(double mean, double sigma) { return mean + sigma * normal(); }

  /// A new independent seed drawn from this stream (for child generators).
  std::uint64_t split() { return next_u64() ^ 0x9E3779B97F4A7C15ull; }

 private:
  // __extension__ keeps -Wpedantic quiet about the GCC/Clang 128-bit integer Lemire needs.
  __extension__ using Wide = unsigned __int128;

  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  static std::uint64_t splitmix64(std::uint64_t& x) {
    std::uint64_t z = (x += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }

  std::array<std::uint64_t, 4> state_{};
};

}  // namespace evo::algorithms
