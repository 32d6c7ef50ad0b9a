#pragma once
// Bidirectional ring: deme i sends to i-1 and i+1 (mod count), each once.

#include <cstdint>
#include <string>
#include <vector>

#include "algorithms/topology.hpp"

namespace evo::algorithms {

/// Bidirectional ring: deme i sends to i-1 and i+1 (mod count), each once.
class BidirectionalRingTopology final : public Topology {
 public:
  /// The registered name.
  static constexpr const char* kName = "bidirectional_ring";

  explicit BidirectionalRingTopology(std::uint32_t deme_count) : Topology(deme_count) {}
  std::string name() const override { return kName; }
  std::vector<std::uint32_t> targets(std::uint32_t from, Rng& rng) const override;
};

}  // namespace evo::algorithms
