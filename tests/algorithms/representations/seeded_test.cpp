#include "algorithms/representations/seeded.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <set>
#include <vector>

#include "algorithms/contracts.hpp"
#include "algorithms/island_model.hpp"
#include "tests/algorithms/test_support.hpp"

namespace evo::algorithms {
namespace {

using ::testing::HasSubstr;
using testing::generational_deme;
using testing::genes;
using testing::real_genome;
using testing::real_schema;
using testing::steady_state_deme;

const std::vector<double> kSeed = {0.5, -0.5, 1.5, -1.5, 2.5, -2.5};

proto::InitialPopulationSpec initial(const std::vector<std::uint32_t>& randomise,
                                     bool only_randomised = false) {
  proto::InitialPopulationSpec spec;
  *spec.mutable_genome() = real_genome(kSeed);
  for (const std::uint32_t g : randomise) spec.add_randomise_genes(g);
  spec.set_evolve_only_randomised(only_randomised);
  return spec;
}

std::shared_ptr<const Representation> gaussian(int genes) {
  proto::VariationSpec variation;
  variation.mutable_vector()->set_crossover(proto::VectorVariationSpec::UNIFORM);
  variation.mutable_vector()->set_mutation(proto::VectorVariationSpec::GAUSSIAN);
  variation.mutable_vector()->set_gene_probability(1.0);
  return make_representation(real_schema(genes, -5, 5), variation);
}

// Checks that `genome` is kSeed except at `randomised`, where it differs.
void expect_clone_except(const proto::Genome& genome, const std::set<std::size_t>& randomised) {
  const std::vector<double> g = genes(genome);
  ASSERT_EQ(g.size(), kSeed.size());
  for (std::size_t i = 0; i < g.size(); ++i) {
    if (randomised.count(i) > 0) {
      EXPECT_NE(g[i], kSeed[i]) << "gene " << i;
      EXPECT_GE(g[i], -5.0);
      EXPECT_LE(g[i], 5.0);
    } else {
      EXPECT_EQ(g[i], kSeed[i]) << "gene " << i;
    }
  }
}

TEST(SeededRepresentation, RandomGenomeIsTheSeedWithOnlyTheChosenGenesRedrawn) {
  const SeededRepresentation seeded(gaussian(6), initial({4, 1, 4}));
  EXPECT_EQ(seeded.randomised(), (std::vector<int>{1, 4}));
  Rng rng(3);
  const proto::Genome a = seeded.random_genome(rng);
  const proto::Genome b = seeded.random_genome(rng);
  expect_clone_except(a, {1, 4});
  expect_clone_except(b, {1, 4});
  EXPECT_NE(genes(a)[1], genes(b)[1]);  // each member draws its own
}

TEST(SeededRepresentation, WithoutRandomisedGenesEveryGenomeIsAnExactClone) {
  const SeededRepresentation seeded(gaussian(6), initial({}));
  Rng rng(3);
  EXPECT_EQ(genes(seeded.random_genome(rng)), kSeed);
  EXPECT_EQ(genes(seeded.random_genome(rng)), kSeed);
}

TEST(SeededRepresentation, EvolveOnlyRandomisedKeepsTheOtherGenesThroughVariation) {
  const SeededRepresentation seeded(gaussian(6), initial({0, 5}, true));
  Rng rng(11);
  proto::Genome child = seeded.random_genome(rng);
  const double before = genes(child)[0];
  seeded.mutate(child, rng);
  expect_clone_except(child, {0, 5});
  EXPECT_NE(genes(child)[0], before);  // the randomised genes do mutate
  const auto children = seeded.crossover(child, seeded.random_genome(rng), rng);
  expect_clone_except(children.first, {0, 5});
  expect_clone_except(children.second, {0, 5});
}

TEST(SeededRepresentation, FreeVariationChangesEveryGene) {
  const SeededRepresentation seeded(gaussian(6), initial({0}, false));
  Rng rng(11);
  proto::Genome child = seeded.random_genome(rng);
  seeded.mutate(child, rng);
  int changed = 0;
  for (std::size_t i = 1; i < kSeed.size(); ++i) changed += genes(child)[i] != kSeed[i];
  EXPECT_EQ(changed, 5);
}

TEST(SeededRepresentation, SeedOfTheWrongShapeIsRejectedNamingTheField) {
  EXPECT_THAT([] { SeededRepresentation(gaussian(4), initial({})); },
              ::testing::ThrowsMessage<InvalidInput>(HasSubstr(
                  "initial_population.genome: the seed does not fit the problem's genomes")));
}

TEST(SeededRepresentation, GeneOutsideTheGenomeIsRejected) {
  EXPECT_THAT([] { SeededRepresentation(gaussian(6), initial({6})); },
              ::testing::ThrowsMessage<InvalidInput>(HasSubstr(
                  "initial_population.randomise_genes: gene 6 is outside the genome (6 genes)")));
}

TEST(SeededRepresentation, MissingSeedIsRejected) {
  proto::InitialPopulationSpec spec;
  EXPECT_THAT([&] { SeededRepresentation(gaussian(6), spec); },
              ::testing::ThrowsMessage<InvalidInput>(
                  HasSubstr("initial_population.genome: no seed genome")));
}

TEST(SeededRepresentation, EvolvingOnlyNoGenesIsRejected) {
  EXPECT_THAT([] { SeededRepresentation(gaussian(6), initial({}, true)); },
              ::testing::ThrowsMessage<InvalidInput>(
                  HasSubstr("initial_population.evolve_only_randomised: no gene would evolve")));
}

// A seed population of two demes: {kSeed scaled by 1, 2, 3} and {kSeed scaled by -1}.
proto::InitialPopulationSpec population() {
  proto::InitialPopulationSpec spec;
  spec.set_whole_population(true);
  auto scaled = [](double factor) {
    std::vector<double> g = kSeed;
    for (double& v : g) v *= factor;
    return real_genome(g);
  };
  proto::SeedDeme& first = *spec.add_population();
  for (const double f : {1.0, 2.0, 0.5}) *first.add_members() = scaled(f);
  *spec.add_population()->add_members() = scaled(-1.0);
  return spec;
}

TEST(SeededRepresentation, AWholePopulationHandsOutTheDemesMembersInOrderAndRepeats) {
  Rng rng(3);
  const SeededRepresentation deme0(gaussian(6), population(), 0);
  const SeededRepresentation deme1(gaussian(6), population(), 1);
  const SeededRepresentation deme2(gaussian(6), population(), 2);  // the run's deme 0 again
  const double expected0[] = {1.0, 2.0, 0.5, 1.0, 2.0};
  for (std::size_t i = 0; i < 5; ++i) {
    EXPECT_EQ(genes(deme0.initial_genome(i, rng))[0], kSeed[0] * expected0[i]) << i;
    EXPECT_EQ(genes(deme2.initial_genome(i, rng)), genes(deme0.initial_genome(i, rng))) << i;
    EXPECT_EQ(genes(deme1.initial_genome(i, rng))[1], -kSeed[1]) << i;
  }
  // Without a genome the best member stands for the seed.
  EXPECT_EQ(genes(deme0.seed()), kSeed);
}

TEST(SeededRepresentation, AWholePopulationMemberOfTheWrongShapeIsRejectedNamingIt) {
  proto::InitialPopulationSpec spec = population();
  *spec.mutable_population(1)->add_members() = real_genome({1.0, 2.0});
  EXPECT_THAT([&] { SeededRepresentation(gaussian(6), spec, 1); },
              ::testing::ThrowsMessage<InvalidInput>(HasSubstr(
                  "initial_population.population[1].members[1]: does not fit the problem's genomes")));
  proto::InitialPopulationSpec unresolved;
  unresolved.set_whole_population(true);
  EXPECT_THAT([&] { SeededRepresentation(gaussian(6), unresolved); },
              ::testing::ThrowsMessage<InvalidInput>(
                  HasSubstr("initial_population.whole_population: no members")));
}

proto::JobSpec seeded_job(const proto::DemeSpec& deme) {
  proto::JobSpec spec;
  spec.set_name("seeded");
  *spec.mutable_demes() = deme;
  spec.mutable_demes()->set_count(2);
  *spec.mutable_demes()->mutable_variation()->mutable_vector() =
      [] {
        proto::VectorVariationSpec v;
        v.set_crossover(proto::VectorVariationSpec::UNIFORM);
        v.set_mutation(proto::VectorVariationSpec::GAUSSIAN);
        return v;
      }();
  spec.mutable_budget()->set_evaluations(1000);
  spec.set_seed(5);
  *spec.mutable_initial_population() = initial({2, 3});
  return spec;
}

// Both engines' first tasks (the initial population) are the seed with genes 2 and 3 redrawn;
// a model restored from a snapshot taken half-way through hands out the rest the same way.
void expect_seeded_initial_population(const proto::DemeSpec& deme) {
  const proto::JobSpec spec = seeded_job(deme);
  const proto::GenomeSchema schema = real_schema(6, -5, 5);
  IslandModel model(spec, schema);
  const std::size_t initial_members = 2 * deme.size();
  std::vector<Task> first;
  for (std::size_t i = 0; i < initial_members / 2; ++i) {
    auto task = model.ask_one();
    ASSERT_TRUE(task.has_value());
    expect_clone_except(task->genome, {2, 3});
    first.push_back(*task);
  }
  IslandModel restored = IslandModel::restore(spec, schema, model.snapshot());
  for (std::size_t i = first.size(); i < initial_members; ++i) {
    auto original = model.ask_one();
    auto resumed = restored.ask_one();
    ASSERT_TRUE(original.has_value());
    ASSERT_TRUE(resumed.has_value());
    expect_clone_except(resumed->genome, {2, 3});
    EXPECT_EQ(genes(resumed->genome), genes(original->genome));
  }
}

TEST(SeededInitialPopulation, SteadyStateMembersAreClonesWithTheChosenGenesRedrawn) {
  expect_seeded_initial_population(steady_state_deme(8, 0.9, 1.0, 2));
}

TEST(SeededInitialPopulation, GenerationalMembersAreClonesWithTheChosenGenesRedrawn) {
  expect_seeded_initial_population(generational_deme(8, 2, 1.0, 0.9, 1.0, 1));
}

}  // namespace
}  // namespace evo::algorithms
