// The command-line conventions, checked on the built `evo` as a user meets them: every
// command answers -h/--help with its usage on stdout and exit 0, `evo --version` names the
// build and its libraries, an unknown EVO_LOG_LEVEL is refused, and `evo run --workers 0`
// says that the job waits for workers to attach.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>
#include <vector>

#include "tests/support/harness.hpp"

namespace evo::testing {
namespace {

using std::chrono::milliseconds;
using ::testing::HasSubstr;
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

}  // namespace
}  // namespace evo::testing
