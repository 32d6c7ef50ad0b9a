#include "tests/invalid_input.hpp"
#include "algorithms/engines/generational.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "algorithms/contracts.hpp"
#include "tests/algorithms/test_support.hpp"

namespace evo::algorithms {
namespace {

using ::testing::StartsWith;
using testing::copying_variation;
using testing::generational_deme;
using testing::real_genome;
using testing::real_schema;
using testing::sphere;

using test_support::message_of;

class GenerationalEngineTest : public ::testing::Test {
 protected:
  std::string build_error(const proto::DemeSpec& spec) const {
    return message_of([&] { GenerationalEngine(spec, paper1_, 1); });
  }

  std::shared_ptr<const Representation> copying_ =
      make_representation(real_schema(3, -10, 10), copying_variation());
  std::shared_ptr<const Representation> paper1_ =
      make_representation(real_schema(4, -5, 5), proto::VariationSpec{});

  // Asks for and tells a whole generation; fitness of the k-th request is `fitness(k)`.
  static std::vector<EvalRequest> run_generation(
      Engine& engine, std::size_t expected, const std::function<double(std::size_t)>& fitness) {
    const auto requests = engine.ask(1000);
    EXPECT_EQ(requests.size(), expected);
    EXPECT_TRUE(engine.ask(1).empty());  // waits for the generation to complete
    for (std::size_t k = 0; k < requests.size(); ++k) engine.tell(requests[k].id, fitness(k));
    return requests;
  }
};

TEST_F(GenerationalEngineTest, GenerationZeroIsRandomAndWaitsForAllResults) {
  GenerationalEngine engine(generational_deme(6, 2, 1, 0.5, 0.5, 1), paper1_, 1);
  const auto requests = engine.ask(4);
  ASSERT_EQ(requests.size(), 4u);
  ASSERT_EQ(engine.ask(10).size(), 2u);
  EXPECT_TRUE(engine.ask(10).empty());
  EXPECT_EQ(engine.pending(), 6u);
  EXPECT_EQ(engine.generation(), 0u);
  EXPECT_FALSE(engine.tell(7, 1.0));  // never handed out
}

TEST_F(GenerationalEngineTest, ElitesAreCopiedWithTheirFitness) {
  GenerationalEngine engine(generational_deme(6, 2, 1, 0.5, 0.5, 2), paper1_, 2);
  const auto generation0 =
      run_generation(engine, 6, [](std::size_t k) { return static_cast<double>(k); });
  EXPECT_EQ(engine.generation(), 1u);
  run_generation(engine, 4, [](std::size_t) { return -1.0; });  // 6 - 2
  EXPECT_EQ(engine.generation(), 2u);
  EXPECT_EQ(engine.evaluations(), 10u);  // the elites were not evaluated again
  const std::vector<Individual>& parents = engine.parents();
  ASSERT_EQ(parents.size(), 6u);
  EXPECT_EQ(parents[0].fitness, 5.0);
  EXPECT_EQ(parents[1].fitness, 4.0);
  EXPECT_EQ(parents[0].genome.SerializeAsString(), generation0[5].genome.SerializeAsString());
  for (std::size_t i = 2; i < 6; ++i) EXPECT_EQ(parents[i].fitness, -1.0);
}

TEST_F(GenerationalEngineTest, PBestOneWithTheWholeDemeAlwaysPicksTheBest) {
  GenerationalEngine engine(generational_deme(5, 5, 1.0, 0, 0, 0), copying_, 3);
  const auto generation0 =
      run_generation(engine, 5, [](std::size_t k) { return k == 2 ? 9.0 : 0.0; });
  const auto offspring = engine.ask(10);
  ASSERT_EQ(offspring.size(), 5u);  // an odd count: the last pair's second child is dropped
  for (const auto& child : offspring) {
    EXPECT_EQ(child.genome.SerializeAsString(), generation0[2].genome.SerializeAsString());
  }
}

TEST_F(GenerationalEngineTest, PBestBelowOneLetsAnotherEntrantWin) {
  GenerationalEngine engine(generational_deme(5, 5, 1e-12, 0, 0, 0), copying_, 4);
  const auto generation0 =
      run_generation(engine, 5, [](std::size_t k) { return k == 2 ? 9.0 : 0.0; });
  for (const auto& child : engine.ask(10)) {
    EXPECT_NE(child.genome.SerializeAsString(), generation0[2].genome.SerializeAsString());
  }
}

TEST_F(GenerationalEngineTest, ImmigrantsGoIntoTheParents) {
  GenerationalEngine engine(generational_deme(4, 4, 1.0, 0, 0, 1), copying_, 5);
  run_generation(engine, 4, [](std::size_t k) { return static_cast<double>(k); });
  Rng rng(1);
  const Individual star{real_genome({1, 2, 3}), 100.0};
  ASSERT_EQ(engine.immigrate({star}, {proto::REPLACE_WORST, 2}, rng), 1u);
  EXPECT_EQ(engine.parents()[0].fitness, 100.0);  // the worst (fitness 0) was at position 0
  // A tournament of the whole deme with p_best 1 now breeds only the immigrant.
  for (const auto& child : engine.ask(10)) {
    EXPECT_EQ(child.genome.SerializeAsString(), star.genome.SerializeAsString());
  }
}

TEST_F(GenerationalEngineTest, ImmigrantsInGenerationZeroReplaceToldMembersOnly) {
  GenerationalEngine engine(generational_deme(4, 2, 1.0, 0, 0, 0), copying_, 6);
  const auto requests = engine.ask(4);
  Rng rng(1);
  EXPECT_EQ(engine.immigrate({{real_genome({1, 2, 3}), 5.0}}, {proto::REPLACE_WORST, 2}, rng), 0u);
  engine.tell(requests[1].id, 1.0);
  EXPECT_EQ(engine.immigrate({{real_genome({1, 2, 3}), 5.0}}, {proto::REPLACE_WORST, 2}, rng), 1u);
  ASSERT_EQ(engine.population().size(), 1u);
  EXPECT_EQ(engine.population()[0]->fitness, 5.0);
}

TEST_F(GenerationalEngineTest, SnapshotRestoreGivesIdenticalNextAsks) {
  const proto::DemeSpec spec = generational_deme(7, 3, 0.7, 0.5, 0.5, 1);
  GenerationalEngine original(spec, paper1_, 7);
  for (int generation = 0; generation < 3; ++generation) {
    for (const auto& request : original.ask(100)) original.tell(request.id, sphere(request.genome));
  }
  const auto open = original.ask(3);  // mid-generation, a bred second child not handed out
  original.tell(open[1].id, sphere(open[1].genome));
  GenerationalEngine restored(spec, paper1_, 12345);
  restored.restore(original.snapshot());
  EXPECT_EQ(restored.snapshot().SerializeAsString(), original.snapshot().SerializeAsString());
  for (GenerationalEngine* engine : {&original, &restored}) {
    engine->tell(open[0].id, sphere(open[0].genome));
    engine->tell(open[2].id, sphere(open[2].genome));
  }
  for (int round = 0; round < 40; ++round) {
    const auto a = original.ask(2);
    const auto b = restored.ask(2);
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

TEST_F(GenerationalEngineTest, HeritageBlendsEachEvaluationWithTheParentsDiscountedEstimate) {
  proto::DemeSpec spec = generational_deme(4, 4, 1.0, 0, 0, 0);  // copies of the deme's best
  spec.set_heritage(0.5);
  GenerationalEngine engine(spec, copying_, 9);
  run_generation(engine, 4, [](std::size_t k) { return k == 2 ? 9.0 : 0.0; });
  // Generation 1: copies of the 9.0 (weight 1) evaluated at 3: (3 + 0.5 * 9) / 1.5.
  run_generation(engine, 4, [](std::size_t) { return 3.0; });
  for (const Individual& parent : engine.parents()) {
    EXPECT_DOUBLE_EQ(parent.fitness, 5.0);
    EXPECT_DOUBLE_EQ(parent.heritage_weight, 1.5);
  }
  // Generation 2: evaluated at 1, the parent 5.0 of weight 1.5: (1 + 0.75 * 5) / 1.75.
  run_generation(engine, 4, [](std::size_t) { return 1.0; });
  for (const Individual& parent : engine.parents()) {
    EXPECT_DOUBLE_EQ(parent.fitness, 4.75 / 1.75);
    EXPECT_DOUBLE_EQ(parent.heritage_weight, 1.75);
  }
}

TEST_F(GenerationalEngineTest, HeritageOffIsTheChildsOwnEvaluation) {
  GenerationalEngine engine(generational_deme(4, 4, 1.0, 0, 0, 0), copying_, 9);
  run_generation(engine, 4, [](std::size_t k) { return k == 2 ? 9.0 : 0.0; });
  run_generation(engine, 4, [](std::size_t) { return 3.0; });
  for (const Individual& parent : engine.parents()) EXPECT_EQ(parent.fitness, 3.0);
}

TEST_F(GenerationalEngineTest, SnapshotRestoreWithHeritageGivesIdenticalNextAsks) {
  proto::DemeSpec spec = generational_deme(7, 3, 0.7, 0.5, 0.5, 1);
  spec.set_heritage(0.6);
  GenerationalEngine original(spec, paper1_, 7);
  for (int generation = 0; generation < 3; ++generation) {
    for (const auto& request : original.ask(100)) original.tell(request.id, sphere(request.genome));
  }
  const auto open = original.ask(3);  // mid-generation: children with priors not yet told
  original.tell(open[1].id, sphere(open[1].genome));
  GenerationalEngine restored(spec, paper1_, 12345);
  restored.restore(original.snapshot());
  EXPECT_EQ(restored.snapshot().SerializeAsString(), original.snapshot().SerializeAsString());
  for (GenerationalEngine* engine : {&original, &restored}) {
    engine->tell(open[0].id, sphere(open[0].genome));
    engine->tell(open[2].id, sphere(open[2].genome));
  }
  for (int round = 0; round < 40; ++round) {
    const auto a = original.ask(2);
    const auto b = restored.ask(2);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
      ASSERT_EQ(a[i].genome.SerializeAsString(), b[i].genome.SerializeAsString());
      original.tell(a[i].id, sphere(a[i].genome));
      restored.tell(b[i].id, sphere(b[i].genome));
    }
  }
  EXPECT_EQ(restored.snapshot().SerializeAsString(), original.snapshot().SerializeAsString());
  bool inherited = false;
  for (const Individual& parent : original.parents()) inherited |= parent.heritage_weight > 1.0;
  EXPECT_TRUE(inherited);
}

TEST_F(GenerationalEngineTest, HeritageOutsideTheUnitIntervalNamesTheField) {
  proto::DemeSpec spec = generational_deme(4, 2, 1.0, 0, 0, 0);
  spec.set_heritage(1.0);
  EXPECT_EQ(build_error(spec), "demes.heritage: 1 is outside [0, 1)");
}

TEST_F(GenerationalEngineTest, SpecErrorsNameTheField) {
  EXPECT_EQ(build_error(generational_deme(1, 1, 1, 0, 0, 0)),
            "demes.size: 1 is below 2, the minimum for generational");
  EXPECT_THAT(build_error(generational_deme(4, 4, 1, 0, 0, 4)),
              StartsWith("demes.engine.generational.elitism: 4"));
  EXPECT_THAT(build_error(generational_deme(4, 5, 1, 0, 0, 0)),
              StartsWith("demes.engine.generational.tournament_size: 5"));
  EXPECT_THAT(build_error(generational_deme(4, 2, 2, 0, 0, 0)),
              StartsWith("demes.engine.generational.p_best: "));
  EXPECT_THAT(build_error(generational_deme(4, 2, 1, 7, 0, 0)),
              StartsWith("demes.engine.generational.crossover_probability: "));
}

TEST_F(GenerationalEngineTest, RegistryBuildsItByName) {
  EXPECT_EQ(make_engine(generational_deme(4, 2, 1, 0, 0, 0), paper1_, 1)->name(), "generational");
}

}  // namespace
}  // namespace evo::algorithms
