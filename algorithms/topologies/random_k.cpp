#include "algorithms/topologies/random_k.hpp"

#include <algorithm>

#include "algorithms/contracts.hpp"

namespace evo::algorithms {

RandomKTopology::RandomKTopology(std::uint32_t deme_count, std::uint32_t k)
    : Topology(deme_count) {
  EVO_DEMAND(deme_count > 0);
  const std::uint32_t others = deme_count - 1;
  if (k > others) {
    throw InvalidInput("migration.random_k: " + std::to_string(k) + " exceeds the " +
                       std::to_string(others) + " other demes");
  }
  k_ = k == 0 ? std::min<std::uint32_t>(1, others) : k;
}

std::vector<std::uint32_t> RandomKTopology::targets(std::uint32_t from, Rng& rng) const {
  EVO_DEMAND(from < deme_count());
  // Partial Fisher-Yates over the other demes: exactly k draws, no rejection.
  std::vector<std::uint32_t> others;
  others.reserve(deme_count());
  for (std::uint32_t deme = 0; deme < deme_count(); ++deme) {
    if (deme != from) others.push_back(deme);
  }
  for (std::uint32_t i = 0; i < k_; ++i) {
    const std::size_t j = i + static_cast<std::size_t>(rng.below(others.size() - i));
    std::swap(others[i], others[j]);
  }
  others.resize(k_);
  return others;
}

}  // namespace evo::algorithms
