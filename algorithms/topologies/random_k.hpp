#pragma once
// Random-k: at every migration a deme sends to k distinct demes other than itself, drawn
// uniformly from the Rng passed to targets() (the island model's), in draw order.

#include <cstdint>
#include <string>
#include <vector>

#include "algorithms/topology.hpp"

namespace evo::algorithms {

/// k random distinct targets per migration; see the file comment.
class RandomKTopology final : public Topology {
 public:
  /// The registered name.
  static constexpr const char* kName = "random_k";

  /// `k` = 0 means 1 (capped at deme_count - 1).
  /// @throws InvalidInput ("migration.random_k: ...") if k > deme_count - 1.
  RandomKTopology(std::uint32_t deme_count, std::uint32_t k);
  std::string name() const override { return kName; }
  std::vector<std::uint32_t> targets(std::uint32_t from, Rng& rng) const override;

  std::uint32_t k() const { return k_; }

 private:
  std::uint32_t k_{1};
};

}  // namespace evo::algorithms
