#include "algorithms/topologies/bidirectional_ring.hpp"

#include "algorithms/contracts.hpp"

namespace evo::algorithms {

std::vector<std::uint32_t> BidirectionalRingTopology::targets(std::uint32_t from,
                                                              Rng& /*rng*/) const {
  EVO_DEMAND(from < deme_count());
  const std::uint32_t count = deme_count();
  if (count < 2) return {};
  const std::uint32_t previous = (from + count - 1) % count;
  const std::uint32_t next = (from + 1) % count;
  if (previous == next) return {next};  // two demes: one neighbour
  return {previous, next};
}

}  // namespace evo::algorithms
