#include "algorithms/topologies/torus.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "algorithms/contracts.hpp"

namespace evo::algorithms {
namespace {

using ::testing::ElementsAre;
using ::testing::StartsWith;

TEST(TorusTopology, EachDemeHasFourWrappedNeighbours) {
  TorusTopology torus(12, 3);  // 3 rows x 4 columns
  Rng rng(1);
  EXPECT_THAT(torus.targets(0, rng), ElementsAre(8u, 4u, 3u, 1u));  // up, down, left, right
  EXPECT_THAT(torus.targets(5, rng), ElementsAre(1u, 9u, 4u, 6u));
  EXPECT_THAT(torus.targets(11, rng), ElementsAre(7u, 3u, 10u, 8u));
}

TEST(TorusTopology, ZeroRowsPicksTheMostSquareGrid) {
  EXPECT_EQ(TorusTopology(12, 0).rows(), 3u);
  EXPECT_EQ(TorusTopology(16, 0).rows(), 4u);
  EXPECT_EQ(TorusTopology(7, 0).rows(), 1u);
  EXPECT_EQ(TorusTopology(7, 0).cols(), 7u);
}

TEST(TorusTopology, ShortSidesGiveNoRepeatsOrSelf) {
  TorusTopology line(3, 1);
  Rng rng(1);
  EXPECT_THAT(line.targets(0, rng), ElementsAre(2u, 1u));
  TorusTopology square(4, 2);
  EXPECT_THAT(square.targets(0, rng), ElementsAre(2u, 1u));
}

TEST(TorusTopology, RowsThatDoNotDivideAreRejected) {
  try {
    TorusTopology(12, 5);
    FAIL() << "expected InvalidInput";
  } catch (const InvalidInput& error) {
    EXPECT_THAT(error.what(), StartsWith("migration.torus_rows: 5 does not divide"));
  }
}

}  // namespace
}  // namespace evo::algorithms
