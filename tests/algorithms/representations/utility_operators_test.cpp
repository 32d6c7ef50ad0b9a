// UtilityRepresentation (Papers IV and V): the crossover and mutation operators.
#include "algorithms/representations/utility.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "algorithms/contracts.hpp"
#include "tests/algorithms/representations/utility_support.hpp"

namespace evo::algorithms {
namespace {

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

}  // namespace
}  // namespace evo::algorithms
