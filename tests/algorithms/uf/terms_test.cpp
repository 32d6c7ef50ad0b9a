#include "algorithms/uf/terms.hpp"

#include <gtest/gtest.h>

#include <set>
#include <vector>

#include "algorithms/uf/utility_set.hpp"

namespace evo::algorithms::uf {
namespace {

proto::PolynomialTerm term(double coefficient, const Exponents& exponents) {
  proto::PolynomialTerm out;
  out.set_coefficient(coefficient);
  out.mutable_exponents()->Add(exponents.begin(), exponents.end());
  return out;
}

Exponents exponents_of(const proto::PolynomialTerm& t) {
  return {t.exponents().begin(), t.exponents().end()};
}

TEST(UfTerms, CompleteSetFollowsPaperIVEquationOneOrder) {
  // U(s1, x1) = a00 + a10 s1 + a01 x1 + a20 s1^2 + a11 s1 x1 + a02 x1^2
  const std::vector<Exponents> expected = {{0, 0}, {1, 0}, {0, 1}, {2, 0}, {1, 1}, {0, 2}};
  EXPECT_EQ(complete_exponents(2, 2), expected);
}

TEST(UfTerms, CompleteSetIsEveryExponentVectorOnce) {
  for (std::uint32_t n = 0; n <= 7; ++n) {
    for (std::uint32_t d = 0; d <= 4; ++d) {
      const std::vector<Exponents> all = complete_exponents(n, d);
      EXPECT_EQ(all.size(), complete_term_count(n, d)) << n << " variables, degree " << d;
      const std::set<Exponents> unique(all.begin(), all.end());
      EXPECT_EQ(unique.size(), all.size());
      std::uint32_t previous_degree = 0;
      for (const Exponents& e : all) {
        ASSERT_EQ(e.size(), n);
        std::uint32_t sum = 0;
        for (const std::uint32_t k : e) sum += k;
        EXPECT_LE(sum, d);
        EXPECT_GE(sum, previous_degree);  // graded
        previous_degree = sum;
      }
    }
  }
}

TEST(UfTerms, RandomTermComesFromTheCompleteSetWithACoefficientInRange) {
  const std::vector<Exponents> complete = complete_exponents(3, 2);
  const std::set<Exponents> allowed(complete.begin(), complete.end());
  Rng rng(5);
  std::set<Exponents> drawn;
  for (int i = 0; i < 2000; ++i) {
    const proto::PolynomialTerm t = random_term(complete, 2.5, rng);
    EXPECT_GE(t.coefficient(), -2.5);
    EXPECT_LT(t.coefficient(), 2.5);
    EXPECT_EQ(allowed.count(exponents_of(t)), 1u);
    drawn.insert(exponents_of(t));
  }
  EXPECT_EQ(drawn, allowed);  // 10 vectors, 2000 draws: every one appears
}

TEST(UfTerms, FusingMergesExactlyTheDuplicates) {
  proto::Polynomial polynomial;
  *polynomial.add_terms() = term(1.0, {1, 0});
  *polynomial.add_terms() = term(2.0, {0, 1});
  *polynomial.add_terms() = term(3.0, {1, 0});
  *polynomial.add_terms() = term(4.0, {1, 1});
  *polynomial.add_terms() = term(5.0, {0, 1});
  *polynomial.add_terms() = term(6.0, {1, 0});
  *polynomial.add_terms() = term(7.0, {0, 0});
  proto::UtilityGenome before;
  *before.add_polynomials() = polynomial;

  EXPECT_EQ(fuse_duplicates(polynomial), 3u);
  ASSERT_EQ(polynomial.terms_size(), 4);
  EXPECT_EQ(exponents_of(polynomial.terms(0)), (Exponents{1, 0}));
  EXPECT_DOUBLE_EQ(polynomial.terms(0).coefficient(), 10.0);  // 1 + 3 + 6
  EXPECT_EQ(exponents_of(polynomial.terms(1)), (Exponents{0, 1}));
  EXPECT_DOUBLE_EQ(polynomial.terms(1).coefficient(), 7.0);  // 2 + 5
  EXPECT_EQ(exponents_of(polynomial.terms(2)), (Exponents{1, 1}));
  EXPECT_DOUBLE_EQ(polynomial.terms(2).coefficient(), 4.0);
  EXPECT_EQ(exponents_of(polynomial.terms(3)), (Exponents{0, 0}));
  EXPECT_DOUBLE_EQ(polynomial.terms(3).coefficient(), 7.0);

  // The same function: fusing is an algebraic identity.
  proto::UtilityGenome after;
  *after.add_polynomials() = polynomial;
  const UtilitySet original(before, {2});
  const UtilitySet fused(after, {2});
  const double at[] = {0.7, -1.3};
  EXPECT_NEAR(fused.evaluate(0, at), original.evaluate(0, at), 1e-12);

  // Nothing left to fuse: unchanged.
  const proto::Polynomial unique = polynomial;
  EXPECT_EQ(fuse_duplicates(polynomial), 0u);
  EXPECT_EQ(polynomial.SerializeAsString(), unique.SerializeAsString());
}

TEST(UfTerms, TotalDegreeSumsTheExponents) {
  EXPECT_EQ(total_degree(term(1.0, {2, 0, 3})), 5u);
  EXPECT_EQ(total_degree(term(1.0, {})), 0u);
}

}  // namespace
}  // namespace evo::algorithms::uf
