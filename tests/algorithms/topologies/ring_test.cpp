#include "algorithms/topologies/ring.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "algorithms/topologies/bidirectional_ring.hpp"

namespace evo::algorithms {
namespace {

using ::testing::ElementsAre;

TEST(RingTopology, EachDemeSendsToTheNext) {
  RingTopology ring(4);
  Rng rng(1);
  EXPECT_THAT(ring.targets(0, rng), ElementsAre(1u));
  EXPECT_THAT(ring.targets(2, rng), ElementsAre(3u));
  EXPECT_THAT(ring.targets(3, rng), ElementsAre(0u));
}

TEST(RingTopology, ASingleDemeSendsNowhere) {
  RingTopology ring(1);
  Rng rng(1);
  EXPECT_TRUE(ring.targets(0, rng).empty());
}

TEST(BidirectionalRingTopology, EachDemeSendsToBothNeighbours) {
  BidirectionalRingTopology ring(5);
  Rng rng(1);
  EXPECT_THAT(ring.targets(0, rng), ElementsAre(4u, 1u));
  EXPECT_THAT(ring.targets(4, rng), ElementsAre(3u, 0u));
}

TEST(BidirectionalRingTopology, TwoDemesHaveOneNeighbourEach) {
  BidirectionalRingTopology ring(2);
  Rng rng(1);
  EXPECT_THAT(ring.targets(0, rng), ElementsAre(1u));
  EXPECT_THAT(ring.targets(1, rng), ElementsAre(0u));
}

}  // namespace
}  // namespace evo::algorithms
