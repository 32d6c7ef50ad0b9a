#include "algorithms/topologies/ring.hpp"

#include "algorithms/contracts.hpp"

namespace evo::algorithms {

std::vector<std::uint32_t> RingTopology::targets(std::uint32_t from, Rng& /*rng*/) const {
  EVO_DEMAND(from < deme_count());
  if (deme_count() < 2) return {};
  return {(from + 1) % deme_count()};
}

}  // namespace evo::algorithms
