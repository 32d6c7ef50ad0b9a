// End-to-end: a distributed gait.kondo17 run (Paper VII) over DDS, coordinator + 2 workers:
// generational, mutation only, seeded with the standard gait; the best gait's replay
// reproduces its fitness and writes the states table and joint plots.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sstream>

#include "tests/support/harness.hpp"

namespace evo::testing {
namespace {

using std::chrono::milliseconds;
using ::testing::HasSubstr;

std::string gait_job(const std::string& name, int evaluations) {
  std::ostringstream t;
  // A 0.2 m course keeps the test short (T_SG about 17 s of simulated time).
  t << "name: \"" << name << "\"\n"
    << "problem { name: \"gait.kondo17\" gait_kondo17 { distance: 0.2 } }\n"
    << "demes { count: 1 size: 8\n"
    << "  engine { generational { tournament_size: 2 crossover_probability: 0\n"
    << "    mutation_probability: 1 elitism: 1 } }\n"
    << "  variation { gait {} } }\n"
    << "budget { evaluations: " << evaluations << " }\n"
    << "stats_every: 8\n"
    << "seed: 3\n";
  return t.str();
}

TEST(GaitKondo17EndToEnd, DistributedRunFromTheStandardGaitReplaysItsBestExactly) {
  TestEnv env("gait-kondo17");
  const auto job = env.write_file("job.textproto", gait_job("gait-e2e", 15));
  const auto run_dir = env.dir() / "run";
  Process coordinator(env.dir(), "coordinator",
                      {"coordinator", job.string(), "--run-dir", run_dir.string(), "--quiet"});
  Process w0(env.dir(), "w0", {"worker", "--jobs", "gait-e2e", "--name", "w0", "--exit-when-done"});
  Process w1(env.dir(), "w1", {"worker", "--jobs", "gait-e2e", "--name", "w1", "--exit-when-done"});
  ASSERT_EQ(coordinator.wait(milliseconds(240000)), 0) << coordinator.err();
  w0.wait(milliseconds(10000));
  w1.wait(milliseconds(10000));

  const std::string summary = read_file(run_dir / "summary.json");
  EXPECT_EQ(json_number(summary, "evaluations"), 15);
  const auto best = json_number(summary, "best");
  ASSERT_TRUE(best.has_value());
  // Mutated copies of the standard gait: the best walks the course (fitness near 1, far above
  // the 0.1 of a gait that misses the gate).
  EXPECT_GT(*best, 0.5);
  EXPECT_EQ(json_number(read_file(run_dir / "best_path.json"), "fitness"), best);
  EXPECT_THAT(read_file(run_dir / "best_path_states.csv"), HasSubstr("state,phi1,"));
  EXPECT_THAT(read_file(run_dir / "best_path_joints.svg"), HasSubstr("angle vs angular velocity"));
  EXPECT_THAT(read_file(run_dir / "best.textproto"), HasSubstr("gait"));
}

}  // namespace
}  // namespace evo::testing
