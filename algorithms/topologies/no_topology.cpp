#include "algorithms/topologies/no_topology.hpp"

#include "algorithms/contracts.hpp"

namespace evo::algorithms {

std::vector<std::uint32_t> NoTopology::targets(std::uint32_t from, Rng& /*rng*/) const {
  EVO_DEMAND(from < deme_count());
  return {};
}

}  // namespace evo::algorithms
