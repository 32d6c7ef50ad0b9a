// es.gait (Paper I): score = v(d0, df, t) s(theta, df) from a range sensor and the heading;
// 0 for a fall; the schema's search range around the hand-coded gait.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "algorithms/contracts.hpp"
#include "algorithms/representations/vector.hpp"
#include "tests/sim/problems/typed_spec.hpp"
#include "sim/problems/builtin.hpp"
#include "sim/problems/detail/es_gait_problem.hpp"
#include "sim/robots/elvina12.hpp"

namespace evo::sim {
namespace {

proto::Genome genome_of(const std::vector<std::int64_t>& genes) {
  proto::Genome genome;
  for (const std::int64_t gene : genes) genome.mutable_integer()->add_values(gene);
  return genome;
}

const detail::EsGaitProblem& problem() {
  static const std::unique_ptr<const algorithms::Problem> built = [] {
    proto::ProblemSpec spec;
    spec.set_name("es.gait");
    return builtin_problems().make(spec);
  }();
  return dynamic_cast<const detail::EsGaitProblem&>(*built);
}

TEST(EsGaitScore, MatchesPaper1FormulaOnHandComputedValues) {
  // Straight (theta 0, f = 1): s = (df * 0 + 150 - 10) / 140 = 1; v = (70 - 40) / 20 = 1.5.
  EXPECT_DOUBLE_EQ(detail::paper1_score(70, 40, 20, 0, 90), 1.5);
  // theta 45 of 90: f = 0.5, s = (40 * -0.5 + 150 - 5) / 140 = 125 / 140.
  EXPECT_DOUBLE_EQ(detail::paper1_score(70, 40, 20, -45, 90), 1.5 * 125.0 / 140.0);
  // theta beyond theta_max: f = 0, s = (150 - df) / 140: larger nearer the wall.
  EXPECT_DOUBLE_EQ(detail::paper1_score(70, 40, 20, 120, 90), 1.5 * 110.0 / 140.0);
  EXPECT_DOUBLE_EQ(detail::paper1_score(70, 10, 20, 120, 90), 3.0 * 1.0);
  // Backwards: v < 0.
  EXPECT_DOUBLE_EQ(detail::paper1_score(70, 80, 10, 0, 90), -1.0);
}

TEST(EsGaitScore, RawRangeIsLinearBetweenTheSensorLimitsAndClamped) {
  detail::EsGaitSensors sensors;
  sensors.range_min = 0.10;  // 0.10 m -> 10, 0.80 m -> 150
  EXPECT_DOUBLE_EQ(detail::paper1_raw_range(0.40, sensors), 70.0);
  EXPECT_DOUBLE_EQ(detail::paper1_raw_range(0.10, sensors), 10.0);
  EXPECT_DOUBLE_EQ(detail::paper1_raw_range(0.05, sensors), 10.0);
  EXPECT_DOUBLE_EQ(detail::paper1_raw_range(2.0, sensors), 150.0);
}

TEST(EsGait, SchemaIsTheSearchRangeAroundTheHandCodedGenes) {
  const proto::GenomeSchema schema = problem().schema();
  EXPECT_EQ(schema.kind(), proto::GenomeSchema::INT_VECTOR);
  ASSERT_EQ(schema.lower_size(), 126);
  const std::vector<std::int64_t> hand = elvina12::hand_coded_genes();
  EXPECT_EQ(schema.lower(4), hand[4] - 3);  // a servo gene: radius 3
  EXPECT_EQ(schema.upper(4), hand[4] + 3);
  EXPECT_EQ(schema.upper(12), hand[12] + 10);  // a speed gene: radius 10
  EXPECT_EQ(schema.lower(13), 0);              // a delay gene: 5 - 5
  EXPECT_EQ(schema.upper(13), 10);
  EXPECT_EQ(schema.lower(14 + 13), 0);  // delay 0 - 5, clamped to 0
}

TEST(EsGait, HandCodedGaitWalksTowardsTheWallAndScoresPositive) {
  const algorithms::Evaluation hand =
      problem().evaluate(genome_of(elvina12::hand_coded_genes()), 1);
  EXPECT_EQ(hand.measures.at("fell"), 0.0);
  EXPECT_GT(hand.measures.at("distance"), 0.05);
  const double d0 = 10 + 140 * (0.40 - 0.04) / (0.80 - 0.04);  // the default sensor
  EXPECT_DOUBLE_EQ(hand.measures.at("d0"), d0);
  EXPECT_LT(hand.measures.at("df"), d0);
  EXPECT_GT(hand.fitness, 0.0);
  EXPECT_NEAR(hand.fitness,
              detail::paper1_score(d0, hand.measures.at("df"), hand.measures.at("time"),
                                   hand.measures.at("theta"), 90.0),
              1e-12);
  // Deterministic without noise, whatever the seed.
  EXPECT_EQ(problem().evaluate(genome_of(elvina12::hand_coded_genes()), 2).fitness, hand.fitness);
}

TEST(EsGait, FallScoresZero) {
  const auto wide = builtin_problems().make(typed_spec("es.gait", "speed_radius: 255"));
  std::vector<std::int64_t> genes = elvina12::hand_coded_genes();
  // Every transition at speed 236 (0.2 s), no delays: the robot falls.
  for (int i = 0; i < 126; ++i) {
    if (i % 14 == 12) genes[static_cast<std::size_t>(i)] = 236;
    if (i % 14 == 13) genes[static_cast<std::size_t>(i)] = 0;
  }
  const algorithms::Evaluation fast = wide->evaluate(genome_of(genes), 0);
  EXPECT_EQ(fast.measures.at("fell"), 1.0);
  EXPECT_EQ(fast.fitness, 0.0);
}

TEST(EsGait, GenomeOutsideTheSearchRangeIsRejectedNamingTheGene) {
  std::vector<std::int64_t> genes = elvina12::hand_coded_genes();
  genes[13] = 200;
  try {
    problem().evaluate(genome_of(genes), 0);
    FAIL() << "no InvalidInput";
  } catch (const InvalidInput& error) {
    EXPECT_THAT(error.what(), ::testing::HasSubstr("gene 13 is 200"));
  }
}

std::unique_ptr<const algorithms::Problem> noisy_problem(int trials) {
  return builtin_problems().make(typed_spec(
      "es.gait", "noise { slip: 0.3 backlash: 1 deadband: 1 jitter: 0.05 trials: " +
                     std::to_string(trials) + " }"));
}

TEST(EsGait, NoiseIsDrawnFromTheEvaluationSeed) {
  const auto noisy = noisy_problem(1);
  const proto::Genome hand = genome_of(elvina12::hand_coded_genes());
  const double quiet = problem().evaluate(hand, 1).fitness;
  const double a = noisy->evaluate(hand, 11).fitness;
  const double b = noisy->evaluate(hand, 12).fitness;
  EXPECT_EQ(noisy->evaluate(hand, 11).fitness, a);  // reproducible
  EXPECT_NE(a, b);
  EXPECT_NE(a, quiet);
}

TEST(EsGait, TrialsScoreTheMeanOfThatManyNoisyTrials) {
  const auto single = noisy_problem(1);
  const auto three = noisy_problem(3);
  const proto::Genome hand = genome_of(elvina12::hand_coded_genes());
  double sum = 0.0;
  for (int k = 0; k < 3; ++k) sum += single->evaluate(hand, detail::trial_seed(21, k)).fitness;
  const algorithms::Evaluation mean = three->evaluate(hand, 21);
  EXPECT_DOUBLE_EQ(mean.fitness, sum / 3);
  EXPECT_EQ(mean.measures.at("trials"), 3.0);
}

TEST(EsGait, OldFormAndInconsistentParametersAreRejected) {
  proto::ProblemSpec spec;
  spec.set_name("es.gait");
  (*spec.mutable_params())["cycles"] = 3;
  EXPECT_THAT([&] { builtin_problems().make(spec); },
              ::testing::ThrowsMessage<InvalidInput>(
                  ::testing::HasSubstr("this one is now problem.es_gait.cycles")));
  EXPECT_THAT([] { builtin_problems().make(typed_spec("es.gait", "range_min: 0.5 range_max: 0.4")); },
              ::testing::ThrowsMessage<InvalidInput>(
                  ::testing::HasSubstr("problem.es_gait.range_max: must exceed range_min")));
}

}  // namespace
}  // namespace evo::sim
