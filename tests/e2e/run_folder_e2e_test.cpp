// A run folder never mixes runs: `evo run` and `evo coordinator` refuse a folder that holds an
// earlier run (finished, interrupted, or another job's), naming --resume, --overwrite and
// --run-dir, and change nothing in it; --overwrite removes exactly the earlier run's files
// (shard folders included) and keeps the user's; --restartable resumes its own run, starts
// its own job afresh, and exits 2 on a folder of another job.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "tests/support/harness.hpp"

namespace evo::testing {
namespace {

namespace fs = std::filesystem;
using std::chrono::milliseconds;
using ::testing::HasSubstr;

// Every file under `dir` with its bytes, so a test can say that nothing changed.
std::map<std::string, std::string> snapshot(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (entry.is_regular_file()) files[fs::relative(entry.path(), dir).string()] = read_file(entry.path());
  }
  return files;
}

std::string job_named(const std::string& name, std::uint64_t budget, const std::string& extra = "") {
  return "name: \"" + name + "\"\nproblem { name: \"bench.sinc\" }\n"
         "demes { count: 2 size: 20 engine { steady_state { } } }\n"
         "migration { topology: RING interval: 200 count: 2 }\n"
         "budget { evaluations: " + std::to_string(budget) + " }\nseed: 5\n" + extra;
}

int run_into(const TestEnv& env, const std::string& label, const fs::path& job, const fs::path& run_dir,
             std::vector<std::string> extra = {}) {
  std::vector<std::string> args = {"run", job.string(), "--workers", "1", "--run-dir", run_dir.string(), "--quiet"};
  args.insert(args.end(), extra.begin(), extra.end());
  Process run(env.dir(), label, args);
  const auto code = run.wait(milliseconds(60000));
  return code.value_or(-1);
}

TEST(RunFolders, AFreshRunIntoAFinishedRunIsRefusedAndChangesNothing) {
  TestEnv env("rf-finished");
  const auto job = env.write_file("a.textproto", job_named("rf-a", 1000));
  const auto run_dir = env.dir() / "run";
  ASSERT_EQ(run_into(env, "first", job, run_dir), 0);
  const auto before = snapshot(run_dir);

  Process again(env.dir(), "again", {"run", job.string(), "--workers", "1", "--run-dir", run_dir.string()});
  EXPECT_EQ(again.wait(milliseconds(60000)), 2);
  EXPECT_THAT(again.err(), HasSubstr("run folder " + run_dir.string() +
                                     " holds a run of job rf-a (DONE, checkpoint at 1000 evaluations): "
                                     "--resume continues it, --overwrite replaces it"));
  EXPECT_THAT(again.err(), HasSubstr("or --run-dir names another folder"));
  EXPECT_EQ(again.out(), "");
  EXPECT_EQ(snapshot(run_dir), before);
}

TEST(RunFolders, AnotherJobIntoAnInterruptedRunIsRefusedAndTheRunStillResumes) {
  TestEnv env("rf-interrupted");
  const auto long_job = env.write_file("long.textproto", job_named("rf-long", 100000));
  const auto run_dir = env.dir() / "run";
  {
    Process run(env.dir(), "long", {"run", long_job.string(), "--workers", "1", "--run-dir", run_dir.string()});
    ASSERT_TRUE(eventually([&] { return recorded_evaluations(run_dir) > 1000; }, milliseconds(30000)));
    run.kill(SIGINT);
    ASSERT_EQ(run.wait(milliseconds(30000)), 1) << run.err();
  }
  ASSERT_TRUE(fs::exists(run_dir / "checkpoint.pb"));
  const auto before = snapshot(run_dir);

  const auto other = env.write_file("other.textproto", job_named("rf-other", 1000));
  Process refused(env.dir(), "other", {"run", other.string(), "--workers", "1", "--run-dir", run_dir.string()});
  EXPECT_EQ(refused.wait(milliseconds(60000)), 2);
  EXPECT_THAT(refused.err(), HasSubstr("holds a run of job rf-long (INTERRUPTED, checkpoint at "));
  EXPECT_EQ(snapshot(run_dir), before);

  // The interrupted run is intact: it resumes and finishes its budget.
  Process resumed(env.dir(), "resumed", {"run", long_job.string(), "--workers", "1", "--run-dir",
                                         run_dir.string(), "--resume"});
  ASSERT_EQ(resumed.wait(milliseconds(120000)), 0) << resumed.err();
  EXPECT_THAT(resumed.err(), HasSubstr("job rf-long: resumed from the checkpoint at "));
  EXPECT_EQ(summary_value(run_dir, "evaluations"), 100000);
  EXPECT_EQ(summary_value(run_dir, "resumes"), 1);
}

TEST(RunFolders, OverwriteRemovesTheEarlierRunsFilesAndShardFoldersAndKeepsTheUsers) {
  TestEnv env("rf-overwrite");
  const auto run_dir = env.dir() / "run";
  // The earlier run: a sharded job (run/s0, run/s1 and run/summary.json of the whole job).
  const auto sharded = env.write_file("sharded.textproto",
                                      job_named("rf-sharded", 2000, "sharding { shards: 2 }\n"));
  ASSERT_EQ(run_into(env, "sharded", sharded, run_dir), 0);
  ASSERT_TRUE(fs::exists(run_dir / "s1" / "summary.json"));
  std::ofstream(run_dir / "notes.txt") << "my notes\n";
  fs::create_directories(run_dir / "plots");
  std::ofstream(run_dir / "plots" / "mine.svg") << "<svg/>\n";

  const auto job = env.write_file("b.textproto", job_named("rf-b", 1200));
  EXPECT_EQ(run_into(env, "refused", job, run_dir), 2);
  EXPECT_TRUE(fs::exists(run_dir / "s1" / "summary.json"));
  Process overwrite(env.dir(), "overwrite", {"run", job.string(), "--workers", "1", "--run-dir",
                                             run_dir.string(), "--overwrite"});
  ASSERT_EQ(overwrite.wait(milliseconds(60000)), 0) << overwrite.err();
  EXPECT_THAT(overwrite.err(), HasSubstr("job rf-b: --overwrite: removing a run of job rf-sharded"));
  EXPECT_FALSE(fs::exists(run_dir / "s0"));
  EXPECT_FALSE(fs::exists(run_dir / "s1"));
  EXPECT_EQ(read_file(run_dir / "notes.txt"), "my notes\n");
  EXPECT_EQ(read_file(run_dir / "plots" / "mine.svg"), "<svg/>\n");
  EXPECT_THAT(read_file(run_dir / "summary.json"), HasSubstr("\"job\": \"rf-b\""));
  EXPECT_EQ(summary_value(run_dir, "evaluations"), 1200);
  EXPECT_THAT(read_file(run_dir / "job.textproto"), HasSubstr("rf-b"));

  Process both(env.dir(), "both", {"run", job.string(), "--run-dir", run_dir.string(), "--resume", "--overwrite"});
  EXPECT_EQ(both.wait(milliseconds(20000)), 2);
  EXPECT_THAT(both.err(), HasSubstr("--resume continues the run in the folder, --overwrite replaces it: give one"));
}

TEST(RunFolders, RestartableResumesItsOwnRunAndExitsTwoOnAnotherJobsFolder) {
  TestEnv env("rf-restartable");
  const auto run_dir = env.dir() / "run";
  const auto job = env.write_file("c.textproto", job_named("rf-c", 1500));
  auto coordinator = [&](const std::string& label, const fs::path& file) {
    return std::make_unique<Process>(env.dir(), label, std::vector<std::string>{
        "coordinator", file.string(), "--run-dir", run_dir.string(), "--restartable", "--quiet"});
  };
  {
    auto first = coordinator("first", job);
    Process worker(env.dir(), "worker", {"worker", "--jobs", "rf-c", "--exit-when-done"});
    ASSERT_EQ(first->wait(milliseconds(60000)), 0) << first->err();
    EXPECT_EQ(worker.wait(milliseconds(20000)), 0) << worker.err();
  }
  // Restarted by its supervisor after the job ended: it resumes and is done at once.
  auto again = coordinator("again", job);
  ASSERT_EQ(again->wait(milliseconds(60000)), 0) << again->err();
  EXPECT_THAT(again->out(), HasSubstr("rf-c: DONE (budget), 1500 of 1500 evaluations"));
  EXPECT_EQ(summary_value(run_dir, "resumes"), 1);

  // Its own job's run without a checkpoint (killed before the first one): it starts afresh.
  fs::remove(run_dir / "checkpoint.pb");
  fs::remove(run_dir / "checkpoint.previous.pb");
  {
    auto fresh = coordinator("fresh", job);
    Process worker(env.dir(), "worker2", {"worker", "--jobs", "rf-c", "--exit-when-done"});
    ASSERT_EQ(fresh->wait(milliseconds(60000)), 0) << fresh->err();
    EXPECT_EQ(worker.wait(milliseconds(20000)), 0) << worker.err();
  }
  EXPECT_EQ(summary_value(run_dir, "resumes"), 0);
  EXPECT_EQ(summary_value(run_dir, "evaluations"), 1500);

  // The job file changed under the supervisor: exit 2 (RestartPreventExitStatus), nothing touched.
  const auto before = snapshot(run_dir);
  const auto changed = env.write_file("c2.textproto", job_named("rf-c2", 1500));
  auto refused = coordinator("changed", changed);
  EXPECT_EQ(refused->wait(milliseconds(30000)), 2);
  EXPECT_THAT(refused->err(), HasSubstr("--resume: the job differs from the one in"));
  fs::remove(run_dir / "checkpoint.pb");
  fs::remove(run_dir / "checkpoint.previous.pb");
  auto refused_fresh = coordinator("changed-fresh", changed);
  EXPECT_EQ(refused_fresh->wait(milliseconds(30000)), 2);
  EXPECT_THAT(refused_fresh->err(), HasSubstr("holds a run of job rf-c (DONE)"));
  auto after = snapshot(run_dir);
  EXPECT_EQ(after.erase("checkpoint.pb"), 0u);
  EXPECT_EQ(after.erase("checkpoint.previous.pb"), 0u);
  auto expected = before;
  expected.erase("checkpoint.pb");
  expected.erase("checkpoint.previous.pb");
  EXPECT_EQ(after, expected);
}

}  // namespace
}  // namespace evo::testing
