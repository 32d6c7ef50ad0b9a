// Field overrides by dotted path (experiment sets and parameter grids).
#include <gtest/gtest.h>

#include "algorithms/contracts.hpp"
#include "coordinator/job_override.hpp"

namespace evo::coordinator {
namespace {

proto::JobSpec sample() {
  proto::JobSpec spec;
  spec.set_name("base");
  (*spec.mutable_problem()->mutable_params())["p"] = 2;
  (*spec.mutable_problem()->mutable_params())["other"] = 7;
  spec.mutable_demes()->set_size(100);
  spec.mutable_demes()->mutable_engine()->mutable_generational()->set_tournament_size(10);
  return spec;
}

TEST(JobOverride, SetsNestedScalarsAndKeepsTheRest) {
  proto::JobSpec spec = sample();
  set_job_field(spec, "demes.size", "20");
  set_job_field(spec, "demes.engine.generational.crossover_probability", "0.2");
  EXPECT_EQ(spec.demes().size(), 20u);
  EXPECT_DOUBLE_EQ(spec.demes().engine().generational().crossover_probability(), 0.2);
  EXPECT_EQ(spec.demes().engine().generational().tournament_size(), 10u);
  EXPECT_EQ(spec.name(), "base");
}

TEST(JobOverride, ReplacesAMapEntryByKeyWithoutDuplicating) {
  proto::JobSpec spec = sample();
  set_job_field(spec, "problem.params.p", "4");
  set_job_field(spec, "problem.params.degree", "3");
  EXPECT_EQ(spec.problem().params().size(), 3u);
  EXPECT_DOUBLE_EQ(spec.problem().params().at("p"), 4.0);
  EXPECT_DOUBLE_EQ(spec.problem().params().at("other"), 7.0);
  EXPECT_DOUBLE_EQ(spec.problem().params().at("degree"), 3.0);
  set_job_field(spec, "problem.options.arena", "uf/arenas/guard.arena");
  EXPECT_EQ(spec.problem().options().at("arena"), "uf/arenas/guard.arena");
}

TEST(JobOverride, TakesEnumsByNameStringsUnquotedAndSwitchesOneofs) {
  proto::JobSpec spec = sample();
  set_job_field(spec, "demes.variation.utility.method", "M5");
  set_job_field(spec, "name", "renamed-1");
  set_job_field(spec, "demes.engine.steady_state.in_flight", "3");
  EXPECT_EQ(spec.demes().variation().utility().method(), proto::UtilityVariationSpec::M5);
  EXPECT_EQ(spec.name(), "renamed-1");
  EXPECT_TRUE(spec.demes().engine().has_steady_state());
  EXPECT_EQ(spec.demes().engine().steady_state().in_flight(), 3u);
}

TEST(JobOverride, UnknownFieldsAndBadValuesNameThePathAndChangeNothing) {
  proto::JobSpec spec = sample();
  const proto::JobSpec before = spec;
  try {
    set_job_field(spec, "demes.sise", "20");
    FAIL() << "expected InvalidInput";
  } catch (const InvalidInput& error) {
    EXPECT_NE(std::string(error.what()).find("demes.sise: DemeSpec has no field 'sise'"),
              std::string::npos)
        << error.what();
  }
  EXPECT_THROW(set_job_field(spec, "demes.size", "twenty"), InvalidInput);
  EXPECT_THROW(set_job_field(spec, "demes.variation.utility.method", "M9"), InvalidInput);
  EXPECT_THROW(set_job_field(spec, "problem.params.p", "x"), InvalidInput);
  EXPECT_THROW(set_job_field(spec, "problem.params", "1"), InvalidInput);
  EXPECT_THROW(set_job_field(spec, "demes.size.x", "1"), InvalidInput);
  EXPECT_THROW(set_job_field(spec, "demes..size", "1"), InvalidInput);
  EXPECT_EQ(spec.DebugString(), before.DebugString());
}

TEST(JobOverride, ANewSeedSourceClearsTheSeedReadFromTheOldOne) {
  proto::JobSpec spec = sample();
  auto* initial = spec.mutable_initial_population();
  initial->set_from_run("runs/phase1");
  initial->mutable_genome()->mutable_real()->add_values(1.0);
  set_job_field(spec, "initial_population.randomise", "[\"3\"]");
  EXPECT_TRUE(spec.initial_population().has_genome());  // other fields keep the seed
  set_job_field(spec, "initial_population.from_run", "/tmp/other-phase1");
  EXPECT_EQ(spec.initial_population().from_run(), "/tmp/other-phase1");
  EXPECT_FALSE(spec.initial_population().has_genome());
}

}  // namespace
}  // namespace evo::coordinator
