// End-to-end: a coordinator and real worker processes over real Cyclone DDS on loopback.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <google/protobuf/text_format.h>

#include <signal.h>

#include <map>
#include <regex>

#include "proto/evo.pb.h"
#include "tests/support/harness.hpp"

namespace evo::testing {
namespace {

using std::chrono::milliseconds;
using std::chrono::seconds;
using ::testing::HasSubstr;

struct JobOptions {
  std::string name = "e2e";
  std::string problem = "bench.rastrigin";
  std::string params = "bench_rastrigin { dimension: 10 }";
  std::uint64_t budget = 20000;
  bool synchronous = false;
  std::uint64_t seed = 7;
  std::uint64_t checkpoint_every = 2000;
  std::uint32_t in_flight = 4;
  std::string budget_extra{};  // more fields of the budget message
};

std::string job_text(const JobOptions& o) {
  std::ostringstream t;
  t << "name: \"" << o.name << "\"\n"
    << "problem { name: \"" << o.problem << "\" " << o.params << " }\n"
    << "demes {\n  count: 4\n  size: 40\n"
    << "  engine { steady_state { in_flight: " << o.in_flight
    << " crossover_probability: 0.9 mutation_probability: 1 } }\n"
    << "  variation { vector { crossover: TWO_POINT mutation: GAUSSIAN gaussian_sigma: 0.05 } }\n"
    << "}\n"
    << "migration { topology: RING interval: 400 count: 4 selection: SELECT_BEST "
    << "replacement: REPLACE_WORST synchronous: " << (o.synchronous ? "true" : "false") << " }\n"
    << "budget { evaluations: " << o.budget << " " << o.budget_extra << " }\n"
    << "seed: " << o.seed << "\n"
    << "checkpoint { every_evaluations: " << o.checkpoint_every << " }\n";
  return t.str();
}


TEST(IslandModelEndToEnd, ThreeWorkersSpendTheExactBudgetAndMigrate) {
  TestEnv env("ring3");
  const auto job = env.write_file("job.textproto", job_text({.name = "e2e-ring3"}));
  const auto run_dir = env.dir() / "run";
  Process monitor(env.dir(), "monitor", {"monitor", "--jsonl", "--job", "e2e-ring3", "--until-done"});
  Process coordinator(env.dir(), "coordinator",
                      {"coordinator", job.string(), "--run-dir", run_dir.string()});
  std::vector<std::unique_ptr<Process>> workers;
  for (int i = 0; i < 3; ++i) {
    workers.push_back(std::make_unique<Process>(
        env.dir(), "worker" + std::to_string(i),
        std::vector<std::string>{"worker", "--jobs", "e2e-ring3", "--name", "w" + std::to_string(i),
                                 "--exit-when-done"}));
  }
  ASSERT_EQ(coordinator.wait(milliseconds(60000)), 0) << coordinator.err();
  for (auto& w : workers) EXPECT_EQ(w->wait(milliseconds(10000)), 0) << w->err();
  ASSERT_EQ(monitor.wait(milliseconds(10000)), 0) << monitor.err();

  EXPECT_EQ(summary_value(run_dir, "evaluations"), 20000);
  EXPECT_EQ(summary_value(run_dir, "duplicates_dropped"), 0);
  // Every worker did part of the work.
  for (auto& w : workers) EXPECT_THAT(w->err(), ::testing::Not(HasSubstr(" 0 tasks done")));

  // Migrations, counted from what the monitor saw on evo/migrations.
  const std::string seen = monitor.out();
  const std::size_t migrations = count_of(seen, "\"topic\":\"migrations\"");
  EXPECT_GT(migrations, 0u);
  EXPECT_EQ(static_cast<double>(migrations), summary_value(run_dir, "migrations"));
  EXPECT_EQ(read_csv(run_dir / "migrations.csv").size(), migrations);

  // The best beats the best of the initial populations (the stats row at 4 x 40 evaluations).
  double initial_best = -1e300;
  for (const auto& row : read_csv(run_dir / "stats.csv")) {
    if (row.at("evaluations") == "160") initial_best = std::max(initial_best, std::stod(row.at("best")));
  }
  ASSERT_GT(initial_best, -1e300);
  EXPECT_GT(summary_value(run_dir, "best"), initial_best + 1.0);
  // The last stats row is at the exact budget.
  EXPECT_EQ(read_csv(run_dir / "stats.csv").back().at("evaluations"), "20000");
}

TEST(IslandModelEndToEnd, WorkerStartedDuringTheJobGetsTasksWithinTwoSeconds) {
  TestEnv env("late");
  const auto job = env.write_file(
      "job.textproto", job_text({.name = "e2e-late", .problem = "bench.cost",
                                 .params = "bench_cost { millis: 2 }",
                                 .budget = 2500}));
  Process coordinator(env.dir(), "coordinator",
                      {"coordinator", job.string(), "--run-dir", (env.dir() / "run").string()});
  Process first(env.dir(), "first", {"worker", "--jobs", "e2e-late", "--name", "first", "--exit-when-done"});
  ASSERT_TRUE(eventually([&] { return first.err().find("first task") != std::string::npos; },
                         milliseconds(10000)));
  Process late(env.dir(), "late", {"worker", "--jobs", "e2e-late", "--name", "late", "--exit-when-done"});
  ASSERT_EQ(coordinator.wait(milliseconds(60000)), 0) << coordinator.err();
  ASSERT_EQ(late.wait(milliseconds(10000)), 0);
  const std::string log = late.err();
  std::smatch match;
  ASSERT_TRUE(std::regex_search(log, match, std::regex("first task of job e2e-late (\\d+) ms after discovering")))
      << log;
  EXPECT_LT(std::stoi(match[1]), 2000);
  EXPECT_THAT(coordinator.err(), HasSubstr("worker late joined"));
}

TEST(IslandModelEndToEnd, SameSeedAndOneWorkerGiveIdenticalStatsEmbeddedAndDistributed) {
  TestEnv env("repro");
  const auto job = env.write_file("job.textproto", job_text({.name = "e2e-repro", .budget = 8000}));
  auto embedded = [&](const std::string& dir) {
    Process run(env.dir(), "run-" + dir,
                {"run", job.string(), "--workers", "1", "--run-dir", (env.dir() / dir).string(), "--quiet"});
    EXPECT_EQ(run.wait(milliseconds(60000)), 0) << run.err();
  };
  embedded("a");
  embedded("b");
  {
    Process coordinator(env.dir(), "coordinator",
                        {"coordinator", job.string(), "--run-dir", (env.dir() / "c").string(), "--quiet"});
    Process worker(env.dir(), "worker", {"worker", "--jobs", "e2e-repro", "--exit-when-done"});
    ASSERT_EQ(coordinator.wait(milliseconds(60000)), 0) << coordinator.err();
    worker.wait(milliseconds(10000));
  }
  const std::string a = read_file(env.dir() / "a" / "stats.csv");
  ASSERT_GT(a.size(), 1000u);
  EXPECT_EQ(a, read_file(env.dir() / "b" / "stats.csv"));
  EXPECT_EQ(a, read_file(env.dir() / "c" / "stats.csv"));
  EXPECT_EQ(read_file(env.dir() / "a" / "stats.jsonl"), read_file(env.dir() / "c" / "stats.jsonl"));
  EXPECT_EQ(read_file(env.dir() / "a" / "migrations.csv"), read_file(env.dir() / "c" / "migrations.csv"));
  EXPECT_EQ(read_file(env.dir() / "a" / "best.textproto"), read_file(env.dir() / "b" / "best.textproto"));
}

TEST(IslandModelEndToEnd, AFinishedRunResumedWithARaisedBudgetGoesOnToIt) {
  TestEnv env("extend");
  const auto job = env.write_file("job.textproto", job_text({.name = "e2e-extend", .budget = 4000}));
  const auto dir = env.dir() / "run";
  auto run = [&](const std::string& label, std::vector<std::string> extra) {
    // Not --quiet: the resume's info line is checked.
    std::vector<std::string> args{"run", job.string(), "--workers", "1", "--run-dir", dir.string()};
    args.insert(args.end(), extra.begin(), extra.end());
    Process p(env.dir(), label, args);
    const auto code = p.wait(milliseconds(60000));
    return std::pair{code.value_or(-1), p.err()};
  };
  ASSERT_EQ(run("first", {}).first, 0);
  ASSERT_EQ(summary_value(dir, "evaluations"), 4000);
  const double best_before = summary_value(dir, "best");
  const auto [code, log] = run("extended", {"--resume", "--set", "budget.evaluations=7000"});
  ASSERT_EQ(code, 0) << log;
  EXPECT_THAT(log, HasSubstr("--resume raises the budget from 4000 to 7000 evaluations"));
  EXPECT_EQ(summary_value(dir, "evaluations"), 7000);
  EXPECT_EQ(summary_value(dir, "resumes"), 1);
  EXPECT_EQ(summary_value(dir, "resumed_from"), 4000);
  EXPECT_GE(summary_value(dir, "best"), best_before);  // steady state: the best is never replaced
  EXPECT_THAT(read_file(dir / "job.textproto"), HasSubstr("evaluations: 7000"));
  // The stats read as one run: each deme's evaluation points strictly increase.
  std::map<std::string, long> last;
  for (const auto& row : read_csv(dir / "stats.csv")) {
    const long e = std::stol(row.at("evaluations"));
    if (last.count(row.at("deme")) > 0) {
      EXPECT_GT(e, last[row.at("deme")]);
    }
    last[row.at("deme")] = e;
  }
  EXPECT_EQ(last["0"], 7000);
  // A lower budget, or any other change, is another job: refused, the folder untouched.
  const auto lower = run("lower", {"--resume", "--set", "budget.evaluations=5000"});
  EXPECT_NE(lower.first, 0);
  EXPECT_THAT(lower.second, HasSubstr("only budget.evaluations may be raised"));
  const auto other = run("other", {"--resume", "--set", "budget.evaluations=9000", "--set", "seed=8"});
  EXPECT_NE(other.first, 0);
  EXPECT_THAT(other.second, HasSubstr("the job differs"));
  EXPECT_EQ(summary_value(dir, "evaluations"), 7000);
}

TEST(IslandModelEndToEnd, SynchronousModeWaitsAtBarriersAndAsynchronousDoesNot) {
  TestEnv env("sync");
  auto run = [&](bool synchronous) {
    const std::string name = synchronous ? "e2e-sync" : "e2e-async";
    const auto job = env.write_file(name + ".textproto",
                                    job_text({.name = name, .budget = 8000, .synchronous = synchronous}));
    const auto dir = env.dir() / name;
    Process p(env.dir(), name, {"run", job.string(), "--workers", "2", "--run-dir", dir.string(), "--quiet"});
    EXPECT_EQ(p.wait(milliseconds(60000)), 0) << p.err();
    double waits = 0;
    for (const auto& row : read_csv(dir / "stats.csv")) {
      if (row.at("evaluations") == "8000") waits += std::stod(row.at("barrier_waits"));
    }
    EXPECT_EQ(summary_value(dir, "evaluations"), 8000);
    EXPECT_GT(summary_value(dir, "migrations"), 0);
    return waits;
  };
  EXPECT_GT(run(true), 0.0);
  EXPECT_EQ(run(false), 0.0);
}

TEST(IslandModelEndToEnd, TwoJobsOnOneDomainNeverMix) {
  TestEnv env("twojobs");
  const auto rastrigin = env.write_file("a.textproto", job_text({.name = "mix-a", .budget = 6000}));
  const auto sinc = env.write_file(
      "b.textproto", job_text({.name = "mix-b", .problem = "bench.sinc", .params = "", .budget = 6000}));
  Process a(env.dir(), "a", {"coordinator", rastrigin.string(), "--run-dir", (env.dir() / "a").string()});
  Process b(env.dir(), "b", {"coordinator", sinc.string(), "--run-dir", (env.dir() / "b").string()});
  // Workers without a job filter serve whichever job they find, one job at a time.
  Process w0(env.dir(), "w0", {"worker", "--name", "w0", "--idle-exit", "3"});
  Process w1(env.dir(), "w1", {"worker", "--name", "w1", "--idle-exit", "3"});
  Process w2(env.dir(), "w2", {"worker", "--jobs", "mix-b", "--name", "w2", "--exit-when-done"});
  ASSERT_EQ(a.wait(milliseconds(60000)), 0) << a.err();
  ASSERT_EQ(b.wait(milliseconds(60000)), 0) << b.err();
  for (const char* run : {"a", "b"}) {
    const auto dir = env.dir() / run;
    EXPECT_EQ(summary_value(dir, "evaluations"), 6000) << run;
    EXPECT_EQ(summary_value(dir, "rejected_foreign"), 0) << run;
    EXPECT_EQ(summary_value(dir, "duplicates_dropped"), 0) << run;
  }
  // Each job's best genome has its own problem's shape: 10 genes vs 2.
  auto genes_of_best = [&](const char* run) {
    proto::BestIndividual best;
    EXPECT_TRUE(google::protobuf::TextFormat::ParseFromString(
        read_file(env.dir() / run / "best.textproto"), &best)) << run;
    return best.genome().real().values_size();
  };
  EXPECT_EQ(genes_of_best("a"), 10);
  EXPECT_EQ(genes_of_best("b"), 2);
  // sinc's maximum is 1: the best of job b is a sinc value, not a Rastrigin one.
  EXPECT_GT(summary_value(env.dir() / "b", "best"), 0.9);
  EXPECT_LE(summary_value(env.dir() / "b", "best"), 1.0);
}

TEST(IslandModelEndToEnd, SecondCoordinatorForARunningJobNameIsRefused) {
  TestEnv env("dupname");
  const auto job = env.write_file(
      "job.textproto", job_text({.name = "dup", .problem = "bench.cost",
                                 .params = "bench_cost { millis: 2 }", .budget = 100000}));
  Process first(env.dir(), "first", {"coordinator", job.string(), "--run-dir", (env.dir() / "1").string()});
  ASSERT_TRUE(eventually([&] { return first.err().find("run folder") != std::string::npos; },
                         milliseconds(10000)));
  Process second(env.dir(), "second", {"coordinator", job.string(), "--run-dir", (env.dir() / "2").string()});
  EXPECT_EQ(second.wait(milliseconds(20000)), 2);
  EXPECT_THAT(second.err(), HasSubstr("job dup is already running on this DDS domain"));
  EXPECT_TRUE(first.running());
  // `evo status` reads the running job's transient-local status.
  Process status(env.dir(), "status", {"status", "--job", "dup", "--wait", "5"});
  EXPECT_EQ(status.wait(milliseconds(10000)), 0) << status.err();
  EXPECT_THAT(status.out(), HasSubstr("\"state\":\"RUNNING\""));
  EXPECT_THAT(status.out(), HasSubstr("\"budget\":100000"));
  first.kill(SIGTERM);
  EXPECT_EQ(first.wait(milliseconds(10000)), 1);  // interrupted: resumable, not done
  EXPECT_THAT(read_file(env.dir() / "1" / "summary.json"), HasSubstr("INTERRUPTED"));
}

TEST(IslandModelEndToEnd, TargetFitnessAndWallTimeEndTheJob) {
  TestEnv env("stops");
  // bench.sinc's maximum is 1: a target of 0.99 is reached long before 10^6 evaluations.
  const auto target = env.write_file(
      "target.textproto",
      job_text({.name = "stop-target", .problem = "bench.sinc", .params = "", .budget = 1000000,
                .budget_extra = "target_fitness: 0.99"}));
  Process a(env.dir(), "a", {"run", target.string(), "--workers", "1", "--run-dir", (env.dir() / "a").string(), "--quiet"});
  ASSERT_EQ(a.wait(milliseconds(60000)), 0) << a.err();
  EXPECT_THAT(read_file(env.dir() / "a" / "summary.json"), HasSubstr("\"stop_reason\": \"target\""));
  EXPECT_GE(summary_value(env.dir() / "a", "best"), 0.99);
  EXPECT_LT(summary_value(env.dir() / "a", "evaluations"), 1000000);

  const auto wall = env.write_file(
      "wall.textproto",
      job_text({.name = "stop-wall", .problem = "bench.cost",
                .params = "bench_cost { millis: 2 }", .budget = 1000000,
                .budget_extra = "wall_seconds: 2"}));
  Process b(env.dir(), "b", {"run", wall.string(), "--workers", "1", "--run-dir", (env.dir() / "b").string(), "--quiet"});
  ASSERT_EQ(b.wait(milliseconds(60000)), 0) << b.err();
  EXPECT_THAT(read_file(env.dir() / "b" / "summary.json"), HasSubstr("\"stop_reason\": \"wall_time\""));
  EXPECT_GE(summary_value(env.dir() / "b", "wall_seconds"), 2.0);
  EXPECT_LT(summary_value(env.dir() / "b", "wall_seconds"), 20.0);
}

TEST(IslandModelEndToEnd, WorkerProcsStartsOneEvaluatingProcessPerSlot) {
  TestEnv env("procs");
  const auto job = env.write_file(
      "job.textproto", job_text({.name = "procs", .problem = "bench.cost",
                                 .params = "bench_cost { millis: 1 }", .budget = 1500}));
  Process coordinator(env.dir(), "coordinator",
                      {"coordinator", job.string(), "--run-dir", (env.dir() / "run").string()});
  Process workers(env.dir(), "workers",
                  {"worker", "--procs", "2", "--name", "pool", "--jobs", "procs", "--exit-when-done"});
  ASSERT_EQ(coordinator.wait(milliseconds(60000)), 0) << coordinator.err();
  EXPECT_EQ(workers.wait(milliseconds(10000)), 0);
  EXPECT_THAT(coordinator.err(), HasSubstr("worker pool-0 joined"));
  EXPECT_THAT(coordinator.err(), HasSubstr("worker pool-1 joined"));
  EXPECT_EQ(summary_value(env.dir() / "run", "evaluations"), 1500);
}

TEST(JobFileErrors, ValidateNamesTheFileLineAndField) {
  TestEnv env("validate");
  const auto bad = env.write_file("bad.textproto",
                                  "name: \"bad\"\nproblem { name: \"bench.sinc\" }\n"
                                  "demes {\n  count: 2\n  size: 2\n"
                                  "  engine { steady_state { } }\n}\nbudget { evaluations: 100 }\n");
  Process validate(env.dir(), "validate", {"validate", bad.string()});
  EXPECT_EQ(validate.wait(milliseconds(20000)), 2);
  EXPECT_THAT(validate.err(), HasSubstr("bad.textproto:5"));
  EXPECT_THAT(validate.err(), HasSubstr("demes.size"));

  const auto syntax = env.write_file("syntax.textproto", "name: \"x\"\nproblem { name: }\n");
  Process run(env.dir(), "run", {"run", syntax.string(), "--workers", "1"});
  EXPECT_EQ(run.wait(milliseconds(20000)), 2);
  EXPECT_THAT(run.err(), HasSubstr("syntax.textproto:2"));
}

}  // namespace
}  // namespace evo::testing
