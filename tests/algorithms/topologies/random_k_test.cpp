#include "algorithms/topologies/random_k.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <set>

#include "algorithms/contracts.hpp"

namespace evo::algorithms {
namespace {

using ::testing::StartsWith;

TEST(RandomKTopology, DrawsKDistinctTargetsOtherThanSelf) {
  RandomKTopology topology(6, 3);
  Rng rng(1);
  std::set<std::uint32_t> seen;
  for (int round = 0; round < 100; ++round) {
    const auto targets = topology.targets(2, rng);
    ASSERT_EQ(targets.size(), 3u);
    const std::set<std::uint32_t> distinct(targets.begin(), targets.end());
    ASSERT_EQ(distinct.size(), 3u);
    ASSERT_EQ(distinct.count(2), 0u);
    seen.insert(targets.begin(), targets.end());
  }
  EXPECT_EQ(seen, (std::set<std::uint32_t>{0, 1, 3, 4, 5}));
}

TEST(RandomKTopology, SameRngStateGivesTheSameTargets) {
  RandomKTopology topology(8, 2);
  Rng a(5);
  for (int i = 0; i < 7; ++i) topology.targets(0, a);
  Rng b = Rng::from_state(a.state());  // as a restored island model would
  for (int i = 0; i < 20; ++i) ASSERT_EQ(topology.targets(3, a), topology.targets(3, b));
}

TEST(RandomKTopology, ZeroMeansOne) {
  EXPECT_EQ(RandomKTopology(4, 0).k(), 1u);
  EXPECT_EQ(RandomKTopology(1, 0).k(), 0u);
}

TEST(RandomKTopology, TooManyTargetsAreRejected) {
  try {
    RandomKTopology(4, 4);
    FAIL() << "expected InvalidInput";
  } catch (const InvalidInput& error) {
    EXPECT_THAT(error.what(), StartsWith("migration.random_k: 4 exceeds the 3 other demes"));
  }
}

}  // namespace
}  // namespace evo::algorithms
