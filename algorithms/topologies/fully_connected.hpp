#pragma once
// Fully connected: every deme sends to every other deme, in deme order.

#include <cstdint>
#include <string>
#include <vector>

#include "algorithms/topology.hpp"

namespace evo::algorithms {

/// Fully connected: every deme sends to every other deme, in deme order.
class FullyConnectedTopology final : public Topology {
 public:
  /// The registered name.
  static constexpr const char* kName = "fully_connected";

  explicit FullyConnectedTopology(std::uint32_t deme_count) : Topology(deme_count) {}
  std::string name() const override { return kName; }
  std::vector<std::uint32_t> targets(std::uint32_t from, Rng& rng) const override;
};

}  // namespace evo::algorithms
