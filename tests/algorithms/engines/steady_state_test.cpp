#include "tests/invalid_input.hpp"
#include "algorithms/engines/steady_state.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>

#include "algorithms/contracts.hpp"
#include "tests/algorithms/test_support.hpp"

namespace evo::algorithms {
namespace {

using ::testing::StartsWith;
using testing::copying_variation;
using testing::real_genome;
using testing::real_schema;
using testing::sphere;
using testing::steady_state_deme;

class SteadyStateEngineTest : public ::testing::Test {
 protected:
  std::shared_ptr<const Representation> copying_ =
      make_representation(real_schema(3, -10, 10), copying_variation());
  std::shared_ptr<const Representation> paper1_ =
      make_representation(real_schema(5, -5, 5), proto::VariationSpec{});

  // Asks and tells every initial member with fitness `fitness(position)`.
  static void evaluate_initial(Engine& engine, std::size_t size,
                               const std::function<double(std::size_t)>& fitness) {
    const auto requests = engine.ask(size);
    ASSERT_EQ(requests.size(), size);
    for (std::size_t i = 0; i < size; ++i) ASSERT_TRUE(engine.tell(requests[i].id, fitness(i)));
  }
};

using test_support::message_of;

TEST_F(SteadyStateEngineTest, AsksTheInitialPopulationFirst) {
  SteadyStateEngine engine(steady_state_deme(8, 1, 1), paper1_, 1);
  const auto requests = engine.ask(100);
  ASSERT_EQ(requests.size(), 8u);
  for (std::size_t i = 0; i < 8; ++i) EXPECT_EQ(requests[i].id, i + 1);
  EXPECT_TRUE(engine.ask(10).empty());  // no tournament before the population is evaluated
  EXPECT_EQ(engine.pending(), 8u);
  EXPECT_TRUE(engine.population().empty());
}

TEST_F(SteadyStateEngineTest, TellWithUnknownOrRepeatedIdIsRejected) {
  SteadyStateEngine engine(steady_state_deme(4, 1, 1), paper1_, 1);
  const auto requests = engine.ask(2);
  EXPECT_FALSE(engine.tell(3, 1.0));   // not handed out yet
  EXPECT_FALSE(engine.tell(99, 1.0));  // never
  EXPECT_TRUE(engine.tell(requests[0].id, 1.0));
  EXPECT_FALSE(engine.tell(requests[0].id, 2.0));  // a duplicate
  EXPECT_EQ(engine.evaluations(), 1u);
  EXPECT_EQ(engine.population().front()->fitness, 1.0);
}

TEST_F(SteadyStateEngineTest, ChildrenReplaceExactlyTheTwoWorseOfTheFour) {
  // With 4 members every tournament holds all of them: fitness 1, 2, 3, 4 by position.
  SteadyStateEngine engine(steady_state_deme(4, 0, 0), copying_, 2);
  evaluate_initial(engine, 4, [](std::size_t i) { return static_cast<double>(i + 1); });
  const std::vector<Individual> before = engine.members();
  const auto children = engine.ask(10);
  ASSERT_EQ(children.size(), 2u);
  // No crossover and no mutation: the children are copies of the two better (positions 3, 2).
  EXPECT_EQ(children[0].genome.SerializeAsString(), before[3].genome.SerializeAsString());
  EXPECT_EQ(children[1].genome.SerializeAsString(), before[2].genome.SerializeAsString());
  ASSERT_TRUE(engine.tell(children[0].id, 10.0));
  EXPECT_EQ(engine.members()[0].fitness, 1.0);  // nothing replaced until both are told
  ASSERT_TRUE(engine.tell(children[1].id, 11.0));
  std::vector<double> fitness;
  for (const Individual& member : engine.members()) fitness.push_back(member.fitness);
  std::sort(fitness.begin(), fitness.end());
  EXPECT_EQ(fitness, (std::vector<double>{3.0, 4.0, 10.0, 11.0}));
  EXPECT_EQ(engine.members()[2].fitness, 3.0);
  EXPECT_EQ(engine.members()[3].fitness, 4.0);
}

TEST_F(SteadyStateEngineTest, OnlyTheTwoWorseOfTheFourAreReplaced) {
  SteadyStateEngine engine(steady_state_deme(20, 1, 1), paper1_, 3);
  evaluate_initial(engine, 20, [](std::size_t i) { return static_cast<double>(i); });
  for (int round = 0; round < 50; ++round) {
    const std::vector<Individual> before = engine.members();
    const auto children = engine.ask(2);
    ASSERT_EQ(children.size(), 2u);
    // The snapshot names the tournament: 2 parents, then the 2 members to be replaced.
    const proto::TournamentState tournament = engine.snapshot().steady_state().tournaments(0);
    const std::set<std::uint32_t> four(tournament.members().begin(), tournament.members().end());
    ASSERT_EQ(four.size(), 4u);
    const double worst_parent = std::min(before[tournament.members(0)].fitness,
                                         before[tournament.members(1)].fitness);
    ASSERT_TRUE(engine.tell(children[0].id, 100.0 + round));
    ASSERT_TRUE(engine.tell(children[1].id, 100.5 + round));
    for (std::uint32_t i = 0; i < before.size(); ++i) {
      const bool replaced = i == tournament.members(2) || i == tournament.members(3);
      EXPECT_EQ(engine.members()[i].fitness != before[i].fitness, replaced) << i;
      if (replaced) {
        EXPECT_LE(before[i].fitness, worst_parent);
      }
    }
    EXPECT_EQ(engine.members()[tournament.members(2)].genome.SerializeAsString(),
              children[0].genome.SerializeAsString());
  }
}

TEST_F(SteadyStateEngineTest, TwoBinaryTournamentsReplaceThePairLosers) {
  bool second_worst_survived = false;
  bool third_replaced = false;
  for (std::uint64_t seed = 1; seed <= 30; ++seed) {
    proto::DemeSpec spec = steady_state_deme(4, 0, 0);
    spec.mutable_engine()->mutable_steady_state()->set_variant(
        proto::SteadyStateSpec::TWO_BINARY_TOURNAMENTS);
    SteadyStateEngine engine(spec, copying_, seed);
    evaluate_initial(engine, 4, [](std::size_t i) { return static_cast<double>(i + 1); });
    const auto children = engine.ask(2);
    engine.tell(children[0].id, 10.0);
    engine.tell(children[1].id, 10.0);
    EXPECT_EQ(engine.members()[0].fitness, 10.0);  // the worst loses any pair
    EXPECT_EQ(engine.members()[3].fitness, 4.0);   // the best wins any pair
    second_worst_survived |= engine.members()[1].fitness == 2.0;
    third_replaced |= engine.members()[2].fitness == 10.0;
  }
  EXPECT_TRUE(second_worst_survived);  // pairs (1,2), (3,4): 2 wins nothing but 3 loses
  EXPECT_TRUE(third_replaced);
}

TEST_F(SteadyStateEngineTest, InFlightTournamentsLockTheirMembers) {
  SteadyStateEngine engine(steady_state_deme(12, 1, 1, 2), paper1_, 4);
  evaluate_initial(engine, 12, [](std::size_t i) { return static_cast<double>(i); });
  const auto children = engine.ask(100);
  EXPECT_EQ(children.size(), 4u);  // 2 tournaments x 2 children
  EXPECT_EQ(engine.tournaments_in_flight(), 2u);
  std::vector<std::size_t> locked;
  for (std::size_t i = 0; i < 12; ++i) {
    if (engine.locked(i)) locked.push_back(i);
  }
  ASSERT_EQ(locked.size(), 8u);
  const std::vector<Individual> before = engine.members();
  // Immigrants far better than anyone: they may only displace the 4 free members.
  std::vector<Individual> immigrants(6, Individual{real_genome({0, 0, 0, 0, 0}), 1000.0});
  Rng rng(1);
  EXPECT_EQ(engine.immigrate(immigrants, {proto::REPLACE_WORST, 2}, rng), 4u);
  for (const std::size_t i : locked) {
    EXPECT_EQ(engine.members()[i].fitness, before[i].fitness) << "locked member " << i;
  }
  EXPECT_TRUE(engine.ask(1).empty());  // both tournaments still in flight
}

TEST_F(SteadyStateEngineTest, AskOfOneHandsOutChildrenOneByOne) {
  SteadyStateEngine engine(steady_state_deme(8, 1, 1), paper1_, 5);
  evaluate_initial(engine, 8, [](std::size_t i) { return static_cast<double>(i); });
  const auto first = engine.ask(1);
  const auto second = engine.ask(1);
  ASSERT_EQ(first.size(), 1u);
  ASSERT_EQ(second.size(), 1u);
  EXPECT_EQ(second[0].id, first[0].id + 1);
  EXPECT_TRUE(engine.ask(1).empty());
  EXPECT_FALSE(engine.tell(first[0].id + 2, 1.0));  // not asked
  EXPECT_EQ(engine.pending(), 2u);
}

TEST_F(SteadyStateEngineTest, NonFiniteFitnessIsStoredAsMinusInfinity) {
  SteadyStateEngine engine(steady_state_deme(4, 1, 1), paper1_, 6);
  const auto requests = engine.ask(4);
  engine.tell(requests[0].id, std::nan(""));
  engine.tell(requests[1].id, std::numeric_limits<double>::infinity());
  EXPECT_EQ(engine.members()[0].fitness, -std::numeric_limits<double>::infinity());
  EXPECT_EQ(engine.members()[1].fitness, -std::numeric_limits<double>::infinity());
}

TEST_F(SteadyStateEngineTest, EmigrantsAreTheBestCopies) {
  SteadyStateEngine engine(steady_state_deme(6, 1, 1), paper1_, 7);
  evaluate_initial(engine, 6, [](std::size_t i) { return static_cast<double>(i * i); });
  Rng rng(1);
  const auto emigrants = engine.emigrants(2, {proto::SELECT_BEST, 2}, rng);
  ASSERT_EQ(emigrants.size(), 2u);
  EXPECT_EQ(emigrants[0].fitness, 25.0);
  EXPECT_EQ(emigrants[1].fitness, 16.0);
  EXPECT_EQ(emigrants[0].genome.SerializeAsString(),
            engine.members()[5].genome.SerializeAsString());
}

TEST_F(SteadyStateEngineTest, SnapshotRestoreGivesIdenticalNextAsks) {
  const proto::DemeSpec spec = steady_state_deme(10, 0.8, 0.5, 2);
  SteadyStateEngine original(spec, paper1_, 8);
  // Run into the middle of things: two tournaments, one child told, one child not handed out.
  std::vector<EvalRequest> open = original.ask(10);
  for (const auto& request : open) original.tell(request.id, sphere(request.genome));
  for (int round = 0; round < 20; ++round) {
    for (const auto& request : original.ask(2)) original.tell(request.id, sphere(request.genome));
  }
  open = original.ask(3);
  ASSERT_EQ(open.size(), 3u);
  original.tell(open[0].id, sphere(open[0].genome));

  SteadyStateEngine restored(spec, paper1_, 999);  // the seed is overwritten by restore
  restored.restore(original.snapshot());
  EXPECT_EQ(restored.snapshot().SerializeAsString(), original.snapshot().SerializeAsString());
  EXPECT_EQ(restored.pending(), original.pending());
  for (SteadyStateEngine* engine : {&original, &restored}) {
    engine->tell(open[1].id, sphere(open[1].genome));
    engine->tell(open[2].id, sphere(open[2].genome));
  }
  for (int round = 0; round < 30; ++round) {
    const auto a = original.ask(3);
    const auto b = restored.ask(3);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
      ASSERT_EQ(a[i].id, b[i].id);
      ASSERT_EQ(a[i].genome.SerializeAsString(), b[i].genome.SerializeAsString());
      original.tell(a[i].id, sphere(a[i].genome));
      restored.tell(b[i].id, sphere(b[i].genome));
    }
  }
  EXPECT_EQ(restored.snapshot().SerializeAsString(), original.snapshot().SerializeAsString());
}

TEST_F(SteadyStateEngineTest, HeritageBlendsCopiesWithTheirOwnParentsEstimate) {
  proto::DemeSpec spec = steady_state_deme(4, 0, 0);  // no crossover: children are copies
  spec.set_heritage(0.5);
  SteadyStateEngine engine(spec, paper1_, 3);
  const auto initial = engine.ask(4);
  for (std::size_t k = 0; k < 4; ++k) engine.tell(initial[k].id, 4.0 - static_cast<double>(k));
  const auto children = engine.ask(2);  // the whole deme: parents 4 and 3, losers 2 and 1
  ASSERT_EQ(children.size(), 2u);
  engine.tell(children[0].id, 10.0);
  engine.tell(children[1].id, 0.0);
  // Child c copies parent c: prior weight 0.5 x 1 and that parent's estimate; the children
  // replace positions 2 and 3.
  EXPECT_DOUBLE_EQ(engine.members()[2].fitness, (10.0 + 0.5 * 4.0) / 1.5);
  EXPECT_DOUBLE_EQ(engine.members()[3].fitness, (0.0 + 0.5 * 3.0) / 1.5);
  EXPECT_DOUBLE_EQ(engine.members()[2].heritage_weight, 1.5);
  EXPECT_DOUBLE_EQ(engine.members()[0].fitness, 4.0);
}

TEST_F(SteadyStateEngineTest, HeritageBlendsCrossoverChildrenWithBothParents) {
  proto::DemeSpec spec = steady_state_deme(4, 1, 0);  // always crossover, no mutation
  spec.set_heritage(0.5);
  SteadyStateEngine engine(spec, paper1_, 3);
  const auto initial = engine.ask(4);
  for (std::size_t k = 0; k < 4; ++k) engine.tell(initial[k].id, 4.0 - static_cast<double>(k));
  const auto children = engine.ask(2);
  ASSERT_EQ(children.size(), 2u);
  engine.tell(children[0].id, 10.0);
  engine.tell(children[1].id, 0.0);
  // Prior: weight 0.5 x 1, estimate (4 + 3) / 2 for both children.
  EXPECT_DOUBLE_EQ(engine.members()[2].fitness, (10.0 + 0.5 * 3.5) / 1.5);
  EXPECT_DOUBLE_EQ(engine.members()[3].fitness, (0.0 + 0.5 * 3.5) / 1.5);
}

TEST_F(SteadyStateEngineTest, SnapshotRestoreWithHeritageGivesIdenticalNextAsks) {
  proto::DemeSpec spec = steady_state_deme(10, 0.8, 0.5, 2);
  spec.set_heritage(0.7);
  SteadyStateEngine original(spec, paper1_, 8);
  std::vector<EvalRequest> open = original.ask(10);
  for (const auto& request : open) original.tell(request.id, sphere(request.genome));
  for (int round = 0; round < 20; ++round) {
    for (const auto& request : original.ask(2)) original.tell(request.id, sphere(request.genome));
  }
  open = original.ask(3);
  ASSERT_EQ(open.size(), 3u);
  original.tell(open[0].id, sphere(open[0].genome));
  SteadyStateEngine restored(spec, paper1_, 999);
  restored.restore(original.snapshot());
  EXPECT_EQ(restored.snapshot().SerializeAsString(), original.snapshot().SerializeAsString());
  for (SteadyStateEngine* engine : {&original, &restored}) {
    engine->tell(open[1].id, sphere(open[1].genome));
    engine->tell(open[2].id, sphere(open[2].genome));
  }
  for (int round = 0; round < 30; ++round) {
    const auto a = original.ask(3);
    const auto b = restored.ask(3);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
      ASSERT_EQ(a[i].genome.SerializeAsString(), b[i].genome.SerializeAsString());
      original.tell(a[i].id, sphere(a[i].genome));
      restored.tell(b[i].id, sphere(b[i].genome));
    }
  }
  EXPECT_EQ(restored.snapshot().SerializeAsString(), original.snapshot().SerializeAsString());
  bool inherited = false;
  for (const Individual& member : original.members()) inherited |= member.heritage_weight > 1.0;
  EXPECT_TRUE(inherited);
}

