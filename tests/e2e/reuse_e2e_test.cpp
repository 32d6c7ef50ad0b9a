// End-to-end: dispatch.reuse_identical over real Cyclone DDS with a real worker process. A
// generational deme whose children are often unchanged copies (mutation probability 0.5, no
// crossover) runs once with reuse and once without; the runs must be the same run, with
// fewer tasks sent to the worker.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <regex>

#include "tests/support/harness.hpp"

namespace evo::testing {
namespace {

using std::chrono::milliseconds;

std::string reuse_job(const std::string& name, bool reuse) {
  std::ostringstream t;
  t << "name: \"" << name << "\"\n"
    << "problem { name: \"bench.rastrigin\" params { key: \"dim\" value: 6 } }\n"
    << "demes {\n  count: 1\n  size: 40\n"
    << "  engine { generational { tournament_size: 4 p_best: 0.8 crossover_probability: 0 "
    << "mutation_probability: 0.5 elitism: 2 } }\n"
    << "  variation {\n"
    << "    vector { crossover: NO_CROSSOVER mutation: GAUSSIAN gaussian_sigma: 0.05 }\n"
    << "  }\n"
    << "}\n"
    << "budget { evaluations: 4000 }\n"
    << "seed: 11\n"
    << (reuse ? "dispatch { reuse_identical: true }\n" : "");
  return t.str();
}

// Tasks the worker evaluated, from its exit line.
long tasks_done(const std::string& log) {
  std::smatch match;
  if (!std::regex_search(log, match, std::regex("exits: (\\d+) tasks done"))) return -1;
  return std::stol(match[1]);
}

TEST(ReuseEndToEnd, IdenticalGenomesAreAnsweredWithoutAWorkerAndTheRunIsUnchanged) {
  TestEnv env("reuse");
  std::map<bool, long> done;
  for (const bool reuse : {false, true}) {
    const std::string name = reuse ? "e2e-reuse-on" : "e2e-reuse-off";
    const auto job = env.write_file(name + ".textproto", reuse_job(name, reuse));
    Process coordinator(
        env.dir(), "coordinator-" + name,
        {"coordinator", job.string(), "--run-dir", (env.dir() / name).string(), "--quiet"});
    Process worker(env.dir(), "worker-" + name, {"worker", "--jobs", name, "--exit-when-done"});
    ASSERT_EQ(coordinator.wait(milliseconds(60000)), 0) << coordinator.err();
    ASSERT_EQ(worker.wait(milliseconds(10000)), 0) << worker.err();
    done[reuse] = tasks_done(worker.err());
    EXPECT_EQ(summary_value(env.dir() / name, "evaluations"), 4000);
  }
  const auto off = env.dir() / "e2e-reuse-off";
  const auto on = env.dir() / "e2e-reuse-on";
  EXPECT_EQ(summary_value(off, "reused"), 0);
  EXPECT_EQ(done[false], 4000);
  // Half the children are not mutated, so they are copies of an evaluated parent; the
  // tournaments keep picking the same parents, and the elites are copies too (2 577 here).
  const double reused = summary_value(on, "reused");
  EXPECT_GT(reused, 1500);
  EXPECT_EQ(static_cast<double>(done[true]) + reused, 4000);
  // The same run: every stats row and the best genome agree.
  const std::string stats = read_file(off / "stats.csv");
  ASSERT_GT(stats.size(), 1000u);
  EXPECT_EQ(stats, read_file(on / "stats.csv"));
  // The same best genome; only the count at which it was told differs (a reused result is
  // told when its task is asked for, a worker's when it comes back).
  const auto genome_of = [](const std::string& text) { return text.substr(text.find("genome {")); };
  const std::string best_off = read_file(off / "best.textproto");
  const std::string best_on = read_file(on / "best.textproto");
  ASSERT_NE(best_off.find("genome {"), std::string::npos);
  ASSERT_NE(best_on.find("genome {"), std::string::npos);
  EXPECT_EQ(genome_of(best_off).substr(0, genome_of(best_off).find("evaluations:")),
            genome_of(best_on).substr(0, genome_of(best_on).find("evaluations:")));
  EXPECT_EQ(summary_value(off, "best"), summary_value(on, "best"));
}

TEST(ReuseEndToEnd, ReuseWithEvaluationNoiseIsRefusedNamingTheField) {
  TestEnv env("reuse-noise");
  const auto job = env.write_file(
      "job.textproto",
      "name: \"e2e-reuse-noise\"\n"
      "problem { name: \"gait.kondo17\" params { key: \"slip\" value: 0.3 } }\n"
      "demes { count: 1 size: 10 engine { generational { } } variation { gait { } } }\n"
      "budget { evaluations: 20 }\n"
      "dispatch {\n  reuse_identical: true\n}\n");
  Process validate(env.dir(), "validate", {"validate", job.string()});
  EXPECT_NE(validate.wait(milliseconds(30000)), 0);
  EXPECT_THAT(validate.err(),
              ::testing::HasSubstr("job.textproto:6: dispatch.reuse_identical: problem "
                                   "gait.kondo17 as configured draws from the task seed"));
}

}  // namespace
}  // namespace evo::testing
