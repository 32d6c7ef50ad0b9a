#include "algorithms/migration.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <vector>

namespace evo::algorithms {
namespace {

const std::vector<double> kFitness = {5.0, 1.0, 9.0, 3.0, 7.0, 2.0};

TEST(SelectEmigrants, BestTakesTheFittestInOrder) {
  Rng rng(1);
  const auto chosen = select_emigrants(kFitness, 3, {proto::SELECT_BEST, 2}, rng);
  EXPECT_EQ(chosen, (std::vector<std::size_t>{2, 4, 0}));
}

TEST(SelectEmigrants, CountIsCappedAtThePopulation) {
  Rng rng(1);
  EXPECT_EQ(select_emigrants(kFitness, 10, {proto::SELECT_BEST, 2}, rng).size(), 6u);
  EXPECT_TRUE(select_emigrants({}, 3, {proto::SELECT_RANDOM, 2}, rng).empty());
}

TEST(SelectEmigrants, RandomGivesDistinctMembers) {
  Rng rng(2);
  std::set<std::size_t> seen;
  for (int round = 0; round < 50; ++round) {
    const auto chosen = select_emigrants(kFitness, 4, {proto::SELECT_RANDOM, 2}, rng);
    ASSERT_EQ(std::set<std::size_t>(chosen.begin(), chosen.end()).size(), 4u);
    seen.insert(chosen.begin(), chosen.end());
  }
  EXPECT_EQ(seen.size(), 6u);  // everyone can leave
}

TEST(SelectEmigrants, TournamentOfEveryoneTakesTheBest) {
  Rng rng(3);
  const auto chosen = select_emigrants(kFitness, 2, {proto::SELECT_TOURNAMENT, 6}, rng);
  EXPECT_EQ(chosen, (std::vector<std::size_t>{2, 4}));
}

TEST(SelectEmigrants, TournamentNeverPicksTheWorstOfTwo) {
  Rng rng(4);
  for (int round = 0; round < 100; ++round) {
    const auto chosen = select_emigrants(kFitness, 1, {proto::SELECT_TOURNAMENT, 2}, rng);
    ASSERT_NE(chosen.front(), 1u);  // fitness 1.0 loses every binary tournament
  }
}

TEST(SelectReplaced, WorstTakesTheLeastFit) {
  Rng rng(5);
  EXPECT_EQ(select_replaced(kFitness, 2, {proto::REPLACE_WORST, 2}, rng),
            (std::vector<std::size_t>{1, 5}));
}

TEST(SelectReplaced, TournamentLoserOfEveryoneIsTheWorst) {
  Rng rng(6);
  EXPECT_EQ(select_replaced(kFitness, 2, {proto::REPLACE_TOURNAMENT_LOSER, 6}, rng),
            (std::vector<std::size_t>{1, 5}));
}

TEST(SelectReplaced, RandomGivesDistinctMembers) {
  Rng rng(7);
  const auto chosen = select_replaced(kFitness, 6, {proto::REPLACE_RANDOM, 2}, rng);
  EXPECT_EQ(std::set<std::size_t>(chosen.begin(), chosen.end()).size(), 6u);
}

TEST(SelectReplaced, SameRngStateGivesTheSameChoice) {
  Rng a(8);
  Rng b(8);
  EXPECT_EQ(select_replaced(kFitness, 3, {proto::REPLACE_RANDOM, 2}, a),
            select_replaced(kFitness, 3, {proto::REPLACE_RANDOM, 2}, b));
}

}  // namespace
}  // namespace evo::algorithms
