#include "algorithms/topology.hpp"

#include <utility>

#include "algorithms/contracts.hpp"
#include "algorithms/topologies/bidirectional_ring.hpp"
#include "algorithms/topologies/fully_connected.hpp"
#include "algorithms/topologies/no_topology.hpp"
#include "algorithms/topologies/random_k.hpp"
#include "algorithms/topologies/ring.hpp"
#include "algorithms/topologies/torus.hpp"

namespace evo::algorithms {

void TopologyRegistry::add(const std::string& name, TopologyFactory factory) {
  EVO_DEMAND(!contains(name));
  factories_.emplace(name, std::move(factory));
}

std::unique_ptr<const Topology> TopologyRegistry::make(const std::string& name,
                                                       const proto::MigrationSpec& spec,
                                                       std::uint32_t deme_count) const {
  const auto found = factories_.find(name);
  if (found == factories_.end()) {
    throw InvalidInput("migration.topology: unknown topology \"" + name + "\"");
  }
  return found->second(spec, deme_count);
}

const TopologyRegistry& TopologyRegistry::builtin() {
  static const TopologyRegistry registry = [] {
    TopologyRegistry built;
    built.add(RingTopology::kName, [](const proto::MigrationSpec&, std::uint32_t count) {
      return std::make_unique<const RingTopology>(count);
    });
    built.add(BidirectionalRingTopology::kName,
              [](const proto::MigrationSpec&, std::uint32_t count) {
                return std::make_unique<const BidirectionalRingTopology>(count);
              });
    built.add(TorusTopology::kName, [](const proto::MigrationSpec& spec, std::uint32_t count) {
      if (spec.has_torus_rows() && spec.torus_rows() == 0) {
        throw InvalidInput("migration.torus_rows: 0: at least 1 (unset: the rows closest to a square)");
      }
      return std::make_unique<const TorusTopology>(count, spec.torus_rows());
    });
    built.add(RandomKTopology::kName, [](const proto::MigrationSpec& spec, std::uint32_t count) {
      if (spec.has_random_k() && spec.random_k() == 0) {
        throw InvalidInput("migration.random_k: 0: at least 1 (unset: 1)");
      }
      return std::make_unique<const RandomKTopology>(count, spec.random_k());
    });
    built.add(FullyConnectedTopology::kName, [](const proto::MigrationSpec&, std::uint32_t count) {
      return std::make_unique<const FullyConnectedTopology>(count);
    });
    built.add(NoTopology::kName, [](const proto::MigrationSpec&, std::uint32_t count) {
      return std::make_unique<const NoTopology>(count);
    });
    return built;
  }();
  return registry;
}

std::string topology_name(proto::Topology topology) {
  switch (topology) {
    case proto::RING: return RingTopology::kName;
    case proto::BIDIRECTIONAL_RING: return BidirectionalRingTopology::kName;
    case proto::TORUS: return TorusTopology::kName;
    case proto::RANDOM_K: return RandomKTopology::kName;
    case proto::FULLY_CONNECTED: return FullyConnectedTopology::kName;
    case proto::NO_TOPOLOGY: return NoTopology::kName;
    default: break;
  }
  throw InvalidInput("migration.topology: unknown value " +
                     std::to_string(static_cast<int>(topology)));
}

std::unique_ptr<const Topology> make_topology(const proto::MigrationSpec& spec,
                                              std::uint32_t deme_count) {
  return TopologyRegistry::builtin().make(topology_name(spec.topology()), spec, deme_count);
}

}  // namespace evo::algorithms
