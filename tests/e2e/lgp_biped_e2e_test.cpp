// End-to-end: a distributed lgp.biped26 run (Paper III) over DDS, coordinator + 2 workers:
// evolution improves on the first population, the best gait's replay reproduces its fitness
// and draws stick figures, and `evo replay --duration` re-simulates it for longer.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sstream>

#include "tests/support/harness.hpp"

namespace evo::testing {
namespace {

using std::chrono::milliseconds;
using ::testing::HasSubstr;

std::string biped_job(const std::string& name, int evaluations) {
  std::ostringstream t;
  t << "name: \"" << name << "\"\n"
    << "problem { name: \"lgp.biped26\" lgp_biped26 { model: \"lgp-bipeds/models/biped26_adult.model\" } }\n"
    << "demes { count: 1 size: 32\n"
    << "  engine { steady_state { variant: FOUR_TOURNAMENT in_flight: 4 crossover_probability: 0.8\n"
    << "    mutation_probability: 0.5 } }\n"
    << "  variation { lgp { homologous_fraction: 0 } } }\n"
    << "migration { topology: NO_TOPOLOGY }\n"
    << "budget { evaluations: " << evaluations << " }\n"
    << "stats_every: 32\n"
    << "seed: 8\n";
  return t.str();
}

TEST(LgpBipedEndToEnd, DistributedRunImprovesAndItsBestGaitReplaysExactly) {
  TestEnv env("lgp-biped");
  const auto job = env.write_file("job.textproto", biped_job("lgp-e2e", 800));
  const auto run_dir = env.dir() / "run";
  Process coordinator(env.dir(), "coordinator",
                      {"coordinator", job.string(), "--run-dir", run_dir.string(), "--quiet"});
  Process w0(env.dir(), "w0", {"worker", "--jobs", "lgp-e2e", "--name", "w0", "--exit-when-done"});
  Process w1(env.dir(), "w1", {"worker", "--jobs", "lgp-e2e", "--name", "w1", "--exit-when-done"});
  ASSERT_EQ(coordinator.wait(milliseconds(240000)), 0) << coordinator.err();
  w0.wait(milliseconds(10000));
  w1.wait(milliseconds(10000));

  const std::string summary = read_file(run_dir / "summary.json");
  EXPECT_EQ(json_number(summary, "evaluations"), 800);
  const auto best = json_number(summary, "best");
  ASSERT_TRUE(best.has_value());
  // The best after the first population (row 1 of stats.csv: 32 evaluations) against the end.
  const auto stats = read_csv(run_dir / "stats.csv");
  ASSERT_GE(stats.size(), 3u);
  const double first = std::stod(stats[1].at("best"));
  EXPECT_GT(*best, first) << "no improvement over the first population";

  EXPECT_EQ(json_number(read_file(run_dir / "best_path.json"), "fitness"), best);
  const std::string svg = read_file(run_dir / "best_path.svg");
  EXPECT_THAT(svg, HasSubstr("<path"));         // stick figures
  EXPECT_THAT(svg, HasSubstr("feet heights"));  // h(t)
  EXPECT_GT(read_csv(run_dir / "best_path.csv").size(), 10u);

  // Longer than the evaluation, without the budget rules: the measures say what happened.
  const auto out = env.dir() / "long";
  Process replay(env.dir(), "replay",
                 {"replay", run_dir.string(), "--out", out.string(), "--duration", "60", "--set",
                  "problem.lgp_biped26.stop.energy_budget=0", "--set",
                  "problem.lgp_biped26.slow_progress=false"});
  ASSERT_EQ(replay.wait(milliseconds(120000)), 0) << replay.err();
  const std::string measures = read_file(out / "best_path.json");
  const auto time = json_number(measures, "time");
  ASSERT_TRUE(time.has_value());
  const bool fell = json_number(measures, "fell") == 1.0;
  if (!fell) {
    EXPECT_NEAR(*time, 60.0, 1e-6);
  }
  EXPECT_THAT(replay.out(), HasSubstr("distance"));
}

TEST(LgpBipedEndToEnd, APhaseTwoJobsPinnedWalkReplaysWithoutTheRunItStartedFrom) {
  // The phase-2 job seeds its population from runs/lgp-biped26-hips-welded, which a fresh
  // clone does not have: replaying a genome under its rules must not need it.
  TestEnv env("lgp-phase2-replay");
  const auto out = env.dir() / "walk";
  Process replay(env.dir(), "replay",
                 {"replay", (source_dir() / "examples/lgp-bipeds/hips_stage2_clones.textproto").string(),
                  (source_dir() / "examples/lgp-bipeds/genomes/hips_stage2_walk.textproto").string(),
                  "--out", out.string()});
  ASSERT_EQ(replay.wait(milliseconds(120000)), 0) << replay.err();
  const std::string measures = read_file(out / "best_path.json");
  EXPECT_NEAR(json_number(measures, "fitness").value_or(0.0), 2105.6582973314016, 1e-6);
  EXPECT_NEAR(json_number(measures, "time").value_or(0.0), 26.154, 1e-6);
  // The trajectory shows the turn the heading measure reports at the end (best_path.csv's
  // torso_heading, degrees since the start): the walk curves to the right.
  const auto samples = read_csv(out / "best_path.csv");
  ASSERT_GT(samples.size(), 2000u);
  EXPECT_EQ(std::stod(samples.front().at("torso_heading")), 0.0);
  EXPECT_NEAR(std::stod(samples.back().at("torso_heading")),
              json_number(measures, "heading").value_or(0.0), 0.01);
  EXPECT_LT(json_number(measures, "heading").value_or(0.0), -80.0);
}

TEST(LgpBipedEndToEnd, AJobWithAnUnknownModelFileIsRefusedNamingIt) {
  TestEnv env("lgp-bad-model");
  std::string text = biped_job("lgp-bad", 100);
  text.replace(text.find("lgp-bipeds/models/biped26_adult.model"), 26, "models/nonexistent.model");
  const auto job = env.write_file("job.textproto", text);
  Process validate(env.dir(), "validate", {"validate", job.string()});
  ASSERT_EQ(validate.wait(milliseconds(30000)), 2);
  EXPECT_THAT(validate.err(), HasSubstr("nonexistent.model"));
}

}  // namespace
}  // namespace evo::testing
