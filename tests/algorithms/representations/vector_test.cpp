#include "tests/invalid_input.hpp"
#include "algorithms/representations/vector.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "algorithms/contracts.hpp"
#include "tests/algorithms/test_support.hpp"

namespace evo::algorithms {
namespace {

using ::testing::StartsWith;
using testing::genes;
using testing::int_schema;
using testing::real_genome;
using testing::real_schema;

proto::VectorVariationSpec variation(proto::VectorVariationSpec::Crossover crossover,
                                     proto::VectorVariationSpec::Mutation mutation) {
  proto::VectorVariationSpec spec;
  spec.set_crossover(crossover);
  spec.set_mutation(mutation);
  return spec;
}

using test_support::message_of;

TEST(VectorRepresentation, DefaultsAreThePaper1Constants) {
  VectorRepresentation rep(real_schema(10, 0, 1), {});
  EXPECT_EQ(rep.gene_fraction(), kPaper1GeneFraction);
  EXPECT_EQ(rep.creep_range(), kPaper1CreepRange);
  EXPECT_EQ(rep.gaussian_sigma(), kDefaultGaussianSigma);
  EXPECT_DOUBLE_EQ(rep.gene_probability(), 0.1);  // 1/n
}

TEST(VectorRepresentation, RandomGenomesLieInTheBounds) {
  VectorRepresentation real(real_schema(50, -2, 3), {});
  VectorRepresentation integer(int_schema(50, 0.5, 4.5), {});
  Rng rng(1);
  for (int round = 0; round < 20; ++round) {
    for (const double x : genes(real.random_genome(rng))) {
      ASSERT_GE(x, -2.0);
      ASSERT_LE(x, 3.0);
    }
    const proto::Genome genome = integer.random_genome(rng);
    ASSERT_TRUE(genome.has_integer());
    for (const double x : genes(genome)) {
      ASSERT_GE(x, 1.0);  // ceil(0.5)
      ASSERT_LE(x, 4.0);  // floor(4.5)
    }
  }
}

TEST(VectorRepresentation, DifferenceChildIsParentPlusOrMinusTheDifference) {
  VectorRepresentation rep(real_schema(200, -10, 10),
                           variation(proto::VectorVariationSpec::DIFFERENCE,
                                     proto::VectorVariationSpec::CREEP));
  const proto::Genome p1 = real_genome(std::vector<double>(200, 2.0));
  const proto::Genome p2 = real_genome(std::vector<double>(200, 1.5));
  Rng rng(2);
  const auto [c1, c2] = rep.crossover(p1, p2, rng);
  int plus = 0;
  for (const double x : genes(c1)) {
    ASSERT_TRUE(x == 2.5 || x == 1.5) << x;  // 2 + alpha * 0.5
    plus += x == 2.5;
  }
  for (const double x : genes(c2)) ASSERT_TRUE(x == 2.0 || x == 1.0) << x;  // 1.5 +- 0.5
  EXPECT_GT(plus, 60);   // alpha = +1 about half the time
  EXPECT_LT(plus, 140);
}

TEST(VectorRepresentation, DifferenceIsClampedToTheBounds) {
  VectorRepresentation rep(real_schema(100, 0, 10), {});
  const proto::Genome p1 = real_genome(std::vector<double>(100, 9.0));
  const proto::Genome p2 = real_genome(std::vector<double>(100, 1.0));
  Rng rng(3);
  const auto [c1, c2] = rep.crossover(p1, p2, rng);
  for (const double x : genes(c1)) ASSERT_TRUE(x == 10.0 || x == 1.0) << x;  // 17 clamps to 10
  for (const double x : genes(c2)) ASSERT_TRUE(x == 9.0 || x == 0.0) << x;   // -7 clamps to 0
}

TEST(VectorRepresentation, IntegerGenesStayIntegersInTheirBounds) {
  VectorRepresentation rep(int_schema(126, 0, 255), {});
  Rng rng(4);
  proto::Genome a = rep.random_genome(rng);
  const proto::Genome b = rep.random_genome(rng);
  for (int round = 0; round < 50; ++round) {
    auto children = rep.crossover(a, b, rng);
    rep.mutate(children.first, rng);
    EXPECT_NO_THROW(rep.validate(children.first));
    a = children.first;
  }
}

TEST(VectorRepresentation, CreepChangesAtMostTheGeneFractionByAtMostTheRange) {
  VectorRepresentation rep(real_schema(100, 0, 100), {});
  Rng rng(5);
  for (int round = 0; round < 100; ++round) {
    proto::Genome genome = real_genome(std::vector<double>(100, 50.0));
    rep.mutate(genome, rng);
    int changed = 0;
    for (const double x : genes(genome)) {
      if (x == 50.0) continue;
      ++changed;
      ASSERT_LE(std::abs(x - 50.0), 2 * 0.33 * 100);  // a gene drawn twice moves twice
    }
    ASSERT_GE(changed, 1);
    ASSERT_LE(changed, 20);  // 20% of 100 draws, with repeats
  }
}

TEST(VectorRepresentation, CreepStepRespectsACustomRange) {
  proto::VectorVariationSpec spec;
  spec.set_gene_fraction(0.01);  // one gene per mutation
  spec.set_creep_range(0.06);    // Paper I delay genes
  VectorRepresentation rep(real_schema(100, 0, 100), spec);
  Rng rng(6);
  double largest = 0.0;
  for (int round = 0; round < 500; ++round) {
    proto::Genome genome = real_genome(std::vector<double>(100, 50.0));
    rep.mutate(genome, rng);
    for (const double x : genes(genome)) largest = std::max(largest, std::abs(x - 50.0));
  }
  EXPECT_LE(largest, 6.0);
  EXPECT_GT(largest, 5.0);  // the whole range is used
}

TEST(VectorRepresentation, CreepRangePatternLimitsEachGeneTypeToItsOwnFraction) {
  // Paper I's layout in miniature: per state 2 "servo" genes, a speed and a delay gene.
  proto::VectorVariationSpec spec;
  for (const double fraction : {0.33, 0.33, 0.33, 0.06}) spec.add_creep_range_pattern(fraction);
  spec.set_gene_fraction(0.05);  // 1 of 20 genes per mutation: no gene moves twice
  VectorRepresentation rep(real_schema(20, 0, 200), spec);
  EXPECT_DOUBLE_EQ(rep.creep_range(7), 0.06);
  EXPECT_DOUBLE_EQ(rep.creep_range(8), 0.33);
  Rng rng(7);
  double largest_delay = 0.0;
  double largest_other = 0.0;
  for (int round = 0; round < 2000; ++round) {
    proto::Genome genome = real_genome(std::vector<double>(20, 100.0));
    rep.mutate(genome, rng);
    const std::vector<double> x = genes(genome);
    for (std::size_t i = 0; i < x.size(); ++i) {
      double& largest = i % 4 == 3 ? largest_delay : largest_other;
      largest = std::max(largest, std::abs(x[i] - 100.0));
    }
  }
  EXPECT_LE(largest_delay, 0.06 * 200);
  EXPECT_GT(largest_delay, 0.05 * 200);
  EXPECT_LE(largest_other, 0.33 * 200);
  EXPECT_GT(largest_other, 0.30 * 200);
}

TEST(VectorRepresentation, CreepRangePatternMustDivideTheGenome) {
  proto::VectorVariationSpec spec;
  for (const double fraction : {0.33, 0.33, 0.06}) spec.add_creep_range_pattern(fraction);
  EXPECT_EQ(message_of([&] { VectorRepresentation(real_schema(4, 0, 1), spec); }),
            "demes.variation.vector.creep_range_pattern: has 3 values, which does not divide "
            "the 4 genes");
  spec.set_creep_range_pattern(2, 0.0);
  EXPECT_THAT(message_of([&] { VectorRepresentation(real_schema(6, 0, 1), spec); }),
              StartsWith("demes.variation.vector.creep_range_pattern: value 2 is 0"));
}

TEST(VectorRepresentation, GaussianChangesOneGeneOnAverage) {
  VectorRepresentation rep(real_schema(20, -1000, 1000),
                           variation(proto::VectorVariationSpec::NO_CROSSOVER,
                                     proto::VectorVariationSpec::GAUSSIAN));
  Rng rng(7);
  int changed = 0;
  constexpr int kRounds = 2000;
  for (int round = 0; round < kRounds; ++round) {
    proto::Genome genome = real_genome(std::vector<double>(20, 0.0));
    rep.mutate(genome, rng);
    for (const double x : genes(genome)) changed += x != 0.0;
  }
  EXPECT_NEAR(static_cast<double>(changed) / kRounds, 1.0, 0.1);  // probability 1/n per gene
}

TEST(VectorRepresentation, UniformResetRedrawsInTheBounds) {
  proto::VectorVariationSpec spec = variation(proto::VectorVariationSpec::NO_CROSSOVER,
                                              proto::VectorVariationSpec::UNIFORM_RESET);
  spec.set_gene_probability(1.0);
  VectorRepresentation rep(real_schema(10, 3, 4), spec);
  Rng rng(8);
  proto::Genome genome = real_genome(std::vector<double>(10, 3.0));
  rep.mutate(genome, rng);
  for (const double x : genes(genome)) {
    EXPECT_GT(x, 3.0);
    EXPECT_LT(x, 4.0);
  }
}

TEST(VectorRepresentation, OnePointSwapsATail) {
  VectorRepresentation rep(real_schema(10, 0, 1),
                           variation(proto::VectorVariationSpec::ONE_POINT,
                                     proto::VectorVariationSpec::CREEP));
  Rng rng(9);
  for (int round = 0; round < 50; ++round) {
    const auto [c1, c2] = rep.crossover(real_genome(std::vector<double>(10, 0.0)),
                                        real_genome(std::vector<double>(10, 1.0)), rng);
    const std::vector<double> x = genes(c1);
    ASSERT_EQ(x.front(), 0.0);
    ASSERT_EQ(x.back(), 1.0);
    ASSERT_TRUE(std::is_sorted(x.begin(), x.end()));  // 0...0 1...1
  }
}

TEST(VectorRepresentation, TwoPointSwapsOneSegment) {
  VectorRepresentation rep(real_schema(10, 0, 1),
                           variation(proto::VectorVariationSpec::TWO_POINT,
                                     proto::VectorVariationSpec::CREEP));
  Rng rng(10);
  for (int round = 0; round < 50; ++round) {
    const auto [c1, c2] = rep.crossover(real_genome(std::vector<double>(10, 0.0)),
                                        real_genome(std::vector<double>(10, 1.0)), rng);
    const std::vector<double> x = genes(c1);
    int switches = 0;
    for (std::size_t i = 1; i < x.size(); ++i) switches += x[i] != x[i - 1];
    ASSERT_LE(switches, 2);
    ASSERT_GE(std::count(x.begin(), x.end(), 1.0), 1);  // a non-empty segment
    const std::vector<double> y = genes(c2);
    for (std::size_t i = 0; i < x.size(); ++i) ASSERT_EQ(x[i] + y[i], 1.0);
  }
}

TEST(VectorRepresentation, UniformCrossoverGivesComplementaryChildren) {
  VectorRepresentation rep(real_schema(40, 0, 1),
                           variation(proto::VectorVariationSpec::UNIFORM,
                                     proto::VectorVariationSpec::CREEP));
  Rng rng(11);
  const auto [c1, c2] = rep.crossover(real_genome(std::vector<double>(40, 0.0)),
                                      real_genome(std::vector<double>(40, 1.0)), rng);
  const std::vector<double> x = genes(c1);
  const std::vector<double> y = genes(c2);
  for (std::size_t i = 0; i < x.size(); ++i) ASSERT_EQ(x[i] + y[i], 1.0);
  EXPECT_GT(std::count(x.begin(), x.end(), 1.0), 5);
  EXPECT_LT(std::count(x.begin(), x.end(), 1.0), 35);
}

TEST(VectorRepresentation, NoCrossoverCopiesTheParents) {
  VectorRepresentation rep(real_schema(3, 0, 10),
                           variation(proto::VectorVariationSpec::NO_CROSSOVER,
                                     proto::VectorVariationSpec::CREEP));
  Rng rng(12);
  const auto [c1, c2] = rep.crossover(real_genome({1, 2, 3}), real_genome({4, 5, 6}), rng);
  EXPECT_EQ(genes(c1), (std::vector<double>{1, 2, 3}));
  EXPECT_EQ(genes(c2), (std::vector<double>{4, 5, 6}));
}

TEST(VectorRepresentation, ValidateNamesTheGeneAndValue) {
  VectorRepresentation rep(real_schema(3, 0, 10), {});
  EXPECT_NO_THROW(rep.validate(real_genome({0, 5, 10})));
  EXPECT_EQ(message_of([&] { rep.validate(real_genome({0, 5, 11})); }),
            "genome: gene 2 is 11, outside its bounds [0, 10]");
  EXPECT_EQ(message_of([&] { rep.validate(real_genome({0, 5})); }),
            "genome: has 2 genes, the schema 3");
  EXPECT_EQ(message_of([&] { rep.validate(proto::Genome{}); }), "genome: expected a real vector");
  EXPECT_THAT(message_of([&] { rep.validate(real_genome({0, NAN, 1})); }),
              StartsWith("genome: gene 1 is nan"));
}

TEST(VectorRepresentation, DiversityIsTheMeanStdOverTheRange) {
  VectorRepresentation rep(real_schema(2, 0, 10), {});
  const proto::Genome a = real_genome({0, 5});
  const proto::Genome b = real_genome({10, 5});
  EXPECT_DOUBLE_EQ(rep.diversity({&a, &b}), 0.25);  // gene 0: std 5 / 10; gene 1: 0
  EXPECT_DOUBLE_EQ(rep.diversity({&a, &a}), 0.0);
  EXPECT_DOUBLE_EQ(rep.diversity({&a}), 0.0);
}

TEST(VectorRepresentation, BadVariationNamesTheField) {
  proto::VectorVariationSpec spec;
  spec.set_gene_fraction(1.5);
  EXPECT_THAT(message_of([&] { VectorRepresentation(real_schema(3, 0, 1), spec); }),
              StartsWith("demes.variation.vector.gene_fraction: "));
  spec = {};
  spec.set_creep_range(-0.1);
  EXPECT_THAT(message_of([&] { VectorRepresentation(real_schema(3, 0, 1), spec); }),
              StartsWith("demes.variation.vector.creep_range: "));
  spec = {};
  spec.set_gaussian_sigma(-1);
  EXPECT_THAT(message_of([&] { VectorRepresentation(real_schema(3, 0, 1), spec); }),
              StartsWith("demes.variation.vector.gaussian_sigma: "));
}

TEST(VectorRepresentation, BadSchemaIsRejected) {
  proto::GenomeSchema schema = real_schema(3, 0, 1);
  schema.set_upper(1, -1);
  EXPECT_THAT(message_of([&] { VectorRepresentation(schema, {}); }),
              StartsWith("schema.lower: gene 1 has bounds [0, -1]"));
  EXPECT_THAT(message_of([&] { VectorRepresentation(int_schema(2, 0.2, 0.8), {}); }),
              StartsWith("schema.lower: integer gene 0"));
  EXPECT_THAT(message_of([&] { VectorRepresentation(proto::GenomeSchema{}, {}); }),
              StartsWith("schema.lower: "));
}

TEST(VectorRepresentation, SameRngStateGivesTheSameChildren) {
  VectorRepresentation rep(real_schema(30, -5, 5), {});
  Rng a(13);
  Rng b(13);
  const proto::Genome p1 = rep.random_genome(a);
  const proto::Genome p2 = rep.random_genome(a);
  rep.random_genome(b);
  rep.random_genome(b);
  auto first = rep.crossover(p1, p2, a);
  auto second = rep.crossover(p1, p2, b);
  rep.mutate(first.first, a);
  rep.mutate(second.first, b);
  EXPECT_EQ(first.first.SerializeAsString(), second.first.SerializeAsString());
  EXPECT_EQ(first.second.SerializeAsString(), second.second.SerializeAsString());
}

}  // namespace
}  // namespace evo::algorithms
