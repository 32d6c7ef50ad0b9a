#include "algorithms/topologies/fully_connected.hpp"

#include "algorithms/contracts.hpp"

namespace evo::algorithms {

std::vector<std::uint32_t> FullyConnectedTopology::targets(std::uint32_t from,
                                                           Rng& /*rng*/) const {
  EVO_DEMAND(from < deme_count());
  std::vector<std::uint32_t> out;
  out.reserve(deme_count());
  for (std::uint32_t deme = 0; deme < deme_count(); ++deme) {
    if (deme != from) out.push_back(deme);
  }
  return out;
}

}  // namespace evo::algorithms
