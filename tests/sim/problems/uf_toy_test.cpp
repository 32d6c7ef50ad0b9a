#include "sim/problems/uf_toy.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>

#include "algorithms/contracts.hpp"
#include "algorithms/representations/utility.hpp"
#include "algorithms/rng.hpp"
#include "sim/problems/builtin.hpp"
#include "tests/sim/problems/test_genomes.hpp"

namespace evo::sim {
namespace {

using ::testing::HasSubstr;

// A Monte Carlo bound: z standard errors of the difference between our estimate from
// `samples` points and Table II's own estimate from about 1e9 points, plus Table II's
// rounding to 4 decimals. z = 5: a correct implementation fails with probability < 1e-6.
double table_bound(double p, double samples) {
  constexpr double kZ = 5.0;
  return kZ * std::sqrt(p * (1.0 - p) * (1.0 / samples + 1.0 / kPaper5TableIISamples)) + 0.5e-4;
}

std::unique_ptr<const algorithms::Problem> toy(int dimension) {
  proto::ProblemSpec spec = test::spec_named("uf.toy");
  spec.mutable_uf_toy()->set_dimension(dimension);
  return builtin_problems().make(spec);
}

proto::Genome u2(const std::vector<double>& coefficients) {
  proto::Genome genome;
  proto::Polynomial& polynomial = *genome.mutable_utility()->add_polynomials();
  for (std::size_t i = 0; i < coefficients.size(); ++i) {
    proto::PolynomialTerm& term = *polynomial.add_terms();
    term.set_coefficient(coefficients[i]);
    term.add_exponents(static_cast<std::uint32_t>(i));
  }
  return genome;
}

TEST(UfToy, CorrectMeansA0NegativeAndSumPositive) {
  const double correct[] = {-0.5, 0.2, 0.4};
  const double negative_sum[] = {-0.5, 0.2, 0.2};
  const double positive_a0[] = {0.1, 0.2, 0.4};
  EXPECT_TRUE(toy_correct(correct, 3));
  EXPECT_FALSE(toy_correct(negative_sum, 3));
  EXPECT_FALSE(toy_correct(positive_a0, 3));
  EXPECT_FALSE(toy_correct(correct, 1));  // D = 1: a0 < 0 and a0 > 0 cannot both hold
}

TEST(UfToy, I2IsOneEighth) {
  // Fig. 5: the triangle a0 in [-L, 0], a1 > -a0 is 1/8 of the square.
  constexpr std::uint64_t kSamples = 1u << 22;
  const ToyEstimate estimate = estimate_toy_fraction(2, kSamples, 1);
  const double p = 0.125;
  EXPECT_NEAR(estimate.fraction(), p, 5.0 * std::sqrt(p * (1.0 - p) / kSamples));
}

TEST(UfToy, MatchesTableII) {
  constexpr std::uint64_t kSamples = 1u << 20;
  for (const auto& [dimension, table] : kPaper5TableII) {
    const ToyEstimate estimate = estimate_toy_fraction(dimension, kSamples, 100 + dimension);
    EXPECT_EQ(estimate.samples, kSamples);
    EXPECT_NEAR(estimate.fraction(), table, table_bound(table, kSamples)) << "D = " << dimension;
  }
  // I_3 = 7/48 exactly: a0 = -t, t uniform in [0, 1] (probability 1/2), and the triangular
  // a1 + a2 on [-2, 2] exceeds t with probability (2 - t)^2 / 8.
  EXPECT_NEAR(kPaper5TableII[1].second, 7.0 / 48.0, 0.5e-4);
}

TEST(UfToy, EvaluatesDecisions) {
  const auto problem = toy(3);
  EXPECT_EQ(problem->name(), "uf.toy");
  const algorithms::Evaluation correct = problem->evaluate(u2({-0.5, 0.2, 0.4}), 0);
  EXPECT_DOUBLE_EQ(correct.fitness, 2.0);
  EXPECT_DOUBLE_EQ(correct.measures.at("correct"), 1.0);
  EXPECT_DOUBLE_EQ(correct.measures.at("u2_at_0"), -0.5);
  EXPECT_DOUBLE_EQ(correct.measures.at("u2_at_1"), 0.1);
  // Turns in the open (U2(0) > 0) but also turns at obstacles: one right decision.
  EXPECT_DOUBLE_EQ(problem->evaluate(u2({0.5, 0.2, 0.4}), 0).fitness, 1.0);
  EXPECT_DOUBLE_EQ(problem->evaluate(u2({0.5, -0.9, 0.1}), 0).fitness, 0.0);
  // Terms may repeat or be missing (M2-M6 genomes): U2(0) and U2(1) still decide.
  proto::Genome sparse = u2({-0.5});
  proto::PolynomialTerm& cubic = *sparse.mutable_utility()->mutable_polynomials(0)->add_terms();
  cubic.set_coefficient(0.3);
  cubic.add_exponents(2);
  *sparse.mutable_utility()->mutable_polynomials(0)->add_terms() = cubic;
  EXPECT_DOUBLE_EQ(problem->evaluate(sparse, 0).fitness, 2.0);  // -0.5 + 0.3 + 0.3 > 0

  proto::Genome nan = u2({-0.5, std::nan(""), 0.4});
  const algorithms::Evaluation invalid = problem->evaluate(nan, 0);
  EXPECT_DOUBLE_EQ(invalid.fitness, 0.0);
  EXPECT_DOUBLE_EQ(invalid.measures.at("non_finite"), 1.0);
}

TEST(UfToy, RejectsGenomesThatDoNotFit) {
  const auto problem = toy(3);
  const auto message = [&](const proto::Genome& genome) {
    try {
      problem->evaluate(genome, 0);
    } catch (const InvalidInput& error) {
      return std::string(error.what());
    }
    return std::string("(no InvalidInput)");
  };
  EXPECT_EQ(message(test::real_genome({1.0})), "uf.toy: genome: expected a utility genome");
  EXPECT_EQ(message(u2({-0.5, 0.2, 0.4, 0.1})),
            "uf.toy: genome.utility.polynomials[0].terms[3].exponents: degree 3 is above 2");
  proto::Genome two = u2({1.0});
  two.mutable_utility()->add_polynomials();
  EXPECT_THAT(message(two), HasSubstr("has 2 polynomials, expected 1"));
  proto::ProblemSpec spec = test::spec_named("uf.toy");
  spec.mutable_uf_toy()->set_dimension(0);
  EXPECT_THAT([&] { builtin_problems().make(spec); },
              ::testing::ThrowsMessage<InvalidInput>(
                  HasSubstr("problem.uf_toy.dimension: 0 is outside [1, 257]")));
  spec.mutable_uf_toy()->set_dimension(3);
  (*spec.mutable_params())["degree"] = 3;  // the old form
  EXPECT_THAT([&] { builtin_problems().make(spec); },
              ::testing::ThrowsMessage<InvalidInput>(
                  HasSubstr("problem.params[\"degree\"]: problem uf.toy takes typed parameters")));
}

// The genome path: random SUF genomes of uf.toy's own schema, scored by uf.toy, are correct
// in the fraction I_D of Table II.
TEST(UfToy, RandomSufGenomesAreCorrectInTheFractionOfTableII) {
  constexpr int kSamples = 40000;
  for (const int dimension : {2, 11, 214}) {
    const auto problem = toy(dimension);
    const proto::GenomeSchema schema = problem->schema();
    EXPECT_EQ(schema.utility().degree(), static_cast<std::uint32_t>(dimension - 1));
    const auto representation =
        algorithms::make_representation(schema, proto::VariationSpec());
    algorithms::Rng rng(static_cast<std::uint64_t>(dimension));
    int correct = 0;
    for (int i = 0; i < kSamples; ++i) {
      const proto::Genome genome = representation->random_genome(rng);
      if (problem->evaluate(genome, 0).fitness == 2.0) ++correct;
    }
    double table = 0.0;
    for (const auto& [d, value] : kPaper5TableII) {
      if (d == static_cast<std::uint32_t>(dimension)) table = value;
    }
    EXPECT_NEAR(static_cast<double>(correct) / kSamples, table, table_bound(table, kSamples))
        << "D = " << dimension;
  }
}

}  // namespace
}  // namespace evo::sim
