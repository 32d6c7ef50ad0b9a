#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "algorithms/contracts.hpp"
#include "algorithms/representation.hpp"
#include "algorithms/rng.hpp"
#include "sim/problems/builtin.hpp"
#include "tests/sim/problems/test_genomes.hpp"

namespace evo::sim {
namespace {

TEST(BuiltinProblems, HoldsTheBenchProblems) {
  const auto& registry = builtin_problems();
  for (const char* name : {"bench.sinc", "bench.rastrigin", "bench.cost"}) {
    EXPECT_TRUE(registry.contains(name)) << name;
    EXPECT_EQ(registry.make(test::spec_named(name))->name(), name);
  }
}

TEST(BuiltinProblems, SchemasHaveMatchingBounds) {
  for (const auto& [name, summary] : builtin_problems().list()) {
    const auto schema = builtin_problems().make(test::spec_named(name))->schema();
    // Vector genomes only: UTILITY, LGP and GAIT genomes have no per-gene bounds.
    if (schema.kind() == proto::GenomeSchema::UTILITY || schema.kind() == proto::GenomeSchema::LGP ||
        schema.kind() == proto::GenomeSchema::GAIT) {
      continue;
    }
    ASSERT_EQ(schema.lower_size(), schema.upper_size()) << name;
    EXPECT_GT(schema.lower_size(), 0) << name;
    for (int i = 0; i < schema.lower_size(); ++i) EXPECT_LT(schema.lower(i), schema.upper(i));
  }
}

// dispatch.reuse_identical trusts seed_independent(): such a problem must give the same
// Evaluation, measures included (timings aside), whatever the seed.
TEST(BuiltinProblems, ProblemsThatIgnoreTheSeedGiveTheSameEvaluationForAnySeed) {
  int checked = 0;
  for (const auto& [name, summary] : builtin_problems().list()) {
    const auto problem = builtin_problems().make(test::spec_named(name));
    if (!problem->seed_independent()) continue;
    const auto representation = algorithms::make_representation(problem->schema(), {});
    algorithms::Rng rng(5);
    for (int g = 0; g < 2; ++g) {
      const proto::Genome genome = representation->random_genome(rng);
      const algorithms::Evaluation first = problem->evaluate(genome, 1);
      const algorithms::Evaluation second = problem->evaluate(genome, 0x9e3779b97f4a7c15ULL);
      EXPECT_EQ(first.fitness, second.fitness) << name;
      auto measures = [](algorithms::Evaluation e) {
        e.measures.erase("cpu_ms");  // bench.cost's measured CPU time
        return e.measures;
      };
      EXPECT_EQ(measures(first), measures(second)) << name;
    }
    ++checked;
  }
  // Every built-in problem ignores the seed at its defaults (no evaluation noise).
  EXPECT_EQ(checked, static_cast<int>(builtin_problems().list().size()));
}

TEST(BuiltinProblems, EvaluationNoiseMakesAProblemDependOnTheSeed) {
  proto::ProblemSpec kondo = test::spec_named("gait.kondo17");
  kondo.mutable_gait_kondo17()->mutable_noise()->set_slip(0.1);
  proto::ProblemSpec es = test::spec_named("es.gait");
  es.mutable_es_gait()->mutable_noise()->set_backlash(0.1);
  proto::ProblemSpec biped14 = test::spec_named("cpg.biped14");
  biped14.mutable_cpg_biped14()->set_initial_state_noise(0.1);
  for (const proto::ProblemSpec& spec : {kondo, es, biped14}) {
    EXPECT_FALSE(builtin_problems().make(spec)->seed_independent()) << spec.ShortDebugString();
  }
}

TEST(BuiltinProblems, UnknownNameIsRejected) {
  EXPECT_THAT([] { builtin_problems().make(test::spec_named("bench.nope")); },
              ::testing::ThrowsMessage<InvalidInput>(
                  ::testing::HasSubstr("problem.name: unknown problem 'bench.nope'")));
}

TEST(BuiltinProblems, RegisteringTwiceIntoFreshRegistriesWorks) {
  algorithms::ProblemRegistry registry;
  register_builtin_problems(registry);
  EXPECT_EQ(registry.list().size(), builtin_problems().list().size());
}

}  // namespace
}  // namespace evo::sim
