// The command-line conventions, checked on the built `evo` as a user meets them: every
// command answers -h/--help with its usage on stdout and exit 0, `evo --version` names the
// build and its libraries, an unknown EVO_LOG_LEVEL is refused, `evo run --workers 0` says
// that the job waits for workers to attach, the result goes to stdout (a line, or JSON with
// --json; --quiet leaves only it), and `evo status` and `evo monitor` find a job `evo run`
// started with no DDS settings, say where they looked when there is none, and `q` quits
// the monitor.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <csignal>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/harness.hpp"

namespace evo::testing {
namespace {

using std::chrono::milliseconds;
using ::testing::HasSubstr;
using ::testing::MatchesRegex;
using ::testing::Not;

const std::vector<std::string> kCommands = {"run",     "coordinator", "worker", "monitor", "status",
                                            "validate", "problems",   "replay", "report",  "experiment"};

TEST(Cli, EveryCommandAnswersHelpWithItsUsageAndExitZero) {
  TestEnv env("cli-help");
  for (const std::string& command : kCommands) {
    for (const std::string flag : {"--help", "-h"}) {
      SCOPED_TRACE(command + " " + flag);
      Process help(env.dir(), command + flag, {command, flag});
      const auto code = help.wait(milliseconds(20000));
      ASSERT_TRUE(code.has_value());
      EXPECT_EQ(*code, 0) << help.err();
      EXPECT_THAT(help.out(), HasSubstr("  " + command + " "));
      EXPECT_THAT(help.out(), HasSubstr("Exit codes:"));
      // Only this command's block.
      for (const std::string& other : kCommands) {
        if (other != command) {
          EXPECT_THAT(help.out(), Not(HasSubstr("\n  " + other + " ")));
        }
      }
    }
  }
  Process all(env.dir(), "help", {"--help"});
  ASSERT_EQ(all.wait(milliseconds(20000)), 0);
  for (const std::string& command : kCommands) EXPECT_THAT(all.out(), HasSubstr("  " + command + " "));
}

TEST(Cli, VersionNamesTheBuildAndItsLibraries) {
  TestEnv env("cli-version");
  Process version(env.dir(), "version", {"--version"});
  ASSERT_EQ(version.wait(milliseconds(20000)), 0);
  EXPECT_THAT(version.out(), HasSubstr("evo 0."));
  EXPECT_THAT(version.out(), HasSubstr("(commit "));
  EXPECT_THAT(version.out(), HasSubstr(" build)"));
  EXPECT_THAT(version.out(), HasSubstr("protobuf 3."));
  EXPECT_THAT(version.out(), HasSubstr("Cyclone DDS 0."));
  EXPECT_THAT(version.out(), HasSubstr("ODE 0."));
}

TEST(Cli, AnUnknownLogLevelIsRefusedNamingTheLevels) {
  TestEnv env("cli-log-level");
  ::setenv("EVO_LOG_LEVEL", "chatty", 1);
  Process problems(env.dir(), "problems", {"problems"});
  const auto code = problems.wait(milliseconds(20000));
  ::unsetenv("EVO_LOG_LEVEL");
  ASSERT_TRUE(code.has_value());
  EXPECT_EQ(*code, 2);
  EXPECT_THAT(problems.err(),
              HasSubstr("EVO_LOG_LEVEL: 'chatty' is not a log level (trace, debug, info, warn, error, critical, off)"));
  EXPECT_EQ(problems.out(), "");
}

TEST(Cli, AnUnknownCommandIsRefusedWithTheUsage) {
  TestEnv env("cli-unknown");
  Process unknown(env.dir(), "unknown", {"evolve"});
  ASSERT_EQ(unknown.wait(milliseconds(20000)), 2);
  EXPECT_THAT(unknown.err(), HasSubstr("evo: unknown command 'evolve'"));
  EXPECT_THAT(unknown.err(), HasSubstr("usage: evo COMMAND"));
}

TEST(Cli, RunWithoutLocalWorkersSaysTheJobWaitsForWorkersToAttach) {
  TestEnv env("cli-no-workers");
  // A job that ends by wall time, so that it ends without any worker.
  const auto job = env.write_file("wait.textproto", R"(name: "wait-for-workers"
problem { name: "bench.sinc" }
demes { size: 8 engine { steady_state { } } }
budget { wall_seconds: 1 }
)");
  Process run(env.dir(), "run", {"run", job.string(), "--workers", "0", "--run-dir", (env.dir() / "run").string()});
  const auto code = run.wait(milliseconds(60000));
  ASSERT_TRUE(code.has_value()) << run.err();
  EXPECT_THAT(run.err(), HasSubstr("no local workers (--workers 0): job wait-for-workers waits for workers to "
                                   "attach, e.g. `evo worker --jobs wait-for-workers`"));
}

// The lines of `text` (without their newlines).
std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

TEST(Cli, RunPrintsItsResultAsOneLineOnStdoutAndLogsOnStderr) {
  TestEnv env("cli-result");
  const auto run_dir = env.dir() / "run";
  Process run(env.dir(), "run", {"run", "--workers", "1", "--run-dir", run_dir.string(),
                                 "--set", "budget.evaluations=2000"});
  ASSERT_EQ(run.wait(milliseconds(60000)), 0) << run.err();
  const auto out = lines_of(run.out());
  ASSERT_EQ(out.size(), 1u) << run.out();
  EXPECT_THAT(out[0], MatchesRegex("default: DONE \\(budget\\), 2000 of 2000 evaluations, best "
                                   "-?[0-9.e+-]+, [0-9.]+ s, run folder .*/run"));
  // The best on stdout is summary.json's, to 6 significant digits (--json has it exactly).
  const auto best_at = out[0].find("best ") + 5;
  const double best = summary_value(run_dir, "best");
  EXPECT_NEAR(std::stod(out[0].substr(best_at, out[0].find(',', best_at) - best_at)), best,
              5e-6 * std::abs(best) + 1e-300);
  EXPECT_THAT(run.err(), HasSubstr(" info "));
  EXPECT_THAT(run.err(), HasSubstr("job default: DONE after 2000 evaluations"));
}

TEST(Cli, JsonPrintsTheResultAsOneObjectWithNumbersAndQuietLeavesOnlyIt) {
  TestEnv env("cli-json");
  const auto run_dir = env.dir() / "run";
  Process run(env.dir(), "run", {"run", "--workers", "1", "--run-dir", run_dir.string(), "--json",
                                 "--quiet", "--set", "budget.evaluations=1500"});
  ASSERT_EQ(run.wait(milliseconds(60000)), 0) << run.err();
  const auto out = lines_of(run.out());
  ASSERT_EQ(out.size(), 1u) << run.out();
  EXPECT_THAT(out[0], MatchesRegex("\\{.*\\}"));
  EXPECT_THAT(out[0], HasSubstr("\"job\":\"default\",\"state\":\"DONE\",\"stop_reason\":\"budget\""));
  EXPECT_THAT(out[0], HasSubstr("\"evaluations\":1500,\"budget\":1500,"));
  EXPECT_THAT(out[0], HasSubstr("\"minimize\":false"));
  EXPECT_THAT(out[0], HasSubstr("\"workers\":1"));
  EXPECT_THAT(out[0], HasSubstr("\"run_dir\":\"" + run_dir.string() + "\"}"));
  EXPECT_EQ(json_number(out[0], "best"), summary_value(run_dir, "best"));
  // --quiet: nothing below a warning from the coordinator or its local workers.
  EXPECT_THAT(run.err(), Not(HasSubstr(" info ")));
  EXPECT_EQ(summary_value(run_dir, "evaluations"), 1500);
}

TEST(Cli, StatusAndMonitorFindAJobThatRunStartedWithoutDdsSettingsAndQQuitsTheMonitor) {
  TestEnv env("cli-find");
  // As a user has it: no CYCLONEDDS_URI anywhere (the test's own domain id stays set).
  const std::string uri = std::getenv("CYCLONEDDS_URI");
  ::unsetenv("CYCLONEDDS_URI");
  const auto run_dir = env.dir() / "run";
  Process run(env.dir(), "run", {"run", "--workers", "1", "--run-dir", run_dir.string(),
                                 "--set", "budget.evaluations=500000000"});
  ASSERT_TRUE(eventually([&] { return recorded_evaluations(run_dir) > 0; }, milliseconds(30000)))
      << run.err();

  Process status(env.dir(), "status", {"status", "--job", "default", "--wait", "10"});
  ASSERT_EQ(status.wait(milliseconds(20000)), 0) << status.err();
  EXPECT_THAT(status.out(), HasSubstr("\"job\":\"default\",\"state\":\"RUNNING\""));
  // Counters are JSON numbers, 64-bit ones too.
  EXPECT_THAT(status.out(), HasSubstr("\"budget\":500000000,"));
  EXPECT_THAT(status.out(), MatchesRegex(".*\"evaluations\":[0-9]+,.*"));
  EXPECT_GT(json_number(status.out(), "evaluations").value_or(0), 0);

  // The monitor's stdin: a FIFO this test holds open for writing, so it reads the `q` only
  // when the test types it.
  const auto keys = env.dir() / "keys";
  ASSERT_EQ(::mkfifo(keys.c_str(), 0600), 0);
  const int typist = ::open(keys.c_str(), O_RDWR);
  ASSERT_GE(typist, 0);
  Process monitor(env.dir(), "monitor", {"monitor", "--job", "default"}, keys);
  ASSERT_TRUE(eventually([&] { return monitor.out().find("job default  RUNNING") != std::string::npos; },
                         milliseconds(20000)))
      << monitor.err();
  EXPECT_TRUE(monitor.running());
  ASSERT_EQ(::write(typist, "q", 1), 1);
  EXPECT_EQ(monitor.wait(milliseconds(10000)), 0) << monitor.err();
  ::close(typist);

  Process nothing(env.dir(), "nothing", {"status", "--job", "no-such-job", "--wait", "1"});
  EXPECT_EQ(nothing.wait(milliseconds(20000)), 1);
  EXPECT_EQ(nothing.out(), "");
  EXPECT_THAT(nothing.err(),
              HasSubstr("evo status: no job no-such-job seen in 1.0 s (looked on EVO_DDS_DOMAIN=" +
                        std::to_string(env.domain()) +
                        ", CYCLONEDDS_URI unset (evo's default: loopback, this host only))"));

  run.kill(SIGINT);
  EXPECT_EQ(run.wait(milliseconds(30000)), 1);
  const auto out = lines_of(run.out());
  ASSERT_EQ(out.size(), 1u) << run.out();
  EXPECT_THAT(out[0], MatchesRegex("default: INTERRUPTED, [0-9]+ of 500000000 evaluations, best .*, "
                                   "run folder .*/run \\(--resume continues it\\)"));
  ::setenv("CYCLONEDDS_URI", uri.c_str(), 1);
}

TEST(Cli, ValidateWarnsAboutAJobWhoseEngineMakesNoVariation) {
  TestEnv env("cli-no-variation");
  const auto copies = env.write_file("copies.textproto", R"(name: "copies"
problem { name: "bench.sinc" }
demes { size: 8 engine { steady_state { } } }
budget { evaluations: 100 }
)");
  Process validate(env.dir(), "validate", {"validate", copies.string()});
  ASSERT_EQ(validate.wait(milliseconds(20000)), 0) << validate.err();
  EXPECT_THAT(validate.out(), HasSubstr("copies.textproto: ok: job copies"));
  EXPECT_THAT(validate.err(), HasSubstr("copies.textproto: demes.engine.steady_state: crossover_probability and "
                                        "mutation_probability are both 0 (unset): children are copies of "
                                        "their parents"));
  // The quick-start jobs vary their children: no warning.
  Process ring(env.dir(), "ring", {"validate", (source_dir() / "examples/quickstart/tutorial_ring.textproto").string()});
  ASSERT_EQ(ring.wait(milliseconds(20000)), 0) << ring.err();
  EXPECT_THAT(ring.err(), Not(HasSubstr("children are copies")));
}

}  // namespace
}  // namespace evo::testing
