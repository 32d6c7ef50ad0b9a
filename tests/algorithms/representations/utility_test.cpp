// UtilityRepresentation (Papers IV, V): genome sizes, creation, validation, diversity, islands.
#include "tests/invalid_input.hpp"
#include "algorithms/representations/utility.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "algorithms/island_model.hpp"
#include "tests/algorithms/representations/utility_support.hpp"
#include "tests/algorithms/test_support.hpp"

namespace evo::algorithms {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

using test_support::message_of;

bool same(const proto::Genome& a, const proto::Genome& b) {
  return a.SerializeAsString() == b.SerializeAsString();
}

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
