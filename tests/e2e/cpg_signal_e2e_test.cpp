// End-to-end: a distributed cpg.signal run (thesis §5.4.2) over DDS, coordinator + 2
// workers: a Matsuoka network evolves towards the hip angle of human walking, the best
// improves on the first generation, and its replay reproduces the fitness and writes the
// output against the target.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "tests/support/harness.hpp"

namespace evo::testing {
namespace {

using std::chrono::milliseconds;
using ::testing::HasSubstr;

std::string signal_job(const std::string& name, const std::string& model, int evaluations) {
  std::ostringstream t;
  t << "name: \"" << name << "\"\n"
    << "problem { name: \"cpg.signal\" cpg_signal { network { model: " << model << " }\n"
    << "  signal: \"cpg/signals/hip.signal\" } }\n"
    << "demes { count: 1 size: 60\n"
    << "  engine { generational { tournament_size: 8 p_best: 0.75 crossover_probability: 0\n"
    << "    mutation_probability: 1.0 elitism: 1 } }\n"
    << "  variation { vector { crossover: NO_CROSSOVER mutation: GAUSSIAN gaussian_sigma: 0.1\n"
    << "    gene_probability: 0.05 } } }\n"
    << "migration { topology: NO_TOPOLOGY }\n"
    << "budget { evaluations: " << evaluations << " }\n"
    << "stats_every: 60\n"
    << "seed: 3\n";
  return t.str();
}

TEST(CpgSignalEndToEnd, DistributedRunImprovesAndItsBestNetworkReplaysExactly) {
  TestEnv env("cpg-signal");
  const auto job = env.write_file("job.textproto", signal_job("cpg-e2e", "MATSUOKA", 1800));
  const auto run_dir = env.dir() / "run";
  Process coordinator(env.dir(), "coordinator",
                      {"coordinator", job.string(), "--run-dir", run_dir.string(), "--quiet"});
  Process w0(env.dir(), "w0", {"worker", "--jobs", "cpg-e2e", "--name", "w0", "--exit-when-done"});
  Process w1(env.dir(), "w1", {"worker", "--jobs", "cpg-e2e", "--name", "w1", "--exit-when-done"});
  ASSERT_EQ(coordinator.wait(milliseconds(120000)), 0) << coordinator.err();
  w0.wait(milliseconds(10000));
  w1.wait(milliseconds(10000));

  const std::string summary = read_file(run_dir / "summary.json");
  EXPECT_EQ(json_number(summary, "evaluations"), 1800);
  const auto best = json_number(summary, "best");
  ASSERT_TRUE(best.has_value());
  const auto stats = read_csv(run_dir / "stats.csv");
  ASSERT_GE(stats.size(), 3u);
  const double first = std::stod(stats[1].at("best"));  // after the first generation
  EXPECT_GT(*best, first) << "no improvement over the first generation";
  // Better than silence (error 1/2 at most for a target normalised to [-1, 1] with mean ~0).
  EXPECT_GT(*best, 2.0);

  const std::string measures = read_file(run_dir / "best_path.json");
  EXPECT_EQ(json_number(measures, "fitness"), best);
  const auto error = json_number(measures, "error");
  ASSERT_TRUE(error.has_value());
  EXPECT_NEAR(1.0 / *error, *best, 1e-9 * *best);
  const auto csv = read_csv(run_dir / "best_path.csv");
  ASSERT_EQ(csv.size(), 200u);  // 2 cycles of 1 s sampled every 10 ms
  EXPECT_TRUE(csv[0].count("output") == 1 && csv[0].count("target") == 1);
  EXPECT_THAT(read_file(run_dir / "best_path.svg"), HasSubstr("<polyline"));
}

TEST(CpgSignalEndToEnd, AJobWithAnUnknownModelIsRefusedNamingIt) {
  TestEnv env("cpg-bad-model");
  const auto job = env.write_file("job.textproto", signal_job("cpg-bad", "hodgkin_huxley", 100));
  Process validate(env.dir(), "validate", {"validate", job.string()});
  ASSERT_EQ(validate.wait(milliseconds(30000)), 2);
  EXPECT_THAT(validate.err(), HasSubstr("job.textproto:2:"));
  EXPECT_THAT(validate.err(), HasSubstr("\"hodgkin_huxley\" for field \"model\". (valid values: "
                                        "MATSUOKA, EKEBERG, CTRNN, OSCILLATOR)"));
}

}  // namespace
}  // namespace evo::testing
