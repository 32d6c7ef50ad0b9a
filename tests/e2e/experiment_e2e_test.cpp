// End-to-end: `evo experiment` runs every method of a set with seeds 1..runs and tabulates
// exactly the bests the runs recorded.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>

#include "tests/support/harness.hpp"

namespace evo::testing {
namespace {

using std::chrono::milliseconds;
using ::testing::HasSubstr;

std::string apartment_job(const std::string& name, const std::string& method) {
  std::ostringstream t;
  t << "name: \"" << name << "\"\n"
    << "problem { name: \"uf.apartment\" options { key: \"arena\" value: \"arenas/apartment.arena\" } }\n"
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

TEST(ExperimentEndToEnd, BadSetLineIsNamed) {
  TestEnv env("experiment-bad");
  const auto set = env.write_file("bad.set", "runs 2\nmethod SUF missing.textproto\n");
  Process experiment(env.dir(), "experiment", {"experiment", set.string()});
  ASSERT_EQ(experiment.wait(milliseconds(30000)), 2);
  EXPECT_THAT(experiment.err(), HasSubstr("bad.set:2"));
}

}  // namespace
}  // namespace evo::testing
