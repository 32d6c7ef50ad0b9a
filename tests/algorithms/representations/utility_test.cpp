#include "tests/invalid_input.hpp"
#include "algorithms/representations/utility.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "algorithms/contracts.hpp"
#include "algorithms/island_model.hpp"
#include "algorithms/uf/utility_set.hpp"
#include "tests/algorithms/test_support.hpp"

namespace evo::algorithms {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;
using Method = proto::UtilityVariationSpec::Method;

proto::GenomeSchema utility_schema(const std::vector<std::uint32_t>& variables,
                                   std::uint32_t degree, double range = 0.0) {
  proto::GenomeSchema schema;
  schema.set_kind(proto::GenomeSchema::UTILITY);
  for (const std::uint32_t n : variables) schema.mutable_utility()->add_variables(n);
  schema.mutable_utility()->set_degree(degree);
  schema.mutable_utility()->set_coefficient_range(range);
  return schema;
}

proto::UtilityVariationSpec method(Method m) {
  proto::UtilityVariationSpec spec;
  spec.set_method(m);
  return spec;
}

// Paper V's three utilities U1(s1..s5, p1), U2(s1..s5, p1, x1), U3(p1, x2), degree 3.
const std::vector<std::uint32_t> kPaper5Variables = {6, 7, 2};

using test_support::message_of;

uf::Exponents exponents_of(const proto::PolynomialTerm& term) {
  return {term.exponents().begin(), term.exponents().end()};
}

std::multiset<uf::Exponents> exponent_multiset(const proto::Polynomial& polynomial) {
  std::multiset<uf::Exponents> out;
  for (const auto& term : polynomial.terms()) out.insert(exponents_of(term));
  return out;
}

bool has_duplicates(const proto::Polynomial& polynomial) {
  const auto all = exponent_multiset(polynomial);
  return std::set<uf::Exponents>(all.begin(), all.end()).size() != all.size();
}

std::size_t total_terms(const proto::Genome& genome) {
  std::size_t n = 0;
  for (const auto& polynomial : genome.utility().polynomials()) {
    n += static_cast<std::size_t>(polynomial.terms_size());
  }
  return n;
}

bool same(const proto::Genome& a, const proto::Genome& b) {
  return a.SerializeAsString() == b.SerializeAsString();
}

const std::vector<Method> kAllMethods = {
    proto::UtilityVariationSpec::SUF, proto::UtilityVariationSpec::M1,
    proto::UtilityVariationSpec::M2,  proto::UtilityVariationSpec::M3,
    proto::UtilityVariationSpec::M4,  proto::UtilityVariationSpec::M5,
    proto::UtilityVariationSpec::M6};

TEST(UtilityRepresentation, PaperIVCoefficientCounts) {
  // Five utilities of 4, 3, 3, 2 and 1 variables: n_c = 18, 44, 89, 160 for p = 1..4.
  const std::vector<std::uint64_t> expected = {18, 44, 89, 160};
  Rng rng(1);
  for (std::uint32_t p = 1; p <= 4; ++p) {
    const UtilityRepresentation representation(utility_schema({4, 3, 3, 2, 1}, p),
                                               method(proto::UtilityVariationSpec::SUF));
    const proto::Genome genome = representation.random_genome(rng);
    EXPECT_EQ(total_terms(genome), expected[p - 1]) << "p = " << p;
    EXPECT_EQ(representation.complete_terms(), expected[p - 1]);
  }
}

TEST(UtilityRepresentation, PaperVHas214Terms) {
  const UtilityRepresentation representation(utility_schema(kPaper5Variables, 3),
                                             method(proto::UtilityVariationSpec::SUF));
  Rng rng(2);
  const proto::Genome genome = representation.random_genome(rng);
  EXPECT_EQ(total_terms(genome), 214u);
  EXPECT_EQ(genome.utility().polynomials(0).terms_size(), 84);
  EXPECT_EQ(genome.utility().polynomials(1).terms_size(), 120);
  EXPECT_EQ(genome.utility().polynomials(2).terms_size(), 10);
  // The M1 start is complete as well.
  const UtilityRepresentation m1(utility_schema(kPaper5Variables, 3),
                                 method(proto::UtilityVariationSpec::M1));
  EXPECT_EQ(total_terms(m1.random_genome(rng)), 214u);
}

TEST(UtilityRepresentation, AMutationScaleSetToZeroNeverMutatesCoefficients) {
  proto::UtilityVariationSpec frozen = method(proto::UtilityVariationSpec::SUF);
  frozen.set_mutation_scale(0.0);
  const UtilityRepresentation rep(utility_schema(kPaper5Variables, 3), frozen);
  EXPECT_DOUBLE_EQ(rep.mutation_scale(), 0.0);
  Rng rng(5);
  const proto::Genome genome = rep.random_genome(rng);
  EXPECT_DOUBLE_EQ(rep.coefficient_rate(genome), 0.0);
  proto::Genome child = genome;
  rep.mutate(child, rng);
  EXPECT_EQ(child.SerializeAsString(), genome.SerializeAsString());
}

TEST(UtilityRepresentation, DefaultsFollowPaperV) {
  const UtilityRepresentation suf(utility_schema(kPaper5Variables, 3),
                                  method(proto::UtilityVariationSpec::SUF));
  EXPECT_DOUBLE_EQ(suf.mutation_scale(), 3.0);
  EXPECT_DOUBLE_EQ(suf.coefficient_sigma(), kDefaultCoefficientSigma);
  EXPECT_DOUBLE_EQ(suf.coefficient_range(), 1.0);
  Rng rng(3);
  const proto::Genome genome = suf.random_genome(rng);
  EXPECT_DOUBLE_EQ(suf.coefficient_rate(genome), 3.0 / 214.0);
  EXPECT_DOUBLE_EQ(suf.redraw_rate(genome), 0.0);
  for (const Method m : {proto::UtilityVariationSpec::M2, proto::UtilityVariationSpec::M6}) {
    const UtilityRepresentation modified(utility_schema(kPaper5Variables, 3, 2.0), method(m));
    EXPECT_DOUBLE_EQ(modified.mutation_scale(), 1.0);
    EXPECT_DOUBLE_EQ(modified.coefficient_range(), 2.0);
    const proto::Genome g = modified.random_genome(rng);
    const auto n_c = static_cast<double>(total_terms(g));
    EXPECT_DOUBLE_EQ(modified.coefficient_rate(g), 1.0 / n_c);
    EXPECT_DOUBLE_EQ(modified.redraw_rate(g),
                     m == proto::UtilityVariationSpec::M6 ? 1.0 / (5.0 * n_c) : 0.0);
  }
}

TEST(UtilityRepresentation, SufGenomesAreCompleteInTheCanonicalOrder) {
  const UtilityRepresentation representation(utility_schema({2, 3}, 2, 0.5),
                                             method(proto::UtilityVariationSpec::SUF));
  Rng rng(4);
  const proto::Genome genome = representation.random_genome(rng);
  for (int j = 0; j < 2; ++j) {
    const auto& complete = representation.complete_exponents(static_cast<std::size_t>(j));
    const proto::Polynomial& polynomial = genome.utility().polynomials(j);
    ASSERT_EQ(static_cast<std::size_t>(polynomial.terms_size()), complete.size());
    for (int t = 0; t < polynomial.terms_size(); ++t) {
      EXPECT_EQ(exponents_of(polynomial.terms(t)), complete[static_cast<std::size_t>(t)]);
      EXPECT_GE(polynomial.terms(t).coefficient(), -0.5);
      EXPECT_LT(polynomial.terms(t).coefficient(), 0.5);
    }
  }
}

TEST(UtilityRepresentation, M1GenomesAreCompleteAndUniqueInARandomOrder) {
  const UtilityRepresentation representation(utility_schema(kPaper5Variables, 3),
                                             method(proto::UtilityVariationSpec::M1));
  Rng rng(5);
  const proto::Genome genome = representation.random_genome(rng);
  bool reordered = false;
  for (int j = 0; j < 3; ++j) {
    const auto& complete = representation.complete_exponents(static_cast<std::size_t>(j));
    const proto::Polynomial& polynomial = genome.utility().polynomials(j);
    EXPECT_EQ(exponent_multiset(polynomial),
              std::multiset<uf::Exponents>(complete.begin(), complete.end()));
    for (int t = 0; t < polynomial.terms_size(); ++t) {
      if (exponents_of(polynomial.terms(t)) != complete[static_cast<std::size_t>(t)]) {
        reordered = true;
      }
    }
  }
  EXPECT_TRUE(reordered);
}

TEST(UtilityRepresentation, M2GenomesHaveOneToNtRandomTerms) {
  for (const Method m : {proto::UtilityVariationSpec::M2, proto::UtilityVariationSpec::M4,
                         proto::UtilityVariationSpec::M6}) {
    const UtilityRepresentation representation(utility_schema(kPaper5Variables, 3), method(m));
    Rng rng(6);
    std::vector<int> shortest(3, 1 << 30);
    std::vector<int> longest(3, 0);
    bool duplicates = false;
    for (int i = 0; i < 200; ++i) {
      const proto::Genome genome = representation.random_genome(rng);
      for (int j = 0; j < 3; ++j) {
        const proto::Polynomial& polynomial = genome.utility().polynomials(j);
        const auto n_t =
            static_cast<int>(representation.complete_exponents(static_cast<std::size_t>(j)).size());
        EXPECT_GE(polynomial.terms_size(), 1);
        EXPECT_LE(polynomial.terms_size(), n_t);
        shortest[static_cast<std::size_t>(j)] =
            std::min(shortest[static_cast<std::size_t>(j)], polynomial.terms_size());
        longest[static_cast<std::size_t>(j)] =
            std::max(longest[static_cast<std::size_t>(j)], polynomial.terms_size());
        duplicates = duplicates || has_duplicates(polynomial);
      }
    }
    // 200 uniform draws from [1, 84] and [1, 120] spread out; from [1, 10] they reach both ends.
    EXPECT_LT(shortest[0], 20);
    EXPECT_GT(longest[1], 100);
    EXPECT_EQ(shortest[2], 1);
    EXPECT_EQ(longest[2], 10);
    EXPECT_TRUE(duplicates);  // uniqueness is not enforced
  }
}

TEST(UtilityRepresentation, SufCrossoverSwapsWholePolynomials) {
  const UtilityRepresentation representation(utility_schema({4, 3, 3, 2, 1}, 2),
                                             method(proto::UtilityVariationSpec::SUF));
  Rng rng(7);
  const proto::Genome first = representation.random_genome(rng);
  const proto::Genome second = representation.random_genome(rng);
  std::set<int> cuts;
  for (int trial = 0; trial < 200; ++trial) {
    const auto [a, b] = representation.crossover(first, second, rng);
    int cut = -1;
    for (int j = 0; j < 5; ++j) {
      const std::string pa = a.utility().polynomials(j).SerializeAsString();
      const std::string pb = b.utility().polynomials(j).SerializeAsString();
      const std::string p1 = first.utility().polynomials(j).SerializeAsString();
      const std::string p2 = second.utility().polynomials(j).SerializeAsString();
      if (pa == p1) {
        EXPECT_EQ(pb, p2);
        EXPECT_EQ(cut, -1) << "a prefix of the first parent, then the second's suffix";
      } else {
        EXPECT_EQ(pa, p2);
        EXPECT_EQ(pb, p1);
        if (cut == -1) cut = j;
      }
    }
    EXPECT_GE(cut, 1);  // one point in [1, P - 1]: something is always swapped
    cuts.insert(cut);
  }
  EXPECT_EQ(cuts, (std::set<int>{1, 2, 3, 4}));
  representation.validate(first);
}

// Crosses `trials` pairs of random genomes (Rng(seed)) and calls check(p1, p2, c1, c2) for
// every polynomial of the parents and their children; the children must validate.
template <typename Check>
void cross_random_pairs(const UtilityRepresentation& representation, std::uint64_t seed,
                        int trials, Check check) {
  Rng rng(seed);
  for (int trial = 0; trial < trials; ++trial) {
    const proto::Genome first = representation.random_genome(rng);
    const proto::Genome second = representation.random_genome(rng);
    const auto [a, b] = representation.crossover(first, second, rng);
    for (int j = 0; j < first.utility().polynomials_size(); ++j) {
      check(first.utility().polynomials(j), second.utility().polynomials(j),
            a.utility().polynomials(j), b.utility().polynomials(j));
    }
    representation.validate(a);
    representation.validate(b);
  }
}

TEST(UtilityRepresentation, AlignedTwoPointCrossoverKeepsTermCountsAndSwapsOneSegment) {
  for (const Method m : {proto::UtilityVariationSpec::M1, proto::UtilityVariationSpec::M2}) {
    const UtilityRepresentation representation(utility_schema(kPaper5Variables, 3), method(m));
    EXPECT_EQ(representation.crossover_cuts(), proto::UtilityVariationSpec::ALIGNED);
    int exchanged = 0;
    const auto check = [&](const proto::Polynomial& p1, const proto::Polynomial& p2,
                           const proto::Polynomial& c1, const proto::Polynomial& c2) {
      ASSERT_EQ(c1.terms_size(), p1.terms_size());
      ASSERT_EQ(c2.terms_size(), p2.terms_size());
      // Term t of a child is its own parent's outside one run [c1, c2) and the other
      // parent's term t inside it; the run lies within the shorter parent.
      int from_other = 0;
      int last_swapped = -1;
      for (int t = 0; t < c1.terms_size(); ++t) {
        const std::string got = c1.terms(t).SerializeAsString();
        if (got == p1.terms(t).SerializeAsString()) continue;
        ASSERT_LT(t, p2.terms_size());
        EXPECT_EQ(got, p2.terms(t).SerializeAsString());
        EXPECT_EQ(c2.terms(t).SerializeAsString(), p1.terms(t).SerializeAsString());
        EXPECT_TRUE(last_swapped < 0 || last_swapped == t - 1) << "one contiguous segment";
        last_swapped = t;
        ++from_other;
      }
      if (from_other > 0) ++exchanged;
    };
    cross_random_pairs(representation, 8, 100, check);
    EXPECT_GT(exchanged, 200) << "of 300 polynomials";
  }
}

TEST(UtilityRepresentation, IndependentTwoPointCrossoverChangesLengthsAndConservesTerms) {
  for (const Method m : {proto::UtilityVariationSpec::M1, proto::UtilityVariationSpec::M2}) {
    proto::UtilityVariationSpec variation = method(m);
    variation.set_crossover_cuts(proto::UtilityVariationSpec::INDEPENDENT);
    const UtilityRepresentation representation(utility_schema(kPaper5Variables, 3), variation);
    int changed_length = 0;
    const auto check = [&](const proto::Polynomial& p1, const proto::Polynomial& p2,
                           const proto::Polynomial& c1, const proto::Polynomial& c2) {
      EXPECT_GE(c1.terms_size(), 1);
      EXPECT_GE(c2.terms_size(), 1);
      EXPECT_EQ(c1.terms_size() + c2.terms_size(), p1.terms_size() + p2.terms_size());
      // The children hold exactly the parents' terms (coefficients included).
      std::multiset<std::string> parents;
      std::multiset<std::string> children;
      for (const auto& t : p1.terms()) parents.insert(t.SerializeAsString());
      for (const auto& t : p2.terms()) parents.insert(t.SerializeAsString());
      for (const auto& t : c1.terms()) children.insert(t.SerializeAsString());
      for (const auto& t : c2.terms()) children.insert(t.SerializeAsString());
      EXPECT_EQ(children, parents);
      if (c1.terms_size() != p1.terms_size()) ++changed_length;
    };
    cross_random_pairs(representation, 8, 100, check);
    EXPECT_GT(changed_length, 100) << "of 300 polynomials";
  }
}

TEST(UtilityRepresentation, M1CrossoverMakesDuplicatesThatM3Fuses) {
  bool m1_duplicates = false;
  for (const Method m : {proto::UtilityVariationSpec::M1, proto::UtilityVariationSpec::M3,
                         proto::UtilityVariationSpec::M4}) {
    const UtilityRepresentation representation(utility_schema(kPaper5Variables, 3), method(m));
    Rng rng(9);
    for (int trial = 0; trial < 50; ++trial) {
      const proto::Genome first = representation.random_genome(rng);
      const proto::Genome second = representation.random_genome(rng);
      const auto [a, b] = representation.crossover(first, second, rng);
      double parent_sum = 0.0;
      double child_sum = 0.0;
      for (int j = 0; j < 3; ++j) {
        for (const auto* polynomial :
             {&first.utility().polynomials(j), &second.utility().polynomials(j)}) {
          for (const auto& t : polynomial->terms()) parent_sum += t.coefficient();
        }
        for (const auto* polynomial : {&a.utility().polynomials(j), &b.utility().polynomials(j)}) {
          for (const auto& t : polynomial->terms()) child_sum += t.coefficient();
          if (representation.fuses()) {
            EXPECT_FALSE(has_duplicates(*polynomial));
          } else if (has_duplicates(*polynomial)) {
            m1_duplicates = true;
          }
        }
      }
      EXPECT_NEAR(child_sum, parent_sum, 1e-9);  // c = c1 + c2 keeps every coefficient
      representation.validate(a);
      representation.validate(b);
    }
  }
  EXPECT_TRUE(m1_duplicates);
}

// The number of coefficient changes per mutation averages scale / N per term.
TEST(UtilityRepresentation, MutationRatesMatchPaperV) {
  for (const Method m : {proto::UtilityVariationSpec::SUF, proto::UtilityVariationSpec::M2}) {
    const UtilityRepresentation representation(utility_schema(kPaper5Variables, 3), method(m));
    Rng rng(10);
    const proto::Genome genome = representation.random_genome(rng);
    const double n = static_cast<double>(total_terms(genome));
    const double expected_per_mutation = representation.coefficient_rate(genome) * n;  // 3 or 1
    constexpr int kMutations = 4000;
    double changes = 0.0;
    for (int i = 0; i < kMutations; ++i) {
      proto::Genome child = genome;
      representation.mutate(child, rng);
      for (int j = 0; j < 3; ++j) {
        const auto& before = genome.utility().polynomials(j);
        const auto& after = child.utility().polynomials(j);
        ASSERT_EQ(after.terms_size(), before.terms_size());
        for (int t = 0; t < before.terms_size(); ++t) {
          EXPECT_EQ(exponents_of(after.terms(t)), exponents_of(before.terms(t)));
          if (after.terms(t).coefficient() != before.terms(t).coefficient()) changes += 1.0;
        }
      }
    }
    const double p = expected_per_mutation / n;
    // Binomial count: 5 standard errors of the mean.
    const double bound = 5.0 * std::sqrt(n * p * (1.0 - p) / kMutations);
    EXPECT_NEAR(changes / kMutations, expected_per_mutation, bound)
        << proto::UtilityVariationSpec::Method_Name(m);
    EXPECT_DOUBLE_EQ(expected_per_mutation,
                     m == proto::UtilityVariationSpec::SUF ? 3.0 : 1.0);
  }
}

TEST(UtilityRepresentation, RedrawMutationChangesExponentsWithinTheDegree) {
  for (const Method m : {proto::UtilityVariationSpec::M5, proto::UtilityVariationSpec::M6}) {
    const UtilityRepresentation representation(utility_schema(kPaper5Variables, 3), method(m));
    Rng rng(11);
    const proto::Genome genome = representation.random_genome(rng);
    constexpr int kMutations = 3000;
    int redrawn = 0;
    for (int i = 0; i < kMutations; ++i) {
      proto::Genome child = genome;
      representation.mutate(child, rng);
      for (int j = 0; j < 3; ++j) {
        const auto& before = genome.utility().polynomials(j);
        const auto& after = child.utility().polynomials(j);
        ASSERT_EQ(after.terms_size(), before.terms_size());
        for (int t = 0; t < before.terms_size(); ++t) {
          const auto& term = after.terms(t);
          ASSERT_EQ(static_cast<std::size_t>(term.exponents_size()),
                    kPaper5Variables[static_cast<std::size_t>(j)]);
          EXPECT_LE(uf::total_degree(term), 3u);
          if (exponents_of(term) != exponents_of(before.terms(t))) ++redrawn;
        }
      }
      representation.validate(child);
    }
    // Every redraw changes the exponents; n_c terms at 1 / (5 n_c) each: 0.2 per mutation.
    const double p = representation.redraw_rate(genome);
    const double n = static_cast<double>(total_terms(genome));
    const double bound = 5.0 * std::sqrt(kMutations * n * p * (1.0 - p));
    EXPECT_NEAR(redrawn, kMutations * 0.2, bound);
  }
  // M1 never touches exponents.
  const UtilityRepresentation m1(utility_schema(kPaper5Variables, 3),
                                 method(proto::UtilityVariationSpec::M1));
  Rng rng(12);
  const proto::Genome genome = m1.random_genome(rng);
  for (int i = 0; i < 500; ++i) {
    proto::Genome child = genome;
    m1.mutate(child, rng);
    for (int j = 0; j < 3; ++j) {
      EXPECT_EQ(exponent_multiset(child.utility().polynomials(j)),
                exponent_multiset(genome.utility().polynomials(j)));
    }
  }
}

TEST(UtilityRepresentation, OneTermRarelyRedrawsAtMostOneTermPerChildAtTheRate) {
  for (const Method m : {proto::UtilityVariationSpec::M5, proto::UtilityVariationSpec::M6}) {
    proto::UtilityVariationSpec spec = method(m);
    spec.set_redraw(proto::UtilityVariationSpec::ONE_TERM_RARELY);
    const UtilityRepresentation representation(utility_schema(kPaper5Variables, 3), spec);
    EXPECT_EQ(representation.redraw_mode(), proto::UtilityVariationSpec::ONE_TERM_RARELY);
    Rng rng(13);
    const proto::Genome genome = representation.random_genome(rng);
    const double p = representation.redraw_rate(genome);
    const double n = static_cast<double>(total_terms(genome));
    EXPECT_DOUBLE_EQ(p, 1.0 / (5.0 * n));
    // Enough children to see the rare redraw about 40 times.
    const int mutations = static_cast<int>(40.0 / p);
    int children_redrawn = 0;
    std::vector<int> per_polynomial(3, 0);
    for (int i = 0; i < mutations; ++i) {
      proto::Genome child = genome;
      representation.mutate(child, rng);
      int redrawn = 0;
      for (int j = 0; j < 3; ++j) {
        const auto& before = genome.utility().polynomials(j);
        const auto& after = child.utility().polynomials(j);
        ASSERT_EQ(after.terms_size(), before.terms_size());
        for (int t = 0; t < before.terms_size(); ++t) {
          if (exponents_of(after.terms(t)) != exponents_of(before.terms(t))) {
            ++redrawn;
            ++per_polynomial[static_cast<std::size_t>(j)];
          }
        }
      }
      ASSERT_LE(redrawn, 1);
      children_redrawn += redrawn;
      representation.validate(child);
    }
    const double bound = 5.0 * std::sqrt(mutations * p * (1.0 - p));
    EXPECT_NEAR(children_redrawn, mutations * p, bound);
    // The term is uniform over the genome: U2, with most terms, is hit most often.
    EXPECT_GT(per_polynomial[1], per_polynomial[2]);
  }
  proto::UtilityVariationSpec bad = method(proto::UtilityVariationSpec::M5);
  bad.set_redraw(static_cast<proto::UtilityVariationSpec::Redraw>(7));
  EXPECT_THAT([&] { UtilityRepresentation(utility_schema(kPaper5Variables, 3), bad); },
              ::testing::ThrowsMessage<InvalidInput>(::testing::HasSubstr("redraw: unknown value 7")));
}

TEST(UtilityRepresentation, OperatorsKeepGenomesValid) {
  for (const Method m : kAllMethods) {
    const UtilityRepresentation representation(utility_schema({4, 3, 1}, 2), method(m));
    Rng rng(13);
    std::vector<proto::Genome> population;
    for (int i = 0; i < 10; ++i) population.push_back(representation.random_genome(rng));
    for (int generation = 0; generation < 30; ++generation) {
      std::vector<proto::Genome> next;
      for (std::size_t i = 0; i + 1 < population.size(); i += 2) {
        auto [a, b] = representation.crossover(population[i], population[i + 1], rng);
        representation.mutate(a, rng);
        representation.mutate(b, rng);
        next.push_back(std::move(a));
        next.push_back(std::move(b));
      }
      std::reverse(next.begin() + 1, next.end());  // mix the pairs
      population = std::move(next);
      for (const proto::Genome& genome : population) {
        EXPECT_NO_THROW(representation.validate(genome))
            << proto::UtilityVariationSpec::Method_Name(m);
      }
    }
  }
}

TEST(UtilityRepresentation, ValidateNamesPolynomialTermAndField) {
  const UtilityRepresentation suf(utility_schema({2, 1}, 2),
                                  method(proto::UtilityVariationSpec::SUF));
  const UtilityRepresentation m2(utility_schema({2, 1}, 2),
                                 method(proto::UtilityVariationSpec::M2));
  Rng rng(14);
  const proto::Genome good = suf.random_genome(rng);
  suf.validate(good);
  m2.validate(good);

  EXPECT_EQ(message_of([&] { suf.validate(testing::real_genome({1.0})); }),
            "genome: expected a utility genome");
  proto::Genome genome = good;
  genome.mutable_utility()->add_polynomials();
  EXPECT_EQ(message_of([&] { suf.validate(genome); }),
            "genome.utility.polynomials: has 3 polynomials, the schema 2");

  genome = good;
  genome.mutable_utility()->mutable_polynomials(1)->mutable_terms(2)->add_exponents(0);
  EXPECT_EQ(message_of([&] { m2.validate(genome); }),
            "genome.utility.polynomials[1].terms[2].exponents: has 2 exponents, the polynomial "
            "1 variables");

  genome = good;
  genome.mutable_utility()->mutable_polynomials(0)->mutable_terms(4)->set_exponents(1, 2);
  EXPECT_EQ(message_of([&] { m2.validate(genome); }),
            "genome.utility.polynomials[0].terms[4].exponents: total degree 3 is above the "
            "schema's 2");

  genome = good;
  genome.mutable_utility()->mutable_polynomials(0)->mutable_terms(3)->set_coefficient(
      std::nan(""));
  EXPECT_THAT(message_of([&] { m2.validate(genome); }),
              StartsWith("genome.utility.polynomials[0].terms[3].coefficient: "));

  // SUF: complete and unique.
  genome = good;
  genome.mutable_utility()->mutable_polynomials(0)->mutable_terms()->RemoveLast();
  EXPECT_EQ(message_of([&] { suf.validate(genome); }),
            "genome.utility.polynomials[0]: has 5 terms, a complete polynomial (SUF) 6");
  m2.validate(genome);  // incomplete polynomials are fine for M2
  genome = good;
  *genome.mutable_utility()->mutable_polynomials(0)->mutable_terms(5)->mutable_exponents() =
      good.utility().polynomials(0).terms(1).exponents();
  EXPECT_EQ(message_of([&] { suf.validate(genome); }),
            "genome.utility.polynomials[0].terms[5].exponents: repeat those of term 1 (SUF "
            "polynomials have unique terms)");
  m2.validate(genome);  // duplicates are fine for M2

  genome = good;
  genome.mutable_utility()->mutable_polynomials(1)->clear_terms();
  EXPECT_EQ(message_of([&] { m2.validate(genome); }),
            "genome.utility.polynomials[1]: has no terms");
}

TEST(UtilityRepresentation, RejectsMalformedSchemaAndVariation) {
  const auto suf = method(proto::UtilityVariationSpec::SUF);
  EXPECT_EQ(message_of([&] { UtilityRepresentation(utility_schema({}, 2), suf); }),
            "schema.utility.variables: a utility genome needs polynomials");
  EXPECT_EQ(message_of([&] { UtilityRepresentation(utility_schema({2}, 257), suf); }),
            "schema.utility.degree: 257 is above 256");
  EXPECT_EQ(message_of([&] { UtilityRepresentation(utility_schema({2}, 2, -1.0), suf); }),
            "schema.utility.coefficient_range: -1 is outside (0, 1000000000000] (leave it unset for 1)");
  EXPECT_THAT(message_of([&] { UtilityRepresentation(utility_schema({200, 200}, 4), suf); }),
              StartsWith("schema.utility: the complete genome has more than 1000000 terms"));
  EXPECT_EQ(message_of([&] { UtilityRepresentation(testing::real_schema(2, 0, 1), suf); }),
            "schema.kind: REAL_VECTOR is not UTILITY (a utility variation needs UTILITY genomes)");
  proto::UtilityVariationSpec bad = suf;
  bad.set_method(static_cast<Method>(17));
  EXPECT_EQ(message_of([&] { UtilityRepresentation(utility_schema({2}, 2), bad); }),
            "demes.variation.utility.method: unknown value 17");
  bad = suf;
  bad.set_mutation_scale(-1.0);
  EXPECT_EQ(message_of([&] { UtilityRepresentation(utility_schema({2}, 2), bad); }),
            "demes.variation.utility.mutation_scale: -1 is outside [0, 1000000] (leave it unset for SUF's 3)");
  bad = suf;
  bad.set_coefficient_sigma(std::nan(""));
  EXPECT_THAT(message_of([&] { UtilityRepresentation(utility_schema({2}, 2), bad); }),
              StartsWith("demes.variation.utility.coefficient_sigma: "));
  bad = suf;
  bad.set_coefficient_sigma(0.0);
  EXPECT_EQ(message_of([&] { UtilityRepresentation(utility_schema({2}, 2), bad); }),
            "demes.variation.utility.coefficient_sigma: 0 is outside (0, 100] (leave it unset for 0.3)");
  bad = suf;
  bad.set_crossover_cuts(static_cast<proto::UtilityVariationSpec::Cuts>(9));
  EXPECT_EQ(message_of([&] { UtilityRepresentation(utility_schema({2}, 2), bad); }),
            "demes.variation.utility.crossover_cuts: unknown value 9");
}

TEST(UtilityRepresentation, MakeRepresentationDispatchesOnTheSchemaKind) {
  const proto::GenomeSchema schema = utility_schema(kPaper5Variables, 3);
  const auto unset = make_representation(schema, proto::VariationSpec());
  EXPECT_EQ(unset->name(), "utility");
  const auto* utility = dynamic_cast<const UtilityRepresentation*>(unset.get());
  ASSERT_NE(utility, nullptr);
  EXPECT_EQ(utility->method(), proto::UtilityVariationSpec::SUF);

  proto::VariationSpec m5;
  m5.mutable_utility()->set_method(proto::UtilityVariationSpec::M5);
  EXPECT_EQ(dynamic_cast<const UtilityRepresentation&>(*make_representation(schema, m5)).method(),
            proto::UtilityVariationSpec::M5);

  proto::VariationSpec vector;
  vector.mutable_vector()->set_mutation(proto::VectorVariationSpec::GAUSSIAN);
  EXPECT_THAT(message_of([&] { make_representation(schema, vector); }),
              StartsWith("demes.variation: a vector variation cannot vary"));
  EXPECT_THAT(message_of([&] { make_representation(testing::real_schema(2, 0, 1), m5); }),
              StartsWith("demes.variation: a utility variation cannot vary the problem's "
                         "REAL_VECTOR genomes"));
  EXPECT_EQ(make_representation(testing::real_schema(2, 0, 1), proto::VariationSpec())->name(),
            "real_vector");
}

TEST(UtilityRepresentation, SameSeedSameGenomes) {
  for (const Method m : kAllMethods) {
    const UtilityRepresentation representation(utility_schema(kPaper5Variables, 3), method(m));
    const auto sequence = [&](std::uint64_t seed) {
      Rng rng(seed);
      std::vector<proto::Genome> out;
      out.push_back(representation.random_genome(rng));
      out.push_back(representation.random_genome(rng));
      auto [a, b] = representation.crossover(out[0], out[1], rng);
      representation.mutate(a, rng);
      representation.mutate(b, rng);
      out.push_back(a);
      out.push_back(b);
      return out;
    };
    const auto first = sequence(21);
    const auto again = sequence(21);
    const auto other = sequence(22);
    for (std::size_t i = 0; i < first.size(); ++i) EXPECT_TRUE(same(first[i], again[i]));
    EXPECT_FALSE(same(first[0], other[0]));
  }
}

TEST(UtilityRepresentation, DiversityMeasuresTheCoefficientsAsFunctions) {
  const UtilityRepresentation representation(utility_schema({1}, 1, 2.0),
                                             method(proto::UtilityVariationSpec::M2));
  const auto polynomial = [](const std::vector<std::pair<double, std::uint32_t>>& terms) {
    proto::Genome genome;
    proto::Polynomial& p = *genome.mutable_utility()->add_polynomials();
    for (const auto& [c, e] : terms) {
      proto::PolynomialTerm& t = *p.add_terms();
      t.set_coefficient(c);
      t.add_exponents(e);
    }
    return genome;
  };
  const proto::Genome a = polynomial({{1.0, 0}, {0.5, 1}});
  // The same function written with a duplicate and in another order.
  const proto::Genome a_again = polynomial({{0.25, 1}, {1.0, 0}, {0.25, 1}});
  EXPECT_DOUBLE_EQ(representation.diversity({&a}), 0.0);
  EXPECT_DOUBLE_EQ(representation.diversity({&a, &a_again}), 0.0);
  // Differs by 1 in the constant (std 0.5) and lacks the linear term (0.5 -> 0: std 0.25):
  // (0.5 / 4 + 0.25 / 4) / 2 positions.
  const proto::Genome b = polynomial({{2.0, 0}});
  EXPECT_DOUBLE_EQ(representation.diversity({&a, &b}), (0.125 + 0.0625) / 2.0);

  // Random SUF populations are diverse, converged ones are not.
  const UtilityRepresentation suf(utility_schema(kPaper5Variables, 3),
                                  method(proto::UtilityVariationSpec::SUF));
  Rng rng(15);
  std::vector<proto::Genome> population;
  for (int i = 0; i < 50; ++i) population.push_back(suf.random_genome(rng));
  std::vector<const proto::Genome*> pointers;
  for (const auto& genome : population) pointers.push_back(&genome);
  // Uniform on [-1, 1]: std 1 / sqrt(3), over 2 * range = 2.
  EXPECT_NEAR(suf.diversity(pointers), 1.0 / std::sqrt(3.0) / 2.0, 0.02);
}

// Paper V's EA on a made-up fitness: every polynomial should equal 1 at z = (0.5, ..., 0.5).
double made_up_fitness(const proto::Genome& genome) {
  const uf::UtilitySet set(genome.utility(), kPaper5Variables);
  const std::vector<double> half(7, 0.5);
  double error = 0.0;
  for (std::size_t j = 0; j < set.size(); ++j) {
    const double u = set.evaluate(j, half.data());
    error += (u - 1.0) * (u - 1.0);
  }
  return -error;
}

TEST(UtilityRepresentation, IslandModelRunsPaperVsEa) {
  for (const Method m : {proto::UtilityVariationSpec::SUF, proto::UtilityVariationSpec::M4}) {
    proto::JobSpec spec;
    spec.set_name("uf");
    spec.set_seed(5);
    *spec.mutable_demes() = testing::generational_deme(20, 5, 0.7, 0.5, 1.0, 1);
    spec.mutable_demes()->mutable_variation()->mutable_utility()->set_method(m);
    constexpr std::uint64_t kGenerations = 8;
    spec.mutable_budget()->set_evaluations(20 * kGenerations);
    const proto::GenomeSchema schema = utility_schema(kPaper5Variables, 3);

    IslandModel model(spec, schema);
    double first_generation_best = -1e300;
    std::uint64_t told = 0;
    std::optional<proto::IslandModelSnapshot> halfway;
    std::vector<Task> asked_after_snapshot;
    while (!model.finished()) {
      std::vector<Task> batch;
      while (std::optional<Task> task = model.ask_one()) batch.push_back(std::move(*task));
      ASSERT_FALSE(batch.empty());
      for (const Task& task : batch) {
        ASSERT_EQ(task.genome.kind_case(), proto::Genome::kUtility);
        const double fitness = made_up_fitness(task.genome);
        if (told < 20) first_generation_best = std::max(first_generation_best, fitness);
        EXPECT_EQ(model.tell(task.id, fitness), TellOutcome::kApplied);
        ++told;
      }
      if (told >= 60 && !halfway) halfway = model.snapshot();
    }
    EXPECT_EQ(model.evaluations(), 20 * kGenerations);
    const auto best = model.best();
    ASSERT_TRUE(best.has_value());
    // Elitism 1 keeps the best, and the later generations of selection improve on it.
    EXPECT_GT(best->second.fitness, first_generation_best);
    const auto stats = model.stats();
    ASSERT_EQ(stats.size(), 1u);
    EXPECT_GT(stats[0].diversity(), 0.0);
    EXPECT_LE(stats[0].diversity(), 1.0);

    // A restored model asks for the same genomes.
    ASSERT_TRUE(halfway.has_value());
    IslandModel restored = IslandModel::restore(spec, schema, *halfway);
    IslandModel replay = IslandModel::restore(spec, schema, *halfway);
    const std::optional<Task> a = restored.ask_one();
    const std::optional<Task> b = replay.ask_one();
    ASSERT_TRUE(a && b);
    EXPECT_EQ(a->id, b->id);
    EXPECT_TRUE(same(a->genome, b->genome));
  }
}

}  // namespace
}  // namespace evo::algorithms
