#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "algorithms/contracts.hpp"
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
