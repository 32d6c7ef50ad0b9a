#include "algorithms/topology.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "algorithms/contracts.hpp"
#include "algorithms/topologies/fully_connected.hpp"
#include "algorithms/topologies/no_topology.hpp"

namespace evo::algorithms {
namespace {

using ::testing::ElementsAre;
using ::testing::StartsWith;

proto::MigrationSpec spec_for(proto::Topology topology) {
  proto::MigrationSpec spec;
  spec.set_topology(topology);
  return spec;
}

TEST(TopologyRegistry, BuildsEveryProtoTopologyByName) {
  const std::pair<proto::Topology, const char*> expected[] = {
      {proto::RING, "ring"},         {proto::BIDIRECTIONAL_RING, "bidirectional_ring"},
      {proto::TORUS, "torus"},       {proto::RANDOM_K, "random_k"},
      {proto::FULLY_CONNECTED, "fully_connected"}, {proto::NO_TOPOLOGY, "none"}};
  for (const auto& [topology, name] : expected) {
    const auto built = make_topology(spec_for(topology), 4);
    EXPECT_EQ(built->name(), name);
    EXPECT_EQ(built->deme_count(), 4u);
    EXPECT_TRUE(TopologyRegistry::builtin().contains(name));
  }
}

TEST(TopologyRegistry, UnknownNameNamesTheField) {
  try {
    TopologyRegistry::builtin().make("star", {}, 4);
    FAIL() << "expected InvalidInput";
  } catch (const InvalidInput& error) {
    EXPECT_THAT(error.what(), StartsWith("migration.topology: "));
  }
}

TEST(FullyConnectedTopology, EachDemeSendsToAllOthers) {
  FullyConnectedTopology topology(4);
  Rng rng(1);
  EXPECT_THAT(topology.targets(2, rng), ElementsAre(0u, 1u, 3u));
}

TEST(NoTopology, NoDemeSends) {
  NoTopology topology(4);
  Rng rng(1);
  EXPECT_TRUE(topology.targets(0, rng).empty());
}

TEST(Topology, DeterministicTopologiesDoNotDrawFromTheRng) {
  Rng rng(9);
  const auto before = rng.state();
  for (const auto topology : {proto::RING, proto::BIDIRECTIONAL_RING, proto::TORUS,
                              proto::FULLY_CONNECTED, proto::NO_TOPOLOGY}) {
    make_topology(spec_for(topology), 6)->targets(3, rng);
  }
  EXPECT_EQ(rng.state(), before);
}

}  // namespace
}  // namespace evo::algorithms
