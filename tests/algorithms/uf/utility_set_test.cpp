#include "algorithms/uf/utility_set.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "algorithms/contracts.hpp"

namespace evo::algorithms::uf {
namespace {

using ::testing::HasSubstr;

void add_term(proto::Polynomial& polynomial, double coefficient,
              const std::vector<std::uint32_t>& exponents) {
  proto::PolynomialTerm& term = *polynomial.add_terms();
  term.set_coefficient(coefficient);
  for (const std::uint32_t e : exponents) term.add_exponents(e);
}

std::string message_of(const proto::UtilityGenome& genome,
                       const std::vector<std::uint32_t>& variables) {
  try {
    UtilitySet set(genome, variables);
  } catch (const InvalidInput& error) {
    return error.what();
  }
  return "(no InvalidInput)";
}

TEST(UtilitySet, CompleteTermCountIsTheBinomialCoefficient) {
  EXPECT_EQ(complete_term_count(2, 2), 6u);   // Paper IV eq. (1): a00 ... a02
  EXPECT_EQ(complete_term_count(6, 3), 84u);  // Paper V eq. (8)
  EXPECT_EQ(complete_term_count(7, 3), 120u);
  EXPECT_EQ(complete_term_count(2, 3), 10u);
  EXPECT_EQ(complete_term_count(4, 1), 5u);
  EXPECT_EQ(complete_term_count(0, 5), 1u);
  EXPECT_EQ(complete_term_count(5, 0), 1u);
  EXPECT_EQ(complete_term_count(1000, 64), std::numeric_limits<std::uint64_t>::max());
}

TEST(UtilitySet, EvaluatesHandComputedPolynomials) {
  proto::UtilityGenome genome;
  // U0(s1, x1) = 1 + 2 s1 - 3 x1 + 0.5 s1^2 + s1 x1 - x1^2 (Paper IV eq. (1) with numbers).
  proto::Polynomial& u0 = *genome.add_polynomials();
  add_term(u0, 1.0, {0, 0});
  add_term(u0, 2.0, {1, 0});
  add_term(u0, -3.0, {0, 1});
  add_term(u0, 0.5, {2, 0});
  add_term(u0, 1.0, {1, 1});
  add_term(u0, -1.0, {0, 2});
  // U1(x, y, z) = 2 x y^2 z^3 - 4.
  proto::Polynomial& u1 = *genome.add_polynomials();
  add_term(u1, 2.0, {1, 2, 3});
  add_term(u1, -4.0, {0, 0, 0});
  // U2() = 0.25, a polynomial of no variables.
  add_term(*genome.add_polynomials(), 0.25, {});
  const UtilitySet set(genome, {2, 3, 0});
  ASSERT_EQ(set.size(), 3u);
  EXPECT_EQ(set.variables(1), 3u);
  EXPECT_EQ(set.terms(0), 6u);
  EXPECT_EQ(set.terms(1), 2u);
  EXPECT_TRUE(set.finite());

  const double at_u0[] = {2.0, 3.0};
  // 1 + 4 - 9 + 2 + 6 - 9 = -5
  EXPECT_DOUBLE_EQ(set.evaluate(0, at_u0), -5.0);
  const double at_u1[] = {1.5, -2.0, 0.5};
  // 2 * 1.5 * 4 * 0.125 - 4 = -2.5
  EXPECT_DOUBLE_EQ(set.evaluate(1, at_u1), -2.5);
  EXPECT_DOUBLE_EQ(set.evaluate(2, nullptr), 0.25);
}

TEST(UtilitySet, ZeroToTheZeroIsOne) {
  proto::UtilityGenome genome;
  add_term(*genome.add_polynomials(), -0.75, {0});
  add_term(*genome.mutable_polynomials(0), 2.0, {3});
  const UtilitySet set(genome, {1});
  const double zero[] = {0.0};
  const double one[] = {1.0};
  EXPECT_DOUBLE_EQ(set.evaluate(0, zero), -0.75);
  EXPECT_DOUBLE_EQ(set.evaluate(0, one), 1.25);
}

TEST(UtilitySet, EmptyPolynomialIsZero) {
  proto::UtilityGenome genome;
  genome.add_polynomials();
  const UtilitySet set(genome, {2});
  const double values[] = {1.0, 2.0};
  EXPECT_EQ(set.terms(0), 0u);
  EXPECT_DOUBLE_EQ(set.evaluate(0, values), 0.0);
}

TEST(UtilitySet, FiniteIsFalseForANanCoefficient) {
  proto::UtilityGenome genome;
  add_term(*genome.add_polynomials(), 1.0, {1});
  add_term(*genome.add_polynomials(), std::nan(""), {0});
  EXPECT_FALSE(UtilitySet(genome, {1, 1}).finite());
}

TEST(UtilitySet, RejectsAGenomeThatDoesNotFit) {
  proto::UtilityGenome genome;
  add_term(*genome.add_polynomials(), 1.0, {1, 0});
  EXPECT_THAT(message_of(genome, {2, 1}), HasSubstr("has 1 polynomials, expected 2"));
  EXPECT_THAT(message_of(genome, {3}),
              HasSubstr("polynomial 0 term 0 has 2 exponents, expected 3"));
  proto::UtilityGenome huge;
  add_term(*huge.add_polynomials(), 1.0, {4000000000u});
  EXPECT_THAT(message_of(huge, {1}), HasSubstr("exponent 0 is 4000000000, above 256"));
}

}  // namespace
}  // namespace evo::algorithms::uf
