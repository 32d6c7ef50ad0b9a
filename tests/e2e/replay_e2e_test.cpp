// End-to-end: a finished run leaves a picture of its best genome, and `evo replay`
// re-simulates that genome to the fitness the run recorded.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sstream>

#include "tests/support/harness.hpp"

namespace evo::testing {
namespace {

using std::chrono::milliseconds;
using ::testing::HasSubstr;

// A short uf.apartment SUF job: one deme of 30, 900 evaluations (30 generations).
std::string apartment_job(const std::string& name) {
  std::ostringstream t;
  t << "name: \"" << name << "\"\n"
    << "problem { name: \"uf.apartment\"\n"
    << "  uf_apartment { degree: 3 arena: \"uf/arenas/apartment.arena\" } }\n"
    << "demes { count: 1 size: 30\n"
    << "  engine { generational { tournament_size: 5 p_best: 0.7 crossover_probability: 0.5\n"
    << "    mutation_probability: 1.0 elitism: 1 } }\n"
    << "  variation { utility { method: SUF mutation_scale: 3 } } }\n"
    << "migration { topology: NO_TOPOLOGY }\n"
    << "budget { evaluations: 900 }\n"
    << "seed: 5\n";
  return t.str();
}

TEST(ReplayEndToEnd, DistributedApartmentRunLeavesAPictureAndReplayReproducesTheBest) {
  TestEnv env("replay");
  const auto job = env.write_file("job.textproto", apartment_job("replay-apt"));
  const auto run_dir = env.dir() / "run";
  Process coordinator(env.dir(), "coordinator",
                      {"coordinator", job.string(), "--run-dir", run_dir.string()});
  Process w0(env.dir(), "w0", {"worker", "--jobs", "replay-apt", "--name", "w0", "--exit-when-done"});
  Process w1(env.dir(), "w1", {"worker", "--jobs", "replay-apt", "--name", "w1", "--exit-when-done"});
  ASSERT_EQ(coordinator.wait(milliseconds(120000)), 0) << coordinator.err();
  w0.wait(milliseconds(10000));
  w1.wait(milliseconds(10000));
  EXPECT_THAT(coordinator.err(), HasSubstr("best_path.svg"));

  const std::string svg = read_file(run_dir / "best_path.svg");
  EXPECT_THAT(svg, HasSubstr("<svg"));
  EXPECT_THAT(svg, HasSubstr("<polyline"));  // the path (walls are <line>s)
  EXPECT_GT(read_csv(run_dir / "best_path.csv").size(), 10u);

  const auto best = json_number(read_file(run_dir / "summary.json"), "best");
  ASSERT_TRUE(best.has_value());
  EXPECT_EQ(json_number(read_file(run_dir / "best_path.json"), "fitness"), best);
  // Evolution, not luck: the best of the 30 random genomes of generation 0 is a 10-point
  // robot (it drives into the first wall after a few stays); 29 generations later the best
  // explores for more than 30 s (41.8 at this seed).
  const auto stats = read_csv(run_dir / "stats.csv");
  ASSERT_GE(stats.size(), 3u);
  const double random_best = std::stod(stats[1].at("best"));
  EXPECT_EQ(stats[1].at("evaluations"), "30");
  EXPECT_GT(*best, 30.0);
  EXPECT_GT(*best, 3.0 * random_best) << "generation 0's best " << random_best;

  const auto out = env.dir() / "replayed";
  Process replay(env.dir(), "replay", {"replay", run_dir.string(), "--out", out.string()});
  ASSERT_EQ(replay.wait(milliseconds(60000)), 0) << replay.err();
  EXPECT_EQ(json_number(read_file(out / "best_path.json"), "fitness"), best) << replay.out();
  EXPECT_THAT(replay.out(), HasSubstr("fitness "));
  EXPECT_THAT(read_file(out / "best_path.svg"), HasSubstr("<svg"));

  // The two-file form with the BestIndividual file.
  const auto out2 = env.dir() / "replayed2";
  Process replay2(env.dir(), "replay2", {"replay", (run_dir / "job.textproto").string(),
                                         (run_dir / "best.textproto").string(), "--out", out2.string()});
  ASSERT_EQ(replay2.wait(milliseconds(60000)), 0) << replay2.err();
  EXPECT_EQ(json_number(read_file(out2 / "best_path.json"), "fitness"), best);

  // The run folder in place of its job file, with a genome file from elsewhere.
  const auto out3 = env.dir() / "replayed3";
  std::filesystem::copy_file(run_dir / "best.textproto", env.dir() / "pinned.textproto");
  Process replay3(env.dir(), "replay3",
                  {"replay", run_dir.string(), (env.dir() / "pinned.textproto").string(), "--out", out3.string()});
  ASSERT_EQ(replay3.wait(milliseconds(60000)), 0) << replay3.err();
  EXPECT_EQ(json_number(read_file(out3 / "best_path.json"), "fitness"), best);
}

// Paper IV over DDS: uf.guard (p = 1, 18 coefficients) with a coordinator and 2 workers;
// the best guard's patrol replays to the recorded fitness and is drawn over the guard arena.
TEST(ReplayEndToEnd, DistributedGuardRunReplaysItsBestPatrol) {
  TestEnv env("replay-guard");
  const auto job = env.write_file(
      "job.textproto",
      "name: \"replay-guard\"\n"
      "problem { name: \"uf.guard\"\n"
      "  uf_guard { degree: 1 arena: \"uf/arenas/guard.arena\" } }\n"
      "demes { count: 1 size: 20\n"
      "  engine { generational { tournament_size: 2 p_best: 0.7 crossover_probability: 0.8\n"
      "    mutation_probability: 1.0 elitism: 1 } }\n"
      "  variation { utility { method: SUF mutation_scale: 3 } } }\n"
      "migration { topology: NO_TOPOLOGY }\n"
      "budget { evaluations: 400 }\n"
      "seed: 6\n");
  const auto run_dir = env.dir() / "run";
  Process coordinator(env.dir(), "coordinator",
                      {"coordinator", job.string(), "--run-dir", run_dir.string(), "--quiet"});
  Process w0(env.dir(), "w0", {"worker", "--jobs", "replay-guard", "--name", "w0", "--exit-when-done"});
  Process w1(env.dir(), "w1", {"worker", "--jobs", "replay-guard", "--name", "w1", "--exit-when-done"});
  ASSERT_EQ(coordinator.wait(milliseconds(120000)), 0) << coordinator.err();
  w0.wait(milliseconds(10000));
  w1.wait(milliseconds(10000));
  const std::string summary = read_file(run_dir / "summary.json");
  EXPECT_EQ(json_number(summary, "evaluations"), 400);
  const auto best = json_number(summary, "best");
  ASSERT_TRUE(best.has_value());
  const auto stats = read_csv(run_dir / "stats.csv");
  ASSERT_GE(stats.size(), 3u);
  EXPECT_GE(*best, std::stod(stats[1].at("best")));  // elitism: never below the first generation
  EXPECT_EQ(json_number(read_file(run_dir / "best_path.json"), "fitness"), best);
  const std::string svg = read_file(run_dir / "best_path.svg");
  EXPECT_THAT(svg, HasSubstr("<polyline"));
  // Both workers took part.
  EXPECT_THAT(w0.err(), ::testing::ContainsRegex("exits: [1-9][0-9]* tasks done"));
  EXPECT_THAT(w1.err(), ::testing::ContainsRegex("exits: [1-9][0-9]* tasks done"));
}

TEST(ReplayEndToEnd, BenchmarkRunHasNothingToReplay) {
  TestEnv env("replay-bench");
  const auto job = env.write_file(
      "job.textproto",
      "name: \"replay-bench\"\nproblem { name: \"bench.rastrigin\" bench_rastrigin { dimension: 4 } }\n"
      "demes { count: 1 size: 20 engine { steady_state { in_flight: 4 crossover_probability: 0.9 "
      "mutation_probability: 1 } }\n variation { vector { crossover: TWO_POINT mutation: GAUSSIAN "
      "gaussian_sigma: 0.05 } } }\nmigration { topology: NO_TOPOLOGY }\nbudget { evaluations: 400 }\nseed: 3\n");
  const auto run_dir = env.dir() / "run";
  Process run(env.dir(), "run", {"run", job.string(), "--workers", "1", "--run-dir", run_dir.string(), "--quiet"});
  ASSERT_EQ(run.wait(milliseconds(60000)), 0) << run.err();
  EXPECT_FALSE(std::filesystem::exists(run_dir / "best_path.svg"));
  Process replay(env.dir(), "replay", {"replay", run_dir.string()});
  ASSERT_EQ(replay.wait(milliseconds(30000)), 0) << replay.err();
  EXPECT_THAT(replay.out(), HasSubstr("nothing to replay"));
}

TEST(ReplayEndToEnd, ScheduleFlagsReplaceAJobsSchedulesAndSetComesFirst) {
  TestEnv env("replay-schedule");
  const auto genome = source_dir() / "examples/cpg/genomes/pd_exact_stop_go.textproto";
  const auto job = source_dir() / "examples/cpg/pd_exact.textproto";
  const std::vector<std::string> sets = {"--set", "problem.cpg_biped14.max_time=3", "--set",
                                         "problem.cpg_biped14.modulation.schedules=[\"1 stop\", \"0 bias=1\"]"};
  std::vector<std::string> plain_args = {"replay", job.string(), genome.string(), "--out", (env.dir() / "a").string()};
  plain_args.insert(plain_args.end(), sets.begin(), sets.end());
  Process plain(env.dir(), "plain", plain_args);
  ASSERT_EQ(plain.wait(milliseconds(60000)), 0) << plain.err();
  // --schedule replaces the job's schedules; a switch genome given with --set is seen by it.
  std::vector<std::string> switch_args = {"replay", job.string(), genome.string(), "--out", (env.dir() / "b").string(),
                                          "--set", "problem.cpg_biped14.modulation.switch_genome=" + genome.string(),
                                          "--schedule", "1 switch"};
  switch_args.insert(switch_args.end(), sets.begin(), sets.end());
  Process switched(env.dir(), "switched", switch_args);
  ASSERT_EQ(switched.wait(milliseconds(60000)), 0) << switched.err();
  const auto rows = read_csv(env.dir() / "b" / "best_path_speed.csv");
  ASSERT_GT(rows.size(), 300u);
  EXPECT_EQ(rows[100].at("network"), "0");
  EXPECT_EQ(rows[300].at("network"), "1");
  // Only one of the job's schedules was replayed before: the stop at 1 s.
  const auto before = read_csv(env.dir() / "a" / "best_path_speed.csv");
  ASSERT_GT(before.size(), 300u);
  EXPECT_EQ(before[300].at("bias_scale"), "0");
}

TEST(ReplayEndToEnd, MissingOrBadFilesAreNamed) {
  TestEnv env("replay-bad");
  const auto empty = env.dir() / "empty";
  std::filesystem::create_directories(empty);
  Process missing(env.dir(), "missing", {"replay", empty.string()});
  ASSERT_EQ(missing.wait(milliseconds(30000)), 2);
  EXPECT_THAT(missing.err(), HasSubstr("job.textproto"));

  const auto job = env.write_file("job.textproto", apartment_job("bad"));
  const auto genome = env.write_file("genome.textproto", "no_such_field: 1\n");
  Process bad(env.dir(), "bad", {"replay", job.string(), genome.string()});
  ASSERT_EQ(bad.wait(milliseconds(30000)), 2);
  EXPECT_THAT(bad.err(), HasSubstr("genome.textproto"));

  // A flag's number is read whole: "60s" is an error naming the flag, not 60.
  Process typo(env.dir(), "typo",
               {"replay", (source_dir() / "examples/lgp-bipeds/hips_stage1_welded.textproto").string(),
                (source_dir() / "examples/lgp-bipeds/genomes/hips_stage1_steps.textproto").string(), "--out",
                (env.dir() / "typo").string(), "--duration", "60s"});
  ASSERT_EQ(typo.wait(milliseconds(30000)), 2);
  EXPECT_THAT(typo.err(), HasSubstr("--duration: '60s' is not a number"));
}

}  // namespace
}  // namespace evo::testing
