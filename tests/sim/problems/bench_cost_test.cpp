#include <time.h>

#include <algorithm>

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

double thread_cpu_ms() {
  timespec now{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &now);
  return static_cast<double>(now.tv_sec) * 1e3 + static_cast<double>(now.tv_nsec) * 1e-6;
}

std::unique_ptr<const algorithms::Problem> cost(double millis, int dimension) {
  auto spec = spec_named("bench.cost");
  spec.mutable_bench_cost()->set_millis(millis);
  spec.mutable_bench_cost()->set_dimension(dimension);
  return builtin_problems().make(spec);
}

TEST(BenchCost, BurnsAtLeastTheRequestedCpuTime) {
  // A behaviour check (the work is CPU, not a sleep), not a speed benchmark.
  const auto problem = cost(20.0, 4);
  const double before = thread_cpu_ms();
  const auto result = problem->evaluate(filled_genome(4, 1.0), 0);
  const double spent = thread_cpu_ms() - before;
  EXPECT_GE(spent, 0.9 * 20.0);
  EXPECT_GE(result.measures.at("cpu_ms"), 0.9 * 20.0);
  EXPECT_LE(result.measures.at("cpu_ms"), spent + 1e-9);
}

TEST(BenchCost, FitnessIsTheNegatedSphereAndDeterministic) {
  const auto problem = cost(0.0, 3);
  EXPECT_DOUBLE_EQ(problem->evaluate(real_genome({1.0, 2.0, -2.0}), 0).fitness, -9.0);
  EXPECT_DOUBLE_EQ(problem->evaluate(real_genome({1.0, 2.0, -2.0}), 7).fitness, -9.0);
  EXPECT_DOUBLE_EQ(problem->evaluate(real_genome({0.0, 0.0, 0.0}), 0).fitness, 0.0);
}

TEST(BenchCost, MillisSpreadGivesEachGenomeItsOwnCostTheSameEveryTime) {
  auto spec = spec_named("bench.cost");
  spec.mutable_bench_cost()->set_millis(2.0);
  spec.mutable_bench_cost()->set_dimension(2);
  spec.mutable_bench_cost()->set_millis_spread(4.0);  // 2 to 10 ms
  const auto problem = builtin_problems().make(spec);
  double lowest = 1e9;
  double highest = 0.0;
  for (int i = 0; i < 12; ++i) {
    const auto genome = real_genome({0.1 * i, -0.3 * i});
    const double first = problem->evaluate(genome, 0).measures.at("cpu_ms");
    const double again = problem->evaluate(genome, 5).measures.at("cpu_ms");
    EXPECT_GE(first, 0.9 * 2.0);
    EXPECT_LE(first, 10.0 * 1.5 + 2.0);  // a loaded machine can overshoot a little
    EXPECT_NEAR(again, first, 0.5 + 0.25 * first);  // the cost follows the genome
    lowest = std::min(lowest, first);
    highest = std::max(highest, first);
  }
  EXPECT_GT(highest, 2.0 * lowest);  // 12 genomes do not all cost the same
}

TEST(BenchCost, DefaultsToFourGenes) {
  const auto schema = builtin_problems().make(spec_named("bench.cost"))->schema();
  EXPECT_EQ(schema.kind(), proto::GenomeSchema::REAL_VECTOR);
  EXPECT_EQ(schema.lower_size(), 4);
  EXPECT_EQ(schema.upper_size(), 4);
}

TEST(BenchCost, RejectsNegativeMillis) {
  EXPECT_THAT([] { cost(-1.0, 4); },
              ::testing::ThrowsMessage<InvalidInput>(
                  HasSubstr("problem.bench_cost.millis: -1 is outside [0, 60000]")));
}

TEST(BenchCost, RejectsZeroGenes) {
  EXPECT_THAT([] { cost(1.0, 0); }, ::testing::ThrowsMessage<InvalidInput>(HasSubstr(
                                        "problem.bench_cost.dimension: 0 is outside [1, 100000]")));
}

TEST(BenchCost, AnOldFormParameterNamesTheTypedField) {
  auto spec = spec_named("bench.cost");
  (*spec.mutable_params())["millis"] = 5.0;
  EXPECT_THAT([&] { builtin_problems().make(spec); },
              ::testing::ThrowsMessage<InvalidInput>(HasSubstr(
                  "problem.params[\"millis\"]: problem bench.cost takes typed parameters: "
                  "write them in problem.bench_cost { ... }")));
}

TEST(BenchCost, RejectsWrongGenomeLength) {
  EXPECT_THAT([] { cost(0.0, 4)->evaluate(filled_genome(5, 0.0), 0); },
              ::testing::ThrowsMessage<InvalidInput>(HasSubstr("needs 4 genes, got 5")));
}

TEST(BenchCost, FailAboveMakesEvaluationsOfGenomesAboveItThrowEveryTime) {
  auto spec = spec_named("bench.cost");
  spec.mutable_bench_cost()->set_millis(0.0);
  spec.mutable_bench_cost()->set_dimension(2);
  spec.mutable_bench_cost()->set_fail_above(4.0);
  const auto problem = builtin_problems().make(spec);
  EXPECT_DOUBLE_EQ(problem->evaluate(real_genome({4.0, 3.0}), 0).fitness, -25.0);
  for (int i = 0; i < 2; ++i) {
    EXPECT_THAT([&] { problem->evaluate(real_genome({4.5, 0.0}), 0); },
                ::testing::ThrowsMessage<std::runtime_error>(HasSubstr("above fail_above")));
  }
  spec.mutable_bench_cost()->set_fail_above(7.0);
  EXPECT_THAT([&] { builtin_problems().make(spec); },
              ::testing::ThrowsMessage<InvalidInput>(
                  HasSubstr("problem.bench_cost.fail_above: 7 is outside [-5, 6]")));
}

}  // namespace
}  // namespace evo::sim
