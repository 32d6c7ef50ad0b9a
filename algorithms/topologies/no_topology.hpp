#pragma once
// No topology: isolated demes that never send.

#include <cstdint>
#include <string>
#include <vector>

#include "algorithms/topology.hpp"

namespace evo::algorithms {

/// No topology: isolated demes that never send.
class NoTopology final : public Topology {
 public:
  /// The registered name.
  static constexpr const char* kName = "none";

  explicit NoTopology(std::uint32_t deme_count) : Topology(deme_count) {}
  std::string name() const override { return kName; }
  std::vector<std::uint32_t> targets(std::uint32_t from, Rng& rng) const override;
};

}  // namespace evo::algorithms
