#include "tests/invalid_input.hpp"
#include "algorithms/representations/gait.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <functional>
#include <string>
#include <vector>

#include "algorithms/contracts.hpp"
#include "algorithms/representation.hpp"

namespace evo::algorithms {
namespace {

using ::testing::HasSubstr;

// Table I's first three states of Paper VII's standard gait (17 servos).
const std::vector<std::vector<int>> kRows = {
    {9, 11, 90, 120, 150, 169, 90, 97, 85, 49, 127, 80, 103, 69, 114, 46, 78, 6},
    {9, 11, 90, 120, 175, 169, 90, 97, 85, 49, 127, 79, 103, 107, 172, 23, 78, 3},
    {30, 11, 90, 90, 175, 169, 90, 97, 85, 49, 127, 79, 102, 116, 128, 73, 76, 3}};

proto::GaitGenome gait_of(const std::vector<std::vector<int>>& rows) {
  proto::GaitGenome gait;
  for (const auto& row : rows) {
    proto::GaitState& state = *gait.add_states();
    for (std::size_t j = 0; j + 1 < row.size(); ++j) state.add_angles(row[j]);
    state.set_ramp(row.back());
  }
  return gait;
}

// Paper VII's schema: 17 servos, 8, 12, 13, 17 frozen (0-based 7, 11, 12, 16).
proto::GenomeSchema paper7_schema(bool with_seed) {
  proto::GenomeSchema schema;
  schema.set_kind(proto::GenomeSchema::GAIT);
  schema.mutable_gait()->set_servos(17);
  for (const int servo : gait::kPaper7FrozenServos) schema.mutable_gait()->add_frozen(servo - 1);
  if (with_seed) *schema.mutable_gait()->mutable_seed() = gait_of(kRows);
  return schema;
}

proto::Genome genome_of(const proto::GaitGenome& gait) {
  proto::Genome genome;
  *genome.mutable_gait() = gait;
  return genome;
}

using test_support::message_of;

TEST(GaitRepresentation, DefaultsAreThePaper7Values) {
  GaitRepresentation rep(paper7_schema(false), {});
  EXPECT_EQ(rep.bounds().angle_min, 0);
  EXPECT_EQ(rep.bounds().angle_max, 225);
  EXPECT_EQ(rep.bounds().ramp_max, 7);
  EXPECT_EQ(rep.bounds().max_states, 10);
  EXPECT_EQ(rep.rates().angle_step, 5);
  // p_p = 2 / K, K = 13 N; p_s = 1 / (3 (N - 1)).
  EXPECT_DOUBLE_EQ(gait::parametric_probability(rep.rates(), 6), 2.0 / 78.0);
  EXPECT_DOUBLE_EQ(gait::structural_probability(rep.rates(), 6), 1.0 / 15.0);
  EXPECT_DOUBLE_EQ(gait::structural_probability(rep.rates(), 1), 0.0);
}

TEST(GaitRepresentation, ASetRateItCannotHoldIsRefusedNamingTheDefault) {
  proto::GaitVariationSpec bad;
  bad.set_angle_step(0);
  EXPECT_EQ(message_of([&] { GaitRepresentation(paper7_schema(false), bad); }),
            "demes.variation.gait.angle_step: 0 is outside [1, 225] (leave it unset for Paper VII's 5)");
  bad.Clear();
  bad.set_parametric_scale(0.0);
  EXPECT_EQ(message_of([&] { GaitRepresentation(paper7_schema(false), bad); }),
            "demes.variation.gait.parametric_scale: 0 is outside (0, 1000000000] (leave it unset for Paper VII's 2)");
  bad.Clear();
  bad.set_free_per_state(0);
  EXPECT_EQ(message_of([&] { GaitRepresentation(paper7_schema(false), bad); }),
            "demes.variation.gait.free_per_state: 0 is outside [1, 100000] (leave it unset for Paper VII's 13)");
  bad.Clear();
  bad.set_structural_scale(-1.0);
  EXPECT_EQ(message_of([&] { GaitRepresentation(paper7_schema(false), bad); }),
            "demes.variation.gait.structural_scale: -1 is outside [0, 1000000000] (leave it unset for Paper VII's 1/3)");
  proto::GaitVariationSpec set;
  set.set_angle_step(9);
  set.set_free_per_state(4);
  set.set_structural_scale(0.0);
  const GaitRepresentation rep(paper7_schema(false), set);
  EXPECT_EQ(rep.rates().angle_step, 9);
  EXPECT_EQ(rep.rates().free_per_state, 4);
  EXPECT_DOUBLE_EQ(gait::structural_probability(rep.rates(), 6), 0.0);
}

TEST(GaitRepresentation, MutationNeverChangesFrozenServosAndKeepsBounds) {
  proto::GenomeSchema schema = paper7_schema(false);
  // A gait at the edges: set values 0 and 225, ramps 0 and 7.
  proto::GaitGenome edge = gait_of(kRows);
  for (int j = 0; j < 17; ++j) {
    edge.mutable_states(0)->set_angles(j, 0);
    edge.mutable_states(1)->set_angles(j, 225);
  }
  edge.mutable_states(0)->set_ramp(0);
  edge.mutable_states(1)->set_ramp(7);
  proto::GaitVariationSpec no_insertion;
  no_insertion.set_structural_scale(0.0);  // set: no insertion
  no_insertion.set_parametric_scale(20.0);  // many changes per mutation
  GaitRepresentation rep(schema, no_insertion);
  Rng rng(7);
  int moved = 0;
  for (int trial = 0; trial < 400; ++trial) {
    proto::Genome genome = genome_of(edge);
    rep.mutate(genome, rng);
    ASSERT_NO_THROW(rep.validate(genome));
    ASSERT_EQ(genome.gait().states_size(), 3);
    for (int i = 0; i < 3; ++i) {
      const auto& before = edge.states(i);
      const auto& after = genome.gait().states(i);
      for (const int servo : gait::kPaper7FrozenServos) {
        EXPECT_EQ(after.angles(servo - 1), before.angles(servo - 1));
      }
      for (int j = 0; j < 17; ++j) {
        EXPECT_LE(std::abs(after.angles(j) - before.angles(j)), 5);
        moved += after.angles(j) != before.angles(j) ? 1 : 0;
      }
      EXPECT_EQ(std::abs(after.ramp() - before.ramp()) <= 1, true);
    }
    // At the limits the ramp can only move inwards; set values are clamped.
    EXPECT_GE(genome.gait().states(0).ramp(), 0);
    EXPECT_LE(genome.gait().states(1).ramp(), 7);
  }
  EXPECT_GT(moved, 1000);
}

TEST(GaitRepresentation, RampAtZeroOnlyRisesAndAtSevenOnlyFalls) {
  proto::GaitGenome gait = gait_of(kRows);
  gait.mutable_states(0)->set_ramp(0);
  gait.mutable_states(1)->set_ramp(7);
  gait.mutable_states(2)->set_ramp(3);
  gait::GaitBounds bounds = gait_bounds(paper7_schema(false).gait());
  gait::GaitRates every_gene;
  every_gene.parametric_scale = 1e9;  // p_p = 1
  Rng rng(3);
  int up = 0;
  int down = 0;
  for (int trial = 0; trial < 200; ++trial) {
    proto::GaitGenome copy = gait;
    gait::mutate_parameters(copy, bounds, every_gene, rng);
    EXPECT_EQ(copy.states(0).ramp(), 1);
    EXPECT_EQ(copy.states(1).ramp(), 6);
    up += copy.states(2).ramp() == 4 ? 1 : 0;
    down += copy.states(2).ramp() == 2 ? 1 : 0;
  }
  EXPECT_EQ(up + down, 200);
  EXPECT_GT(up, 70);
  EXPECT_GT(down, 70);
}

TEST(GaitRepresentation, InsertedStatesAreTheFlooredMeanOfTheirNeighbours) {
  // Table II's inserted state 4: the mean of Table I's states 3 and 4, e.g. phi12
  // (79 + 104) / 2 -> 91 and phi13 (102 + 79) / 2 -> 90.
  proto::GaitState s3 = gait_of(kRows).states(2);
  proto::GaitState s4 = gait_of({{30, 11, 90, 90, 175, 169, 90, 73, 119, 82, 124, 104, 79, 88,
                                  111, 67, 102, 6}})
                            .states(0);
  const proto::GaitState mean = gait::mean_state(s3, s4);
  EXPECT_EQ(mean.angles(7), 85);
  EXPECT_EQ(mean.angles(11), 91);
  EXPECT_EQ(mean.angles(12), 90);
  EXPECT_EQ(mean.angles(16), 89);
  EXPECT_EQ(mean.ramp(), 4);

  gait::GaitBounds bounds = gait_bounds(paper7_schema(false).gait());
  gait::GaitRates always;
  always.structural_scale = 1e9;  // every gap
  proto::GaitGenome gait = gait_of(kRows);
  Rng rng(1);
  EXPECT_EQ(gait::insert_states(gait, bounds, always, rng), 2);
  ASSERT_EQ(gait.states_size(), 5);
  for (int i = 1; i < 5; i += 2) {
    const proto::GaitState expected = gait::mean_state(gait.states(i - 1), gait.states(i + 1));
    for (int j = 0; j < 17; ++j) EXPECT_EQ(gait.states(i).angles(j), expected.angles(j));
    EXPECT_EQ(gait.states(i).ramp(), expected.ramp());
  }
}

TEST(GaitRepresentation, InsertionStopsAtTenStatesAndNeverRemoves) {
  GaitRepresentation rep(paper7_schema(true), {});
  Rng rng(11);
  proto::Genome genome = genome_of(gait_of(kRows));
  int previous = 3;
  for (int round = 0; round < 500; ++round) {
    rep.mutate(genome, rng);
    EXPECT_GE(genome.gait().states_size(), previous);
    EXPECT_LE(genome.gait().states_size(), 10);
    previous = genome.gait().states_size();
  }
  EXPECT_EQ(previous, 10);
}

TEST(GaitRepresentation, StructuralRateMatchesOneThirdPerMutation) {
  // p_s per gap = 1/(3(N-1)): about one insertion in three mutations.
  GaitRepresentation rep(paper7_schema(true), {});
  Rng rng(5);
  int inserted = 0;
  constexpr int kTrials = 6000;
  for (int trial = 0; trial < kTrials; ++trial) {
    proto::GaitGenome gait = gait_of(kRows);
    inserted += gait::insert_states(gait, rep.bounds(), rep.rates(), rng);
  }
  EXPECT_NEAR(static_cast<double>(inserted) / kTrials, 1.0 / 3.0, 0.03);
}

TEST(GaitRepresentation, SeededRandomGenomesAreTheSeedMutatedOnce) {
  GaitRepresentation rep(paper7_schema(true), {});
  Rng rng(9);
  int identical = 0;
  for (int i = 0; i < 30; ++i) {
    const proto::Genome genome = rep.random_genome(rng);
    rep.validate(genome);
    ASSERT_GE(genome.gait().states_size(), 3);
    // A single mutation moves set values by at most 5 from the seed (by position when no
    // state was inserted).
    if (genome.gait().states_size() == 3) {
      int differing = 0;
      for (int s = 0; s < 3; ++s) {
        for (int j = 0; j < 17; ++j) {
          const int d = genome.gait().states(s).angles(j) - kRows[s][j];
          EXPECT_LE(std::abs(d), 5);
          differing += d != 0 ? 1 : 0;
        }
      }
      identical += differing == 0 ? 1 : 0;
    }
  }
  EXPECT_LT(identical, 15);
}

TEST(GaitRepresentation, CrossoverReturnsCopies) {
  GaitRepresentation rep(paper7_schema(true), {});
  Rng rng(2);
  const proto::Genome a = rep.random_genome(rng);
  const proto::Genome b = rep.random_genome(rng);
  const auto [c, d] = rep.crossover(a, b, rng);
  EXPECT_EQ(c.SerializeAsString(), a.SerializeAsString());
  EXPECT_EQ(d.SerializeAsString(), b.SerializeAsString());
  EXPECT_DOUBLE_EQ(rep.diversity({&a, &a}), 0.0);
  EXPECT_GT(rep.diversity({&a, &b}), 0.0);
}

TEST(GaitRepresentation, ValidateNamesTheBadStateAndValue) {
  GaitRepresentation rep(paper7_schema(false), {});
  proto::GaitGenome gait = gait_of(kRows);
  gait.mutable_states(2)->set_angles(4, 230);
  EXPECT_THAT(message_of([&] { rep.validate(genome_of(gait)); }),
              HasSubstr("genome.gait.states[2].angles[4]: 230 outside [0, 225]"));
  gait = gait_of(kRows);
  gait.mutable_states(1)->set_ramp(8);
  EXPECT_THAT(message_of([&] { rep.validate(genome_of(gait)); }),
              HasSubstr("genome.gait.states[1].ramp: 8 outside [0, 7]"));
  EXPECT_THAT(message_of([&] { rep.validate(proto::Genome{}); }), HasSubstr("not a gait genome"));
  proto::GaitGenome eleven;
  for (int i = 0; i < 11; ++i) *eleven.add_states() = gait_of(kRows).states(0);
  EXPECT_THAT(message_of([&] { rep.validate(genome_of(eleven)); }), HasSubstr("11 states"));
}

TEST(GaitRepresentation, MakeRepresentationDispatchesGaitSchemas) {
  const auto rep = make_representation(paper7_schema(true), {});
  EXPECT_EQ(rep->name(), "gait");
  proto::VariationSpec vector;
  vector.mutable_vector();
  EXPECT_THAT(message_of([&] { make_representation(paper7_schema(true), vector); }),
              HasSubstr("demes.variation"));
  proto::GenomeSchema bad = paper7_schema(false);
  bad.mutable_gait()->add_frozen(17);
  EXPECT_THAT(message_of([&] { make_representation(bad, {}); }),
              HasSubstr("schema.gait.frozen: servo 17"));
}

}  // namespace
}  // namespace evo::algorithms
