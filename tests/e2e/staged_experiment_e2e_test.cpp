// End-to-end: staged experiment sets (`stage LABEL JOB_FILE` lines) and the shipped
// reproductions at reduced size. A shipped multi-stage reproduction runs with real worker
// processes, and run k of every later stage is seeded from the previous stage's run k; a dry
// run validates a chain whose earlier stages have not run; a bad chain is refused naming the
// file and line; the shipped sets that fit CI's time run as written at fewer evaluations.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <google/protobuf/text_format.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "proto/evo.pb.h"
#include "tests/support/harness.hpp"

namespace evo::testing {
namespace {

using std::chrono::milliseconds;
using ::testing::HasSubstr;

// The shipped set with its job files made absolute (the copy lives in the test's folder) and
// `extra` lines appended (a later `budget` or `runs` line wins), so it runs at reduced size.
std::filesystem::path reduced_copy(const TestEnv& env, const std::string& shipped, const std::string& extra) {
  const auto source = source_dir() / "examples" / shipped;
  std::istringstream lines(read_file(source));
  std::ostringstream out;
  for (std::string line; std::getline(lines, line);) {
    std::istringstream words(line);
    std::string keyword, label, job;
    words >> keyword >> label >> job;
    if (keyword == "stage" || keyword == "method" || keyword == "grid") {
      std::string rest;
      std::getline(words, rest);
      out << keyword << " " << label << " " << (source.parent_path() / job).string() << rest << "\n";
    } else {
      out << line << "\n";
    }
  }
  out << extra;
  return env.write_file("reduced.set", out.str());
}

std::filesystem::path reduced_copy(const TestEnv& env, const std::string& shipped, long budget) {
  return reduced_copy(env, shipped, "budget " + std::to_string(budget) + "\n");
}

proto::JobSpec job_of(const std::filesystem::path& run_dir) {
  proto::JobSpec spec;
  EXPECT_TRUE(google::protobuf::TextFormat::ParseFromString(read_file(run_dir / "job.textproto"), &spec))
      << run_dir;
  return spec;
}

proto::Genome best_of(const std::filesystem::path& run_dir) {
  proto::BestIndividual best;
  EXPECT_TRUE(google::protobuf::TextFormat::ParseFromString(read_file(run_dir / "best.textproto"), &best))
      << run_dir;
  return best.genome();
}

// examples/cpg/method2.set: Paper VI Method 2, phase 2 seeded from phase 1's best with the
// hip2, ankle and waist genes redrawn and only those evolving (evolve_only_randomised). So
// every other gene of phase 2's best is phase 1's best's, exactly.
TEST(StagedExperiment, ShippedMethod2SetSeedsPhase2FromPhase1AtReducedSize) {
  TestEnv env("staged-method2");
  const auto set = reduced_copy(env, "cpg/method2.set", 150);
  const auto out = env.dir() / "out";
  Process experiment(env.dir(), "experiment",
                     {"experiment", set.string(), "--workers", "2", "--out", out.string(), "--quiet"});
  ASSERT_EQ(experiment.wait(milliseconds(280000)), 0) << experiment.err();

  const auto phase1 = out / "phase1" / "seed1";
  const auto phase2 = out / "phase2" / "seed1";
  EXPECT_EQ(summary_value(phase1, "evaluations"), 150);
  EXPECT_EQ(summary_value(phase2, "evaluations"), 150);

  const proto::JobSpec spec = job_of(phase2);
  ASSERT_TRUE(spec.has_initial_population());
  EXPECT_EQ(spec.initial_population().from_run(), phase1.string());
  EXPECT_EQ(spec.seed(), 1u);
  // The seed genome the run started from is phase 1's best.
  const proto::Genome seed_best = best_of(phase1);
  ASSERT_TRUE(seed_best.has_real());
  ASSERT_EQ(spec.initial_population().genome().real().values_size(), seed_best.real().values_size());
  for (int g = 0; g < seed_best.real().values_size(); ++g) {
    EXPECT_EQ(spec.initial_population().genome().real().values(g), seed_best.real().values(g)) << "gene " << g;
  }
  const std::set<std::uint32_t> redrawn(spec.initial_population().randomise_genes().begin(),
                                        spec.initial_population().randomise_genes().end());
  EXPECT_GE(redrawn.size(), 10u);   // hip2, ankles and waist
  EXPECT_LT(redrawn.size(), 84u);   // not the whole genome
  const proto::Genome phase2_best = best_of(phase2);
  ASSERT_EQ(phase2_best.real().values_size(), seed_best.real().values_size());
  int kept = 0;
  for (int g = 0; g < seed_best.real().values_size(); ++g) {
    if (redrawn.count(static_cast<std::uint32_t>(g)) != 0) continue;
    EXPECT_EQ(phase2_best.real().values(g), seed_best.real().values(g)) << "gene " << g;
    ++kept;
  }
  EXPECT_EQ(kept, seed_best.real().values_size() - static_cast<int>(redrawn.size()));

  // Both stages are rows of the table, with the bests their runs recorded: distances in m
  // over 7 s and 40 s, finite and within what a 14-DOF biped can cover.
  const auto table = read_csv(out / "table.csv");
  ASSERT_EQ(table.size(), 2u);
  EXPECT_EQ(table[0].at("method"), "phase1");
  EXPECT_EQ(table[1].at("method"), "phase2");
  const double best1 = summary_value(phase1, "best");
  const double best2 = summary_value(phase2, "best");
  EXPECT_EQ(std::stod(table[0].at("mean_best")), best1);
  EXPECT_EQ(std::stod(table[1].at("mean_best")), best2);
  for (const double best : {best1, best2}) {
    EXPECT_TRUE(std::isfinite(best));
    EXPECT_GT(best, -5.0);
    EXPECT_LT(best, 60.0);
  }

  // The same command again reuses both finished stages.
  Process again(env.dir(), "again",
                {"experiment", set.string(), "--workers", "2", "--out", out.string(), "--quiet"});
  ASSERT_EQ(again.wait(milliseconds(120000)), 0) << again.err();
  EXPECT_EQ(summary_value(phase2, "best"), best2);
}

TEST(StagedExperiment, DryRunValidatesEveryStageBeforeAnyHasRun) {
  TestEnv env("staged-dry");
  for (const auto& [name, stages] : std::vector<std::pair<std::string, int>>{
           {"cpg/method2.set", 2}, {"cpg/method3.set", 2}, {"cpg/method3_robust.set", 2},
           {"lgp-bipeds/hips_walk.set", 3}, {"lgp-bipeds/mirror_walk.set", 4},
           {"lgp-bipeds/mirror_stall.set", 2}}) {
    SCOPED_TRACE(name);
    const auto out = env.dir() / ("out-" + std::to_string(stages));
    Process dry(env.dir(), "dry", {"experiment", (source_dir() / "examples" / name).string(), "--dry-run",
                                    "--out", out.string()});
    ASSERT_EQ(dry.wait(milliseconds(60000)), 0) << dry.err();
    EXPECT_FALSE(std::filesystem::exists(out));
    std::istringstream lines(dry.out());
    std::vector<std::string> listed;
    for (std::string line; std::getline(lines, line);) listed.push_back(line);
    ASSERT_EQ(listed.size(), static_cast<std::size_t>(stages)) << dry.out();
    EXPECT_THAT(listed.front(), ::testing::Not(HasSubstr("seeded from")));
    for (int s = 1; s < stages; ++s) EXPECT_THAT(listed[s], HasSubstr("seeded from ")) << listed[s];
  }
}

TEST(StagedExperiment, ALaterStageWithoutFromRunIsRefusedNamingTheLine) {
  TestEnv env("staged-bad");
  const auto rastrigin = (source_dir() / "examples" / "quickstart" / "rastrigin_ring.textproto").string();
  const auto set = env.write_file("bad.set", "runs 1\nstage one " + rastrigin + "\nstage two " + rastrigin + "\n");
  Process dry(env.dir(), "dry", {"experiment", set.string(), "--dry-run"});
  ASSERT_EQ(dry.wait(milliseconds(30000)), 2);
  EXPECT_THAT(dry.err(), HasSubstr("bad.set:3: stage two: "));
  EXPECT_THAT(dry.err(), HasSubstr("has no initial_population.from_run"));
}

TEST(StagedExperiment, ALaterStageMayNotOverrideItsSeed) {
  TestEnv env("staged-override");
  const auto folder = source_dir() / "examples" / "cpg";
  const auto set = env.write_file(
      "bad.set", "stage phase1 " + (folder / "method3_phase1.textproto").string() + "\nstage phase2 " +
                     (folder / "method3_phase2.textproto").string() +
                     " initial_population.from_run=/tmp/elsewhere\n");
  Process dry(env.dir(), "dry", {"experiment", set.string(), "--dry-run"});
  ASSERT_EQ(dry.wait(milliseconds(30000)), 2);
  EXPECT_THAT(dry.err(), HasSubstr("bad.set:2: stage phase2: initial_population.from_run is set by the stage chain"));
}

// The one-command reproductions of docs/papers/ that fit CI's time, at reduced size: a
// shipped set as written, with one run of `budget` evaluations per method, every method run
// to its budget by real workers and tabulated with the best its run recorded.
void run_reduced(const std::string& shipped, std::size_t methods, long budget, double lowest,
                 double highest) {
  TestEnv env("reduced-" + shipped.substr(0, shipped.find('/')));
  const auto set = reduced_copy(env, shipped, "runs 1\nbudget " + std::to_string(budget) + "\n");
  const auto out = env.dir() / "out";
  Process experiment(env.dir(), "experiment",
                     {"experiment", set.string(), "--workers", "2", "--out", out.string(), "--quiet"});
  ASSERT_EQ(experiment.wait(milliseconds(280000)), 0) << experiment.err();
  const auto table = read_csv(out / "table.csv");
  ASSERT_EQ(table.size(), methods);
  for (const auto& row : table) {
    SCOPED_TRACE(row.at("method"));
    const auto run = out / row.at("method") / "seed1";
    EXPECT_EQ(row.at("runs"), "1");
    EXPECT_EQ(summary_value(run, "evaluations"), budget);
    const double best = summary_value(run, "best");
    EXPECT_EQ(std::stod(row.at("mean_best")), best);
    EXPECT_GE(best, lowest);
    EXPECT_LE(best, highest);
  }
}

// Paper V's Table I (docs/papers/uf.md): SUF and M1-M6, fitness the seconds in B1 of 100.
TEST(ReducedReproduction, PaperVTableIRunsEveryMethod) {
  run_reduced("uf/paper5_table1_reduced.set", 7, 60, 0.0, 100.0);
}

// The noise study on Paper VII's robot (docs/papers/gaits.md): T_SG / T, 0 for a fall.
TEST(ReducedReproduction, Kondo17NoiseStudyRunsEveryMethod) {
  run_reduced("gaits/kondo17_noise.set", 3, 20, 0.0, 3.0);
}

}  // namespace
}  // namespace evo::testing
