#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "algorithms/island_model.hpp"
#include "algorithms/lgp/paper_defaults.hpp"
#include "algorithms/representations/lgp.hpp"
#include "tests/algorithms/lgp/lgp_test_support.hpp"
#include "tests/algorithms/test_support.hpp"

namespace evo::algorithms {
namespace {

using lgp::testing::genome_of;
using lgp::testing::length_of;
using lgp::testing::message_of;
using lgp::testing::program_of;
using ::testing::HasSubstr;
using ::testing::StartsWith;

proto::GenomeSchema lgp_schema(const proto::LgpSchema& lgp) {
  proto::GenomeSchema schema;
  schema.set_kind(proto::GenomeSchema::LGP);
  *schema.mutable_lgp() = lgp;
  return schema;
}

proto::VariationSpec lgp_variation(const proto::LgpVariationSpec& lgp) {
  proto::VariationSpec variation;
  *variation.mutable_lgp() = lgp;
  return variation;
}

bool same(const proto::Genome& a, const proto::Genome& b) {
  return a.SerializeAsString() == b.SerializeAsString();
}

TEST(LgpRepresentation, TakesTheSchemaAndVariation) {
  const LgpRepresentation representation(lgp_schema(lgp::paper2_schema()), lgp::paper2_variation());
  EXPECT_EQ(representation.name(), "lgp");
  EXPECT_EQ(representation.vrm().registers().size(), 24u);
  EXPECT_EQ(representation.vrm().max_length(), 256u);
  EXPECT_EQ(representation.initial_length().mean, 20.0);
  EXPECT_EQ(representation.homologous_fraction(), 0.8);
  EXPECT_EQ(representation.instruction_rate(), 0.0);
}

TEST(LgpRepresentation, RejectsMalformedSchemaAndVariationNamingTheField) {
  proto::LgpSchema bad = lgp::paper3_schema();
  bad.set_calculation_registers(0);
  EXPECT_THAT(message_of([&] { LgpRepresentation(lgp_schema(bad), {}); }),
              StartsWith("schema.lgp.calculation_registers: must be > 0"));
  proto::LgpVariationSpec variation;
  variation.set_homologous_fraction(1.5);
  EXPECT_EQ(message_of([&] { LgpRepresentation(lgp_schema(lgp::paper3_schema()), variation); }),
            "demes.variation.lgp.homologous_fraction: 1.5 is not a probability in [0, 1]");
  variation = proto::LgpVariationSpec();
  variation.set_instruction_rate(-0.1);
  EXPECT_EQ(message_of([&] { LgpRepresentation(lgp_schema(lgp::paper3_schema()), variation); }),
            "demes.variation.lgp.instruction_rate: -0.1 is outside (0, 1] (leave it unset for exactly one instruction per mutated child)");
  EXPECT_EQ(message_of([&] { LgpRepresentation(testing::real_schema(2, 0, 1), {}); }),
            "schema.kind: REAL_VECTOR is not LGP (an lgp variation needs LGP genomes)");
}

TEST(LgpRepresentation, ValidateNamesProgramAndElement) {
  const LgpRepresentation representation(lgp_schema(lgp::paper3_schema()), {});
  const proto::Genome bad =
      genome_of({program_of({{0, 1, 1, 26}, {0, 1, 1, 26}, {0, 1, 1, 26}, {0, 80, 1, 26}})});
  EXPECT_EQ(message_of([&] { representation.validate(bad); }),
            "genome.lgp.programs[0].code[13]: register 80 out of range (0..66)");
  EXPECT_EQ(message_of([&] { representation.validate(testing::real_genome({1.0})); }),
            "genome: expected an lgp genome");
  EXPECT_EQ(message_of([&] {
              representation.validate(genome_of({program_of({{0, 1, 9, 26}})}));
            }),
            "genome.lgp.programs[0].code[2]: op 9 is not in the schema's op set "
            "{1, 2, 3, 4, 5, 6, 7}");
  EXPECT_NO_THROW(representation.validate(genome_of({program_of({{0, 1, 7, 26}})})));
}

TEST(LgpRepresentation, OperatorsKeepGenomesValidAndWithinLengthBounds) {
  struct Setup {
    proto::LgpSchema schema;
    proto::LgpVariationSpec variation;
  };
  proto::LgpSchema tight = lgp::paper3_schema(2);
  tight.set_initial_length_min(20);
  tight.set_initial_length_max(40);
  tight.set_initial_length_mean(30);
  tight.set_max_length(48);  // crossovers hit the bound often
  proto::LgpVariationSpec rated;
  rated.set_homologous_fraction(0.5);
  rated.set_instruction_rate(0.05);
  for (const Setup& setup :
       {Setup{lgp::paper2_schema(), lgp::paper2_variation()},
        Setup{lgp::paper3_schema(), lgp::paper3_variation()}, Setup{tight, rated}}) {
    const LgpRepresentation representation(lgp_schema(setup.schema), setup.variation);
    const std::uint32_t max_length = representation.vrm().max_length();
    Rng rng(21);
    std::vector<proto::Genome> population;
    for (int i = 0; i < 20; ++i) population.push_back(representation.random_genome(rng));
    // Generations of crossover and mutation among the population's own children.
    for (int trial = 0; trial < 1000; ++trial) {
      const auto i = static_cast<std::size_t>(rng.below(population.size()));
      const auto j = static_cast<std::size_t>(rng.below(population.size()));
      auto [a, b] = representation.crossover(population[i], population[j], rng);
      representation.mutate(a, rng);
      for (const proto::Genome* child : {&a, &b}) {
        ASSERT_NO_THROW(representation.validate(*child));
        for (const auto& program : child->lgp().programs()) {
          ASSERT_GE(length_of(program), 1u);
          ASSERT_LE(length_of(program), max_length);
        }
      }
      population[i] = std::move(a);
      population[j] = std::move(b);
    }
  }
}

TEST(LgpRepresentation, HomologousShareFollowsTheVariation) {
  // Paper II: 4:1 homologous. Homologous crossovers keep both lengths; the non-homologous
  // ones mostly change them.
  const LgpRepresentation representation(lgp_schema(lgp::paper2_schema()), lgp::paper2_variation());
  Rng rng(22);
  int kept = 0;
  constexpr int kTrials = 2000;
  for (int trial = 0; trial < kTrials; ++trial) {
    const proto::Genome a = representation.random_genome(rng);
    const proto::Genome b = representation.random_genome(rng);
    const auto [c, d] = representation.crossover(a, b, rng);
    if (length_of(c.lgp().programs(0)) == length_of(a.lgp().programs(0)) &&
        length_of(d.lgp().programs(0)) == length_of(b.lgp().programs(0))) {
      ++kept;
    }
  }
  const double share = static_cast<double>(kept) / kTrials;
  EXPECT_GT(share, 0.8);
  EXPECT_LT(share, 0.87);
}

TEST(LgpRepresentation, DiversityIsZeroForCopiesAndOneForDisjointInstructions) {
  const LgpRepresentation representation(lgp_schema(lgp::paper3_schema()), {});
  const proto::Genome a = genome_of({program_of({{0, 1, 1, 26}, {2, 3, 2, 27}})});
  const proto::Genome b = genome_of({program_of({{4, 5, 3, 28}})});
  const proto::Genome c = genome_of({program_of({{6, 7, 4, 29}, {8, 9, 5, 30}})});
  EXPECT_EQ(representation.diversity({&a}), 0.0);
  EXPECT_EQ(representation.diversity({&a, &a, &a}), 0.0);
  EXPECT_DOUBLE_EQ(representation.diversity({&a, &b, &c}), 1.0);
  // a, a, b: a's instructions are held by 2 of 3 genomes (4 occurrences), b's by 1: mean
  // share (4 * 2/3 + 1 * 1/3) / 5 = 0.6, rescaled (1 - 0.6) / (1 - 1/3) = 0.6.
  EXPECT_DOUBLE_EQ(representation.diversity({&a, &a, &b}), 0.6);
  Rng rng(23);
  std::vector<proto::Genome> population;
  for (int i = 0; i < 30; ++i) population.push_back(representation.random_genome(rng));
  std::vector<const proto::Genome*> pointers;
  for (const auto& genome : population) pointers.push_back(&genome);
  EXPECT_GT(representation.diversity(pointers), 0.95);
}

TEST(LgpRepresentation, SameSeedSameGenomes) {
  const LgpRepresentation representation(lgp_schema(lgp::paper3_schema(2)),
                                         lgp::paper2_variation());
  const auto sequence = [&](std::uint64_t seed) {
    Rng rng(seed);
    std::vector<proto::Genome> out;
    out.push_back(representation.random_genome(rng));
    out.push_back(representation.random_genome(rng));
    auto [c, d] = representation.crossover(out[0], out[1], rng);
    representation.mutate(c, rng);
    out.push_back(c);
    out.push_back(d);
    return out;
  };
  const auto first = sequence(9);
  const auto second = sequence(9);
  ASSERT_EQ(first.size(), second.size());
  for (std::size_t k = 0; k < first.size(); ++k) EXPECT_TRUE(same(first[k], second[k]));
  EXPECT_FALSE(same(sequence(10)[0], first[0]));
}

TEST(LgpRepresentation, MakeRepresentationDispatchesOnTheSchemaKind) {
  const proto::GenomeSchema schema = lgp_schema(lgp::paper3_schema());
  const auto unset = make_representation(schema, proto::VariationSpec());
  EXPECT_EQ(unset->name(), "lgp");
  const auto& defaults = dynamic_cast<const LgpRepresentation&>(*unset);
  EXPECT_EQ(defaults.homologous_fraction(), 0.0);
  EXPECT_EQ(defaults.instruction_rate(), 0.0);
  const auto paper2 =
      make_representation(lgp_schema(lgp::paper2_schema()), lgp_variation(lgp::paper2_variation()));
  EXPECT_EQ(dynamic_cast<const LgpRepresentation&>(*paper2).homologous_fraction(), 0.8);

  proto::VariationSpec vector;
  vector.mutable_vector()->set_mutation(proto::VectorVariationSpec::GAUSSIAN);
  EXPECT_EQ(message_of([&] { make_representation(schema, vector); }),
            "demes.variation: a vector variation cannot vary the problem's LGP genomes (use "
            "demes.variation.lgp)");
  proto::VariationSpec utility;
  utility.mutable_utility()->set_method(proto::UtilityVariationSpec::M1);
  EXPECT_EQ(message_of([&] { make_representation(schema, utility); }),
            "demes.variation: a utility variation cannot vary the problem's LGP genomes (use "
            "demes.variation.lgp)");
  const proto::VariationSpec lgp = lgp_variation(lgp::paper3_variation());
  EXPECT_EQ(message_of([&] { make_representation(testing::real_schema(2, 0, 1), lgp); }),
            "demes.variation: an lgp variation cannot vary the problem's REAL_VECTOR genomes "
            "(use demes.variation.vector)");
  proto::GenomeSchema utility_schema;
  utility_schema.set_kind(proto::GenomeSchema::UTILITY);
  EXPECT_EQ(message_of([&] { make_representation(utility_schema, lgp); }),
            "demes.variation: an lgp variation cannot vary the problem's UTILITY genomes (use "
            "demes.variation.utility)");
  proto::GenomeSchema bad = schema;
  bad.mutable_lgp()->set_calculation_registers(0);
  EXPECT_THAT(message_of([&] { make_representation(bad, lgp); }),
              HasSubstr("schema.lgp.calculation_registers"));
}

// A toy fitness: how close the program's r26 (after one run from r0 = 1, r1 = 2) gets to 7.
double toy_fitness(const lgp::Vrm& vrm, const proto::Genome& genome) {
  const std::vector<lgp::Program> programs = vrm.decode(genome);
  const std::vector<std::uint32_t> outputs = {vrm.registers().calculation_begin()};
  const lgp::Program effective = lgp::remove_introns(programs[0], outputs);
  std::vector<double> r = vrm.registers().make_registers();
  r[0] = 1.0;
  r[1] = 2.0;
  lgp::run(effective, r.data());
  const double out = r[outputs[0]];
  return std::isfinite(out) ? -std::abs(out - 7.0) : -1e9;
}

TEST(LgpRepresentation, SteadyStateIslandModelEvolvesPrograms) {
  proto::JobSpec spec;
  spec.set_name("lgp");
  spec.set_seed(3);
  *spec.mutable_demes() = testing::steady_state_deme(40, lgp::kPaper2CrossoverProbability,
                                                     lgp::kPaper2MutationProbability);
  *spec.mutable_demes()->mutable_variation()->mutable_lgp() = lgp::paper2_variation();
  spec.mutable_budget()->set_evaluations(1000);
  proto::LgpSchema lgp_genomes = lgp::paper2_schema();
  lgp_genomes.set_io_registers(2);
  lgp_genomes.set_calculation_registers(2);
  const proto::GenomeSchema schema = lgp_schema(lgp_genomes);
  const lgp::Vrm vrm = lgp::Vrm::from_schema(lgp_genomes);

  IslandModel model(spec, schema);
  double initial_best = -1e300;
  std::uint64_t told = 0;
  while (!model.finished()) {
    std::vector<Task> batch;
    while (std::optional<Task> task = model.ask_one()) batch.push_back(std::move(*task));
    ASSERT_FALSE(batch.empty());
    for (const Task& task : batch) {
      ASSERT_EQ(task.genome.kind_case(), proto::Genome::kLgp);
      const double fitness = toy_fitness(vrm, task.genome);
      if (told < 40) initial_best = std::max(initial_best, fitness);
      EXPECT_EQ(model.tell(task.id, fitness), TellOutcome::kApplied);
      ++told;
    }
  }
  const auto best = model.best();
  ASSERT_TRUE(best.has_value());
  EXPECT_GE(best->second.fitness, initial_best);
  EXPECT_GT(best->second.fitness, -0.5);  // 7 = (1 + 2) * 2 + 1 is a few instructions away
  const auto stats = model.stats();
  ASSERT_EQ(stats.size(), 1u);
  EXPECT_GT(stats[0].diversity(), 0.0);
  EXPECT_LE(stats[0].diversity(), 1.0);
}

}  // namespace
}  // namespace evo::algorithms
