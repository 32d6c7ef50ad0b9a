// End-to-end: one job run by two coordinator shards (sharding.shards: 2) and real worker
// processes over real Cyclone DDS on loopback. Every migration of the ring crosses shards.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <signal.h>

#include "tests/support/harness.hpp"

namespace evo::testing {
namespace {

using std::chrono::milliseconds;
using ::testing::HasSubstr;

// 4 demes in a ring 0 -> 1 -> 2 -> 3 -> 0; shard 0 owns demes 0 and 2, shard 1 demes 1 and 3.
std::string sharded_job(const std::string& name, const std::string& problem,
                        const std::string& params, std::uint64_t budget,
                        std::uint64_t checkpoint_every) {
  std::ostringstream t;
  t << "name: \"" << name << "\"\n"
    << "problem { name: \"" << problem << "\" " << params << " }\n"
    << "demes {\n  count: 4\n  size: 40\n"
    << "  engine { steady_state { in_flight: 4 crossover_probability: 0.9 mutation_probability: 1 } }\n"
    << "  variation { vector { crossover: TWO_POINT mutation: GAUSSIAN gaussian_sigma: 0.05 } }\n"
    << "}\n"
    << "migration { topology: RING interval: 400 count: 4 selection: SELECT_BEST "
    << "replacement: REPLACE_WORST }\n"
    << "budget { evaluations: " << budget << " }\n"
    << "seed: 11\n"
    << "checkpoint { every_evaluations: " << checkpoint_every << " }\n"
    << "sharding { shards: 2 }\n";
  return t.str();
}

// `evo coordinator` of shard `k` into `run_dir`, and a worker of the job that exits with it.
std::vector<std::string> shard_args(const std::filesystem::path& job, int k,
                                    const std::filesystem::path& run_dir) {
  return {"coordinator", job.string(), "--shard", std::to_string(k), "--run-dir", run_dir.string()};
}
std::vector<std::string> worker_args(const std::string& job, const std::string& name) {
  return {"worker", "--jobs", job, "--name", name, "--exit-when-done"};
}

// Rows of a shard's migrations.csv that came from the other shard's demes.
std::size_t remote_rows(const std::filesystem::path& run_dir, int shard) {
  std::size_t rows = 0;
  for (const auto& row : read_csv(run_dir / "migrations.csv")) {
    const int from = std::stoi(row.at("from_deme"));
    const int to = std::stoi(row.at("to_deme"));
    EXPECT_EQ(to % 2, shard) << "a migration into another shard's deme";
    if (from % 2 != shard) ++rows;
  }
  return rows;
}

// Migrations out of a shard's demes at its end (the last rows of its stats.csv): the batches
// it sent, since every link of the ring leaves the shard.
double migrations_out(const std::filesystem::path& run_dir) {
  const auto rows = read_csv(run_dir / "stats.csv");
  double out = 0;
  for (const auto& row : rows) {
    if (row.at("evaluations") == rows.back().at("evaluations")) out += std::stod(row.at("migrations_out"));
  }
  return out;
}

// The lines of `log` that contain `needle`, each ending in a newline.
std::string lines_with(const std::string& log, const std::string& needle) {
  std::istringstream in(log);
  std::string out;
  for (std::string line; std::getline(in, line);) {
    if (line.find(needle) != std::string::npos) out += line + "\n";
  }
  return out;
}

TEST(ShardsEndToEnd, TwoShardsSpendTheExactBudgetAndApplyEveryMigrantBatchOnce) {
  TestEnv env("shards");
  const auto job = env.write_file(
      "job.textproto", sharded_job("e2e-shards", "bench.cost",
                                   "bench_cost { millis: 0.5 }", 16000, 2000));
  const auto s0 = env.dir() / "s0";
  const auto s1 = env.dir() / "s1";
  Process monitor(env.dir(), "monitor", {"monitor", "--jsonl", "--job", "e2e-shards", "--until-done"});
  Process shard0(env.dir(), "shard0", shard_args(job, 0, s0));
  Process shard1(env.dir(), "shard1", shard_args(job, 1, s1));
  // w0 serves shard 0 first, w1 shard 1 (the number a name ends with, modulo the shards).
  Process w0(env.dir(), "w0", worker_args("e2e-shards", "w0"));
  Process w1(env.dir(), "w1", worker_args("e2e-shards", "w1"));
  ASSERT_EQ(shard0.wait(milliseconds(90000)), 0) << shard0.err();
  ASSERT_EQ(shard1.wait(milliseconds(90000)), 0) << shard1.err();
  EXPECT_EQ(w0.wait(milliseconds(15000)), 0) << w0.err();
  EXPECT_EQ(w1.wait(milliseconds(15000)), 0) << w1.err();
  ASSERT_EQ(monitor.wait(milliseconds(15000)), 0) << monitor.err();

  // `evo monitor --job NAME` follows both shards, to the end of both, and sees each shard's
  // workers in its stats (relayed by the coordinator, for monitors that cannot discover them).
  const std::string seen = monitor.out();
  bool relayed0 = false;
  bool relayed1 = false;
  std::istringstream lines(seen);
  for (std::string line; std::getline(lines, line);) {
    if (line.find("\"topic\":\"stats\"") == std::string::npos) continue;
    relayed0 |= line.find("\"job\":\"e2e-shards.s0\"") != std::string::npos &&
                line.find("\"worker\":\"w0\"") != std::string::npos;
    relayed1 |= line.find("\"job\":\"e2e-shards.s1\"") != std::string::npos &&
                line.find("\"worker\":\"w1\"") != std::string::npos;
  }
  EXPECT_TRUE(relayed0) << seen.substr(0, 2000);
  EXPECT_TRUE(relayed1);
  EXPECT_GE(count_of(seen, "\"state\":\"DONE\""), 2u);

  // Each shard spends its half of the budget, exactly; together the job's.
  EXPECT_EQ(summary_value(s0, "evaluations"), 8000);
  EXPECT_EQ(summary_value(s1, "evaluations"), 8000);
  // On failure, the coordinators' warnings say which results were dropped and why.
  // A worker that served the other shard first and moved to its own may leave results on the
  // wire for tasks re-issued meanwhile: those second answers are late_results, expected; a
  // duplicate (a task answered twice without a re-issue) is not.
  EXPECT_LE(summary_value(s0, "late_results"), summary_value(s0, "reissued"));
  EXPECT_LE(summary_value(s1, "late_results"), summary_value(s1, "reissued"));
  EXPECT_EQ(summary_value(s0, "duplicates_dropped") + summary_value(s1, "duplicates_dropped"), 0)
      << "shard 0:\n" << lines_with(shard0.err(), "warn") << "shard 1:\n"
      << lines_with(shard1.err(), "warn");
  EXPECT_EQ(read_csv(s0 / "stats.csv").back().at("evaluations"), "8000");
  // Both shards had a worker of their own from the start.
  EXPECT_THAT(shard0.err(), HasSubstr("worker w0 joined"));
  EXPECT_THAT(shard1.err(), HasSubstr("worker w1 joined"));

  // Every deme migrates every 400 of its evaluations (about 4 000: 10 batches per link), all
  // of them to the other shard; each batch is applied once there, none lost.
  const double sent0 = summary_value(s0, "migrant_batches_sent");
  const double sent1 = summary_value(s1, "migrant_batches_sent");
  EXPECT_EQ(sent0, migrations_out(s0));
  EXPECT_EQ(sent1, migrations_out(s1));
  EXPECT_GE(sent0, 18);
  EXPECT_GE(sent1, 18);
  EXPECT_EQ(summary_value(s1, "migrant_batches_received"), sent0);
  EXPECT_EQ(summary_value(s0, "migrant_batches_received"), sent1);
  for (const auto& dir : {s0, s1}) {
    EXPECT_EQ(summary_value(dir, "migrant_batches_lost"), 0) << dir;
    EXPECT_EQ(summary_value(dir, "migrant_batches_duplicate"), 0) << dir;
    EXPECT_EQ(summary_value(dir, "migrant_batches_rejected"), 0) << dir;
    EXPECT_GT(summary_value(dir, "remote_migrants_in"), 0) << dir;
  }
  // Migrations are recorded where they arrive: every row of a shard's migrations.csv comes
  // from the other shard, one row per applied batch.
  EXPECT_EQ(static_cast<double>(remote_rows(s0, 0)), sent1);
  EXPECT_EQ(static_cast<double>(remote_rows(s1, 1)), sent0);
  EXPECT_EQ(summary_value(s0, "migrations"), sent1);
}

TEST(ShardsEndToEnd, EvoRunRunsEveryShardAndSumsTheJob) {
  TestEnv env("shardrun");
  const auto job = env.write_file(
      "job.textproto", sharded_job("e2e-shardrun", "bench.rastrigin",
                                   "bench_rastrigin { dimension: 10 }", 8000, 2000));
  const auto run_dir = env.dir() / "run";
  Process run(env.dir(), "run", {"run", job.string(), "--workers", "2", "--run-dir", run_dir.string(), "--quiet"});
  ASSERT_EQ(run.wait(milliseconds(90000)), 0) << run.err();
  EXPECT_EQ(summary_value(run_dir, "evaluations"), 8000);
  EXPECT_EQ(summary_value(run_dir / "s0", "evaluations"), 4000);
  EXPECT_EQ(summary_value(run_dir / "s1", "evaluations"), 4000);
  const double best = std::max(summary_value(run_dir / "s0", "best"),
                               summary_value(run_dir / "s1", "best"));
  EXPECT_EQ(summary_value(run_dir, "best"), best);
  EXPECT_THAT(read_file(run_dir / "summary.json"), HasSubstr("\"state\": \"DONE\""));
  EXPECT_EQ(summary_value(run_dir / "s0", "migrant_batches_received"),
            summary_value(run_dir / "s1", "migrant_batches_sent"));
  EXPECT_GT(summary_value(run_dir / "s1", "migrant_batches_sent"), 0);
}

TEST(ShardsEndToEnd, AShardKilledAndResumedFromItsCheckpointLosesNoEvaluationOrBatch) {
  TestEnv env("shardkill");
  const auto job = env.write_file(
      "job.textproto", sharded_job("e2e-shardkill", "bench.cost",
                                   "bench_cost { millis: 1 }", 8000, 500));
  const auto s0 = env.dir() / "s0";
  const auto s1 = env.dir() / "s1";
  Process shard0(env.dir(), "shard0", shard_args(job, 0, s0));
  auto first = std::make_unique<Process>(env.dir(), "shard1-first", shard_args(job, 1, s1));
  Process w0(env.dir(), "w0", worker_args("e2e-shardkill", "w0"));
  Process w1(env.dir(), "w1", worker_args("e2e-shardkill", "w1"));
  ASSERT_TRUE(eventually([&] { return recorded_evaluations(s1) >= 1500; }, milliseconds(60000)));
  first->kill(SIGKILL);
  first.reset();
  std::vector<std::string> resume = shard_args(job, 1, s1);
  resume.push_back("--resume");
  Process second(env.dir(), "shard1-second", resume);
  ASSERT_EQ(second.wait(milliseconds(120000)), 0) << second.err();
  ASSERT_EQ(shard0.wait(milliseconds(120000)), 0) << shard0.err();
  EXPECT_EQ(w0.wait(milliseconds(15000)), 0) << w0.err();
  EXPECT_EQ(w1.wait(milliseconds(15000)), 0) << w1.err();

  EXPECT_EQ(summary_value(s1, "resumes"), 1);
  EXPECT_EQ(summary_value(s0, "evaluations"), 4000);
  EXPECT_EQ(summary_value(s1, "evaluations"), 4000);
  EXPECT_EQ(read_csv(s1 / "stats.csv").back().at("evaluations"), "4000");
  // About 2 000 evaluations per deme, a migration every 400: 5 batches per link. Shard 0
  // kept every batch for the restarted shard (transient-local history) and the resumed
  // shard applied those its checkpoint did not hold, once each; shard 0 drops the resumed
  // shard's repeats of batches it already had.
  const double sent0 = summary_value(s0, "migrant_batches_sent");
  const double sent1 = summary_value(s1, "migrant_batches_sent");
  EXPECT_EQ(sent0, migrations_out(s0));
  EXPECT_EQ(sent1, migrations_out(s1));
  EXPECT_GE(sent0, 8);
  EXPECT_GE(sent1, 8);
  EXPECT_EQ(summary_value(s1, "migrant_batches_received"), sent0);
  EXPECT_EQ(summary_value(s0, "migrant_batches_received"), sent1);
  EXPECT_EQ(summary_value(s1, "migrant_batches_lost"), 0);
  EXPECT_EQ(summary_value(s0, "migrant_batches_lost"), 0);
}

}  // namespace
}  // namespace evo::testing
