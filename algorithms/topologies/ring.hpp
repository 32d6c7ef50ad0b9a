#pragma once
// Ring: deme i sends to deme i+1 (mod count).

#include <cstdint>
#include <string>
#include <vector>

#include "algorithms/topology.hpp"

namespace evo::algorithms {

/// Ring: deme i sends to deme i+1 (mod count).
class RingTopology final : public Topology {
 public:
  /// The registered name.
  static constexpr const char* kName = "ring";

  explicit RingTopology(std::uint32_t deme_count) : Topology(deme_count) {}
  std::string name() const override { return kName; }
  std::vector<std::uint32_t> targets(std::uint32_t from, Rng& rng) const override;
};

}  // namespace evo::algorithms
