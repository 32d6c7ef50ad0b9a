#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "algorithms/contracts.hpp"
#include "sim/problems/builtin.hpp"
#include "tests/sim/problems/test_genomes.hpp"

namespace evo::sim {
namespace {

using ::testing::HasSubstr;
using test::filled_genome;
using test::real_genome;
using test::spec_named;

std::unique_ptr<const algorithms::Problem> rastrigin(int dimension) {
  auto spec = spec_named("bench.rastrigin");
  spec.mutable_bench_rastrigin()->set_dimension(dimension);
  return builtin_problems().make(spec);
}

TEST(BenchRastrigin, IsZeroAtTheOrigin) {
  const auto problem = builtin_problems().make(spec_named("bench.rastrigin"));
  EXPECT_DOUBLE_EQ(problem->evaluate(filled_genome(10, 0.0), 0).fitness, 0.0);
}

TEST(BenchRastrigin, DefaultsToTenDimensionsOnTheUsualBounds) {
  const auto schema = builtin_problems().make(spec_named("bench.rastrigin"))->schema();
  EXPECT_EQ(schema.kind(), proto::GenomeSchema::REAL_VECTOR);
  ASSERT_EQ(schema.lower_size(), 10);
  ASSERT_EQ(schema.upper_size(), 10);
  EXPECT_DOUBLE_EQ(schema.lower(9), -5.12);
  EXPECT_DOUBLE_EQ(schema.upper(0), 5.12);
}

TEST(BenchRastrigin, MatchesKnownValues) {
  // At x_i = 1 each term is 1 - 10 cos(2 pi) = -9, so 10 n - 9 n = n.
  EXPECT_NEAR(rastrigin(10)->evaluate(filled_genome(10, 1.0), 0).fitness, -10.0, 1e-12);
  // At x_i = 0.5 each term is 0.25 + 10, so 10 n + 10.25 n.
  EXPECT_NEAR(rastrigin(3)->evaluate(filled_genome(3, 0.5), 0).fitness, -60.75, 1e-12);
  EXPECT_NEAR(rastrigin(2)->evaluate(real_genome({1.0, 0.0}), 0).fitness, -1.0, 1e-12);
}

TEST(BenchRastrigin, OriginIsTheMaximumAmongNeighbours) {
  const auto problem = rastrigin(2);
  const double at_origin = problem->evaluate(real_genome({0.0, 0.0}), 0).fitness;
  for (const double dx : {-0.3, -0.01, 0.01, 0.3, 1.0}) {
    EXPECT_LT(problem->evaluate(real_genome({dx, 0.0}), 0).fitness, at_origin);
    EXPECT_LT(problem->evaluate(real_genome({0.0, dx}), 0).fitness, at_origin);
  }
}

TEST(BenchRastrigin, RejectsZeroDimensions) {
  EXPECT_THAT([] { rastrigin(0); },
              ::testing::ThrowsMessage<InvalidInput>(
                  HasSubstr("problem.bench_rastrigin.dimension: 0 is outside [1, 100000]")));
}

TEST(BenchRastrigin, RejectsOptionsAndAnotherProblemsParameters) {
  auto spec = spec_named("bench.rastrigin");
  spec.mutable_options()->insert({"dimension", "3"});
  EXPECT_THAT([&] { builtin_problems().make(spec); },
              ::testing::ThrowsMessage<InvalidInput>(HasSubstr("problem.options[\"dimension\"]")));
  spec.clear_options();
  spec.mutable_bench_sinc()->set_half_width(3);
  EXPECT_THAT([&] { builtin_problems().make(spec); },
              ::testing::ThrowsMessage<InvalidInput>(
                  HasSubstr("problem.bench_sinc: not a parameter of problem bench.rastrigin")));
}

TEST(BenchRastrigin, RejectsWrongGenomeLength) {
  EXPECT_THAT([] { rastrigin(4)->evaluate(filled_genome(3, 0.0), 0); },
              ::testing::ThrowsMessage<InvalidInput>(HasSubstr("needs 4 genes, got 3")));
}

TEST(BenchRastrigin, RejectsEmptyGenome) {
  EXPECT_THAT([] { rastrigin(4)->evaluate(proto::Genome{}, 0); },
              ::testing::ThrowsMessage<InvalidInput>(HasSubstr("got no genome")));
}

}  // namespace
}  // namespace evo::sim