TEST_F(SteadyStateEngineTest, RestoreRejectsAForeignSnapshot) {
  SteadyStateEngine engine(steady_state_deme(8, 1, 1), paper1_, 9);
  SteadyStateEngine smaller(steady_state_deme(4, 1, 1), paper1_, 9);
  EXPECT_THAT(message_of([&] { engine.restore(smaller.snapshot()); }), StartsWith("snapshot: "));
  proto::EngineSnapshot wrong = engine.snapshot();
  wrong.set_kind("generational");
  EXPECT_THAT(message_of([&] { engine.restore(wrong); }), StartsWith("snapshot: "));
}

TEST_F(SteadyStateEngineTest, SpecErrorsNameTheField) {
  EXPECT_EQ(message_of([&] { SteadyStateEngine(steady_state_deme(3, 1, 1), paper1_, 1); }),
            "demes.size: 3 is below 4, the minimum for steady_state");
  EXPECT_THAT(message_of([&] { SteadyStateEngine(steady_state_deme(8, 1.5, 1), paper1_, 1); }),
              StartsWith("demes.engine.steady_state.crossover_probability: 1.5"));
  EXPECT_THAT(message_of([&] { SteadyStateEngine(steady_state_deme(8, 1, -0.1), paper1_, 1); }),
              StartsWith("demes.engine.steady_state.mutation_probability: "));
  EXPECT_THAT(message_of([&] { SteadyStateEngine(steady_state_deme(8, 1, 1, 3), paper1_, 1); }),
              StartsWith("demes.engine.steady_state.in_flight: "));
}

TEST_F(SteadyStateEngineTest, RegistryBuildsItByName) {
  proto::DemeSpec spec = steady_state_deme(8, 1, 1);
  EXPECT_EQ(make_engine(spec, paper1_, 1)->name(), "steady_state");
  spec.clear_engine();  // unset engine: steady_state
  EXPECT_EQ(make_engine(spec, paper1_, 1)->name(), "steady_state");
}

}  // namespace
}  // namespace evo::algorithms
