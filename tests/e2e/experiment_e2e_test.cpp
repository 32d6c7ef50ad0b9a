// End-to-end: `evo experiment` runs every method of a set with seeds 1..runs and tabulates
// exactly the bests the runs recorded.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <csignal>
#include <filesystem>
#include <map>
#include <sstream>

#include "tests/support/harness.hpp"

namespace evo::testing {
namespace {

using std::chrono::milliseconds;
using ::testing::HasSubstr;

std::string apartment_job(const std::string& name, const std::string& method) {
  std::ostringstream t;
  t << "name: \"" << name << "\"\n"
    << "problem { name: \"uf.apartment\" uf_apartment { arena: \"uf/arenas/apartment.arena\" } }\n"
    << "demes { count: 1 size: 30\n"
    << "  engine { generational { tournament_size: 5 p_best: 0.7 crossover_probability: 0.5\n"
    << "    mutation_probability: 1.0 elitism: 1 } }\n"
    << "  variation { utility { method: " << method << " } } }\n"
    << "migration { topology: NO_TOPOLOGY }\n"
    << "budget { evaluations: 5000 }\n"
    << "seed: 99\n";
  return t.str();
}

TEST(ExperimentEndToEnd, TinySetTabulatesTheBestsOfItsRuns) {
  TestEnv env("experiment");
  env.write_file("suf.textproto", apartment_job("exp-suf", "SUF"));
  env.write_file("m2.textproto", apartment_job("exp-m2", "M2"));
  const auto set = env.write_file("tiny.set",
                                  "# two methods, two runs, 90 evaluations\nruns 2\nbudget 90\n"
                                  "method SUF suf.textproto\nmethod M2 m2.textproto\n");
  const auto out = env.dir() / "out";
  Process experiment(env.dir(), "experiment",
                     {"experiment", set.string(), "--workers", "2", "--out", out.string(), "--quiet"});
  ASSERT_EQ(experiment.wait(milliseconds(180000)), 0) << experiment.err();

  const auto table = read_csv(out / "table.csv");
  ASSERT_EQ(table.size(), 2u);
  const char* labels[] = {"SUF", "M2"};
  for (std::size_t m = 0; m < 2; ++m) {
    const auto& row = table[m];
    EXPECT_EQ(row.at("method"), labels[m]);
    EXPECT_EQ(row.at("runs"), "2");
    std::vector<double> bests;
    for (int seed = 1; seed <= 2; ++seed) {
      const auto run = out / labels[m] / ("seed" + std::to_string(seed));
      const std::string summary = read_file(run / "summary.json");
      EXPECT_EQ(json_number(summary, "evaluations"), 90) << run;
      EXPECT_THAT(read_file(run / "job.textproto"), HasSubstr("seed: " + std::to_string(seed)));
      bests.push_back(json_number(summary, "best").value_or(-1));
    }
    EXPECT_EQ(std::stod(row.at("max_best")), std::max(bests[0], bests[1])) << labels[m];
    EXPECT_EQ(std::stod(row.at("mean_best")), (bests[0] + bests[1]) / 2) << labels[m];
    const double ci = 12.706 * std::abs(bests[0] - bests[1]) / std::sqrt(2.0) / std::sqrt(2.0);
    EXPECT_NEAR(std::stod(row.at("ci95_half_width")), ci, 1e-9 * (1 + ci)) << labels[m];
  }
  EXPECT_THAT(read_file(out / "table.md"), HasSubstr("| SUF | 2 |"));
  const std::string svg = read_file(out / "best_vs_evaluations.svg");
  EXPECT_THAT(svg, HasSubstr("<svg"));
  EXPECT_EQ(count_of(svg, "<polyline"), 2u);
}

std::string sinc_job() {
  return "name: \"grid\"\n"
         "problem { name: \"bench.sinc\" bench_sinc { half_width: 20 } }\n"
         "demes { count: 1 size: 20\n"
         "  engine { generational { tournament_size: 2 p_best: 1 crossover_probability: 0.5\n"
         "    mutation_probability: 0.5 elitism: 1 } }\n"
         "  variation { vector { crossover: UNIFORM mutation: GAUSSIAN } } }\n"
         "migration { topology: NO_TOPOLOGY }\n"
         "budget { evaluations: 400 }\n"
         "seed: 3\n";
}

// A grid of 2 x 2 settings (one axis sets two fields together), 2 runs each; then the same
// command again, which must reuse every finished run rather than redo it.
TEST(ExperimentEndToEnd, GridExpandsEveryCombinationTabulatesFactorsAndResumes) {
  TestEnv env("experiment-grid");
  env.write_file("sinc.textproto", sinc_job());
  const auto set = env.write_file(
      "grid.set",
      "runs 2\nbudget 200\nset checkpoint.every_seconds 5\n"
      "grid G sinc.textproto demes.engine.generational.crossover_probability=0.9\n"
      "axis pop demes.size,demes.engine.generational.tournament_size 10,2 20,4\n"
      "axis d problem.bench_sinc.half_width 5 20\n");
  const auto out = env.dir() / "out";
  const std::vector<std::string> args = {"experiment", set.string(), "--workers", "1",
                                         "--out", out.string(), "--quiet"};
  Process first(env.dir(), "experiment", args);
  ASSERT_EQ(first.wait(milliseconds(180000)), 0) << first.err();

  const auto table = read_csv(out / "table.csv");
  const std::vector<std::string> labels = {"G-pop10-d5", "G-pop10-d20", "G-pop20-d5", "G-pop20-d20"};
  ASSERT_EQ(table.size(), labels.size());
  std::map<std::string, std::vector<double>> by_level;
  for (std::size_t m = 0; m < labels.size(); ++m) {
    EXPECT_EQ(table[m].at("method"), labels[m]);
    for (int seed = 1; seed <= 2; ++seed) {
      const auto run = out / labels[m] / ("seed" + std::to_string(seed));
      const std::string job = read_file(run / "job.textproto");
      EXPECT_THAT(job, HasSubstr(m < 2 ? "size: 10" : "size: 20")) << run;
      EXPECT_THAT(job, HasSubstr(m < 2 ? "tournament_size: 2" : "tournament_size: 4")) << run;
      EXPECT_THAT(job, HasSubstr(m % 2 == 0 ? "half_width: 5" : "half_width: 20")) << run;
      EXPECT_THAT(job, HasSubstr("crossover_probability: 0.9")) << run;
      EXPECT_THAT(job, HasSubstr("every_seconds: 5")) << run;
      const double best = json_number(read_file(run / "summary.json"), "best").value_or(-1);
      by_level[m < 2 ? "pop10" : "pop20"].push_back(best);
      by_level[m % 2 == 0 ? "d5" : "d20"].push_back(best);
    }
  }
  const auto factors = read_csv(out / "factors.csv");
  ASSERT_EQ(factors.size(), 4u);
  for (const auto& row : factors) {
    const auto& bests = by_level.at(row.at("axis") + row.at("level"));
    ASSERT_EQ(bests.size(), 4u);
    EXPECT_EQ(row.at("runs"), "4");
    EXPECT_NEAR(std::stod(row.at("mean_best")), (bests[0] + bests[1] + bests[2] + bests[3]) / 4, 1e-12);
  }
  EXPECT_THAT(read_file(out / "factors.md"), HasSubstr("| pop \\ d | 5 | 20 |"));

  const auto summary = out / labels[0] / "seed1" / "summary.json";
  const auto written = std::filesystem::last_write_time(summary);
  const std::string table_before = read_file(out / "table.csv");
  Process again(env.dir(), "experiment-again", args);
  ASSERT_EQ(again.wait(milliseconds(60000)), 0) << again.err();
  EXPECT_EQ(std::filesystem::last_write_time(summary), written);
  EXPECT_EQ(read_file(out / "table.csv"), table_before);
  EXPECT_EQ(count_of(again.err(), "already done"), 8u) << again.err();
}

TEST(ExperimentEndToEnd, BadOverrideNamesTheSetLineAndTheField) {
  TestEnv env("experiment-bad-override");
  env.write_file("sinc.textproto", sinc_job());
  const auto set = env.write_file("bad.set", "runs 1\n\nmethod A sinc.textproto demes.sise=3\n");
  Process experiment(env.dir(), "experiment", {"experiment", set.string()});
  ASSERT_EQ(experiment.wait(milliseconds(30000)), 2);
  EXPECT_THAT(experiment.err(), HasSubstr("bad.set:3: A: demes.sise: DemeSpec has no field 'sise'"));
}

// An experiment stopped by SIGINT in the middle of a run continues that run from its
// checkpoint when started again, and ends with exactly the budget of evaluations.
TEST(ExperimentEndToEnd, InterruptedRunResumesFromItsCheckpoint) {
  TestEnv env("experiment-resume");
  std::string job = apartment_job("exp-resume", "SUF");
  job += "checkpoint { every_evaluations: 30 }\n";
  env.write_file("suf.textproto", job);
  const auto set = env.write_file("one.set", "runs 1\nbudget 600\nmethod SUF suf.textproto\n");
  const auto out = env.dir() / "out";
  const auto run = out / "SUF" / "seed1";
  const std::vector<std::string> args = {"experiment", set.string(), "--workers", "1",
                                         "--out", out.string(), "--quiet"};
  Process first(env.dir(), "experiment", args);
  ASSERT_TRUE(eventually(
      [&] {
        return std::filesystem::exists(run / "checkpoint.pb") &&
               count_of(read_file(run / "stats.csv"), "\n") >= 4;
      },
      milliseconds(120000)));
  first.kill(SIGINT);
  ASSERT_EQ(first.wait(milliseconds(60000)), 1) << first.err();
  ASSERT_FALSE(std::filesystem::exists(run / "summary.json") &&
               read_file(run / "summary.json").find("\"DONE\"") != std::string::npos);

  Process again(env.dir(), "experiment-again", args);
  ASSERT_EQ(again.wait(milliseconds(180000)), 0) << again.err();
  EXPECT_THAT(again.err(), HasSubstr("resumed from its checkpoint"));
  const std::string summary = read_file(run / "summary.json");
  EXPECT_EQ(json_number(summary, "evaluations"), 600);
  EXPECT_GT(json_number(summary, "resumed_from").value_or(0), 0);
}

// Every set shipped in examples/ parses, and its jobs validate with their overrides.
TEST(ExperimentEndToEnd, ShippedSetsAreValid) {
  TestEnv env("experiment-shipped");
  const std::map<std::string, std::size_t> methods = {{"uf/paper4_grid.set", 32},
                                                      {"uf/paper4_grid_reduced.set", 32},
                                                      {"uf/paper5_table1.set", 7},
                                                      {"uf/paper5_table1_reduced.set", 7},
                                                      {"uf/paper5_table1_redraw.set", 2},
                                                      {"lgp-bipeds/paper3_table3.set", 16},
                                                      {"cpg/pilot_signals.set", 20},
                                                      {"cpg/pilot_signals_reduced.set", 20},
                                                      {"gaits/es_gait_noise.set", 3},
                                                      {"gaits/kondo17_noise.set", 3}};
  for (const auto& [name, count] : methods) {
    const auto set = source_dir() / "examples" / name;
    Process dry(env.dir(), "dry-" + set.stem().string(), {"experiment", set.string(), "--dry-run"});
    ASSERT_EQ(dry.wait(milliseconds(30000)), 0) << name << ": " << dry.err();
    EXPECT_EQ(count_of(dry.out(), "\n"), count) << name << ":\n" << dry.out();
  }
}

TEST(ExperimentEndToEnd, BadSetLineIsNamed) {
  TestEnv env("experiment-bad");
  const auto set = env.write_file("bad.set", "runs 2\nmethod SUF missing.textproto\n");
  Process experiment(env.dir(), "experiment", {"experiment", set.string()});
  ASSERT_EQ(experiment.wait(milliseconds(30000)), 2);
  EXPECT_THAT(experiment.err(), HasSubstr("bad.set:2"));
}

}  // namespace
}  // namespace evo::testing
