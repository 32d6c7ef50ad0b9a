#include <cmath>
#include <numbers>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "algorithms/contracts.hpp"
#include "sim/problems/builtin.hpp"
#include "tests/sim/problems/test_genomes.hpp"

namespace evo::sim {
namespace {

using ::testing::HasSubstr;
using test::real_genome;
using test::spec_named;

class BenchSincTest : public ::testing::Test {
 protected:
  double f(double x, double y) const { return problem_->evaluate(real_genome({x, y}), 0).fitness; }
  std::unique_ptr<const algorithms::Problem> problem_ =
      builtin_problems().make(spec_named("bench.sinc"));
};

TEST_F(BenchSincTest, IsOneAtTheOrigin) { EXPECT_DOUBLE_EQ(f(0.0, 0.0), 1.0); }

TEST_F(BenchSincTest, UsesTheLimitOnAnAxis) {
  // sin(0)/0 -> 1, so f(0, y) = sin y / y.
  EXPECT_DOUBLE_EQ(f(0.0, 2.0), std::sin(2.0) / 2.0);
  EXPECT_DOUBLE_EQ(f(3.0, 0.0), std::sin(3.0) / 3.0);
  EXPECT_TRUE(std::isfinite(f(0.0, 1e-12)));
  EXPECT_NEAR(f(1e-9, 1e-6), 1.0, 1e-12);
}

TEST_F(BenchSincTest, IsContinuousAcrossTheSeriesSwitch) {
  // Just below and above the switch to the Taylor series, values agree to rounding.
  EXPECT_NEAR(f(0.99e-4, 1.0), f(1.01e-4, 1.0), 1e-9);
}

TEST_F(BenchSincTest, MatchesKnownValues) {
  constexpr double pi = std::numbers::pi;
  EXPECT_NEAR(f(pi / 2, pi / 2), 4.0 / (pi * pi), 1e-15);
  EXPECT_NEAR(f(pi, 1.0), 0.0, 1e-15);
  EXPECT_NEAR(f(1.0, 2.0), std::sin(1.0) * std::sin(2.0) / 2.0, 1e-15);
}

TEST_F(BenchSincTest, IsSymmetric) {
  for (const auto& [x, y] : {std::pair{0.3, 1.7}, std::pair{-4.0, 2.5}, std::pair{9.0, 0.1}}) {
    EXPECT_DOUBLE_EQ(f(x, y), f(y, x));
    EXPECT_DOUBLE_EQ(f(x, y), f(-x, y));
    EXPECT_DOUBLE_EQ(f(x, y), f(x, -y));
  }
}

TEST_F(BenchSincTest, ReportsDistanceToOptimum) {
  const auto result = problem_->evaluate(real_genome({3.0, 4.0}), 0);
  EXPECT_DOUBLE_EQ(result.measures.at("distance_to_optimum"), 5.0);
}

TEST_F(BenchSincTest, SchemaIsTwoRealGenesOnTheDomain) {
  const auto schema = problem_->schema();
  EXPECT_EQ(schema.kind(), proto::GenomeSchema::REAL_VECTOR);
  ASSERT_EQ(schema.lower_size(), 2);
  ASSERT_EQ(schema.upper_size(), 2);
  EXPECT_DOUBLE_EQ(schema.lower(0), -20.0);
  EXPECT_DOUBLE_EQ(schema.upper(1), 20.0);
}

TEST(BenchSinc, HalfWidthSetsTheDomain) {
  auto spec = spec_named("bench.sinc");
  spec.mutable_bench_sinc()->set_half_width(10.0);
  const auto schema = builtin_problems().make(spec)->schema();
  EXPECT_DOUBLE_EQ(schema.lower(0), -10.0);
  EXPECT_DOUBLE_EQ(schema.upper(0), 10.0);
}

TEST(BenchSinc, RejectsANonPositiveHalfWidth) {
  auto spec = spec_named("bench.sinc");
  spec.mutable_bench_sinc()->set_half_width(-1.0);
  EXPECT_THAT([&] { builtin_problems().make(spec); },
              ::testing::ThrowsMessage<InvalidInput>(
                  HasSubstr("problem.bench_sinc.half_width: -1 is outside [1e-06, 1000000]")));
}

TEST(BenchSinc, AnOldFormParameterNamesTheTypedField) {
  auto spec = spec_named("bench.sinc");
  (*spec.mutable_params())["d"] = 3.0;
  EXPECT_THAT([&] { builtin_problems().make(spec); },
              ::testing::ThrowsMessage<InvalidInput>(HasSubstr(
                  "problem.params[\"d\"]: problem bench.sinc takes typed parameters: write "
                  "them in problem.bench_sinc { ... }")));
}

TEST_F(BenchSincTest, RejectsWrongGenomeLength) {
  EXPECT_THAT([&] { problem_->evaluate(real_genome({1.0, 2.0, 3.0}), 0); },
              ::testing::ThrowsMessage<InvalidInput>(HasSubstr("needs 2 genes, got 3")));
}

TEST_F(BenchSincTest, RejectsIntegerGenome) {
  proto::Genome genome;
  genome.mutable_integer()->add_values(1);
  genome.mutable_integer()->add_values(2);
  EXPECT_THAT([&] { problem_->evaluate(genome, 0); },
              ::testing::ThrowsMessage<InvalidInput>(HasSubstr("needs a real vector genome")));
}

TEST_F(BenchSincTest, RejectsNonFiniteGene) {
  EXPECT_THAT([&] { problem_->evaluate(real_genome({1.0, std::nan("")}), 0); },
              ::testing::ThrowsMessage<InvalidInput>(HasSubstr("genome.real.values[1]")));
}

}  // namespace
}  // namespace evo::sim
