// End-to-end: dispatch.reuse_identical over real Cyclone DDS with a real worker process. A
// generational deme whose children are often unchanged copies (mutation probability 0.5, no
// crossover) runs once with reuse and once without; the runs must be the same run, with
// fewer tasks sent to the worker. A coordinator killed with SIGKILL resumes with the results
// it had checkpointed.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <csignal>
#include <optional>
#include <regex>
#include <sstream>

#include "coordinator/checkpoint_file.hpp"
#include "proto/checkpoint.pb.h"
#include "tests/support/harness.hpp"

namespace evo::testing {
namespace {

using std::chrono::milliseconds;

std::string reuse_job(const std::string& name, bool reuse) {
  std::ostringstream t;
  t << "name: \"" << name << "\"\n"
    << "problem { name: \"bench.rastrigin\" bench_rastrigin { dimension: 6 } }\n"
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
  std::string last_status;  // the monitor's last evo/status sample of the reusing run
  for (const bool reuse : {false, true}) {
    const std::string name = reuse ? "e2e-reuse-on" : "e2e-reuse-off";
    const auto job = env.write_file(name + ".textproto", reuse_job(name, reuse));
    std::optional<Process> monitor;
    if (reuse) {
      monitor.emplace(env.dir(), "monitor",
                      std::vector<std::string>{"monitor", "--jsonl", "--job", name, "--until-done"});
    }
    Process coordinator(
        env.dir(), "coordinator-" + name,
        {"coordinator", job.string(), "--run-dir", (env.dir() / name).string(), "--quiet"});
    Process worker(env.dir(), "worker-" + name, {"worker", "--jobs", name, "--exit-when-done"});
    ASSERT_EQ(coordinator.wait(milliseconds(60000)), 0) << coordinator.err();
    ASSERT_EQ(worker.wait(milliseconds(10000)), 0) << worker.err();
    done[reuse] = tasks_done(worker.err());
    EXPECT_EQ(summary_value(env.dir() / name, "evaluations"), 4000);
    if (monitor) {
      ASSERT_EQ(monitor->wait(milliseconds(10000)), 0) << monitor->err();
      std::istringstream lines(monitor->out());
      for (std::string line; std::getline(lines, line);) {
        if (line.find("\"topic\":\"status\"") != std::string::npos) last_status = line;
      }
    }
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
  // The job's status (what `evo monitor` shows) carries the count and the dispatch cost.
  EXPECT_THAT(last_status, ::testing::HasSubstr("\"state\":\"DONE\""));
  EXPECT_THAT(last_status,
              ::testing::HasSubstr("\"reused\":" + std::to_string(static_cast<long>(reused)) + ","));
  std::smatch cost;
  ASSERT_TRUE(std::regex_search(last_status, cost, std::regex("\"mean_eval_seconds\":([0-9.e-]+)")))
      << last_status;
  EXPECT_GT(std::stod(cost[1]), 0.0);
  EXPECT_THAT(last_status, ::testing::HasSubstr("\"holding_cap\":"));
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

TEST(ReuseEndToEnd, LgpChildrenThatDifferOnlyInIntronsAreAnsweredAndTheRunIsUnchanged) {
  // Every child is mutated (one instruction changed) and none is an elite, so few children are
  // byte-identical to an evaluated genome; those whose mutation hit an intron have the same
  // effective programs as their parent (Problem::canonical) and are answered from it.
  TestEnv env("reuse-lgp");
  std::map<bool, long> done;
  for (const bool reuse : {false, true}) {
    const std::string name = reuse ? "e2e-reuse-lgp-on" : "e2e-reuse-lgp-off";
    std::ostringstream t;
    t << "name: \"" << name << "\"\n"
      << "problem { name: \"lgp.biped12\" lgp_biped12 { stop { max_time: 0.4 } } }\n"
      << "demes {\n  count: 1\n  size: 20\n"
      << "  engine { generational { tournament_size: 2 p_best: 1 crossover_probability: 0 "
      << "mutation_probability: 1 elitism: 0 } }\n"
      << "  variation { lgp { } }\n"
      << "}\n"
      << "budget { evaluations: 600 }\n"
      << "seed: 5\n"
      << (reuse ? "dispatch { reuse_identical: true }\n" : "");
    const auto job = env.write_file(name + ".textproto", t.str());
    Process coordinator(env.dir(), "coordinator-" + name,
                        {"coordinator", job.string(), "--run-dir", (env.dir() / name).string(), "--quiet"});
    Process worker(env.dir(), "worker-" + name, {"worker", "--jobs", name, "--exit-when-done"});
    ASSERT_EQ(coordinator.wait(milliseconds(120000)), 0) << coordinator.err();
    ASSERT_EQ(worker.wait(milliseconds(10000)), 0) << worker.err();
    done[reuse] = tasks_done(worker.err());
  }
  const auto off = env.dir() / "e2e-reuse-lgp-off";
  const auto on = env.dir() / "e2e-reuse-lgp-on";
  EXPECT_EQ(done[false], 600);
  const double reused = summary_value(on, "reused");
  // 184 of the 600 here; keyed by the genomes' own bytes, 1.
  EXPECT_GT(reused, 100);
  EXPECT_EQ(static_cast<double>(done[true]) + reused, 600);
  const std::string stats = read_file(off / "stats.csv");
  ASSERT_GT(stats.size(), 200u);
  EXPECT_EQ(stats, read_file(on / "stats.csv"));
  EXPECT_EQ(summary_value(off, "best"), summary_value(on, "best"));
}

TEST(ReuseEndToEnd, ReuseWithEvaluationNoiseIsRefusedNamingTheField) {
  TestEnv env("reuse-noise");
  const auto job = env.write_file(
      "job.textproto",
      "name: \"e2e-reuse-noise\"\n"
      "problem { name: \"gait.kondo17\" gait_kondo17 { noise { slip: 0.3 } } }\n"
      "demes { count: 1 size: 10 engine { generational { } } variation { gait { } } }\n"
      "budget { evaluations: 20 }\n"
      "dispatch {\n  reuse_identical: true\n}\n");
  Process validate(env.dir(), "validate", {"validate", job.string()});
  EXPECT_NE(validate.wait(milliseconds(30000)), 0);
  EXPECT_THAT(validate.err(),
              ::testing::HasSubstr("job.textproto:6: dispatch.reuse_identical: problem "
                                   "gait.kondo17 as configured draws from the task seed"));
}

TEST(ReuseEndToEnd, AKilledCoordinatorResumesWithTheResultsItHadCheckpointed) {
  TestEnv env("reuse-resume");
  // bench.cost burns 3 ms an evaluation so that the run is still going when it is killed.
  std::string text = reuse_job("e2e-reuse-resume", true);
  text = std::regex_replace(text, std::regex("problem \\{[^\n]*\\}"),
                            "problem { name: \"bench.cost\" bench_cost { millis: 3 dimension: 6 } "
                            "}");
  text += "checkpoint { every_evaluations: 400 }\n";
  ASSERT_NE(text.find("bench.cost"), std::string::npos);
  const auto job = env.write_file("job.textproto", text);
  const auto run_dir = env.dir() / "run";
  Process worker(env.dir(), "worker", {"worker", "--jobs", "e2e-reuse-resume", "--idle-exit", "60"});
  {
    Process first(env.dir(), "first",
                  {"coordinator", job.string(), "--run-dir", run_dir.string()});
    ASSERT_TRUE(eventually([&] { return recorded_evaluations(run_dir) >= 1600; },
                           milliseconds(60000)))
        << first.err();
    first.kill(SIGKILL);
    first.wait(milliseconds(5000));
  }
  ASSERT_LT(recorded_evaluations(run_dir), 4000u) << "the run finished before the kill";
  const proto::Checkpoint crashed =
      coordinator::decode_checkpoint(read_file(run_dir / "checkpoint.pb"), "checkpoint.pb");
  // The checkpoint holds the recent results, one entry per distinct genome walked, and the
  // count of tasks answered from them.
  const int held = crashed.reuse().fitness_size();
  EXPECT_GT(held, 100);
  EXPECT_EQ(crashed.reuse().key_a_size(), held);
  EXPECT_EQ(crashed.reuse().key_b_size(), held);
  EXPECT_GT(crashed.reused(), 100u);
  EXPECT_LT(static_cast<std::uint64_t>(held) + crashed.reused(), crashed.evaluations() + 1);

  Process second(env.dir(), "second",
                 {"coordinator", job.string(), "--run-dir", run_dir.string(), "--resume"});
  ASSERT_EQ(second.wait(milliseconds(120000)), 0) << second.err();
  EXPECT_THAT(second.err(), ::testing::HasSubstr(std::to_string(held) +
                                                 " recent results restored"));
  EXPECT_EQ(summary_value(run_dir, "evaluations"), 4000);
  // The count goes on from the checkpoint's instead of starting again at 0.
  EXPECT_GT(summary_value(run_dir, "reused"), static_cast<double>(crashed.reused()));
}

}  // namespace
}  // namespace evo::testing
