// End-to-end: a problem from a plugin runs over DDS with real worker processes, a worker
// without the plugin says what it lacks, and the SDK sequence of docs/plugins.md (install
// evo to a prefix, build the example plugin out of tree against it, run a job with it) works.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "tests/support/harness.hpp"

namespace evo::testing {
namespace {

using std::chrono::milliseconds;
using ::testing::HasSubstr;

// The example plugin's job file (examples/plugins/rosenbrock/rosenbrock.textproto).
std::filesystem::path rosenbrock_job() {
  return source_dir() / "examples/plugins/rosenbrock/rosenbrock.textproto";
}

// A minimised run's bests fall: stats.csv's first row (the random population) is worse than
// the summary's best, and every value is the problem's own (positive for Rosenbrock).
void expect_minimised_progress(const std::filesystem::path& run_dir, double budget) {
  EXPECT_EQ(summary_value(run_dir, "evaluations"), budget);
  EXPECT_THAT(read_file(run_dir / "summary.json"), HasSubstr("\"minimize\": true"));
  const double best = summary_value(run_dir, "best");
  const auto stats = read_csv(run_dir / "stats.csv");
  // The first rows (0 evaluations) have no best yet: +inf, the worst a minimisation has.
  ASSERT_GE(stats.size(), 2u);
  EXPECT_EQ(stats[0].at("best"), "inf");
  const auto first_row = std::find_if(stats.begin(), stats.end(),
                                      [](const auto& row) { return row.at("evaluations") != "0"; });
  ASSERT_NE(first_row, stats.end());
  const double first = std::stod(first_row->at("best"));
  EXPECT_TRUE(std::isfinite(first));
  EXPECT_GE(best, 0.0);
  EXPECT_LT(best, first / 10.0) << "first row's best " << first;
  for (const auto& row : stats) {
    if (row.at("evaluations") != "0") {
      EXPECT_GE(std::stod(row.at("mean")), 0.0);
    }
  }
  const auto best_file = json_number(read_file(run_dir / "summary.json"), "best");
  EXPECT_THAT(read_file(run_dir / "best.textproto"), HasSubstr("fitness: "));
  EXPECT_TRUE(best_file.has_value());
}

TEST(PluginEndToEnd, APluginProblemRunsOverDdsWithTwoWorkersToTheExactBudgetMinimised) {
  TestEnv env("plugin-run");
  const auto run_dir = env.dir() / "run";
  Process run(env.dir(), "run",
              {"run", rosenbrock_job().string(), "--plugin", EVO_TEST_ROSENBROCK, "--workers",
               "2", "--run-dir", run_dir.string(), "--quiet", "--set", "budget.evaluations=6000"});
  ASSERT_EQ(run.wait(milliseconds(120000)), 0) << run.err();
  expect_minimised_progress(run_dir, 6000);
  // Both worker processes loaded the plugin (from EVO_PLUGIN_PATH) and applied results.
  const std::string summary = read_file(run_dir / "summary.json");
  EXPECT_THAT(summary, HasSubstr("-w0\": "));
  EXPECT_THAT(summary, HasSubstr("-w1\": "));
}

TEST(PluginEndToEnd, AMinimisedJobStopsAtOrBelowItsTargetFitness) {
  TestEnv env("plugin-target");
  const auto run_dir = env.dir() / "run";
  Process run(env.dir(), "run",
              {"run", rosenbrock_job().string(), "--plugin", EVO_TEST_ROSENBROCK, "--workers",
               "1", "--run-dir", run_dir.string(), "--quiet", "--set", "budget.target_fitness=100"});
  ASSERT_EQ(run.wait(milliseconds(120000)), 0) << run.err();
  const std::string summary = read_file(run_dir / "summary.json");
  EXPECT_THAT(summary, HasSubstr("\"stop_reason\": \"target\""));
  EXPECT_LE(summary_value(run_dir, "best"), 100.0);
  EXPECT_LT(summary_value(run_dir, "evaluations"), 20000.0);
}

TEST(PluginEndToEnd, APluginWhoseEvaluationsThrowFailsThemAndTheJobCompletes) {
  TestEnv env("plugin-throws");
  const auto job = env.write_file(
      "job.textproto",
      "name: \"plugin-throws\"\nproblem { name: \"test.throws_int\" }\n"
      "demes { count: 1 size: 10 engine { generational { tournament_size: 2 elitism: 1\n"
      "  crossover_probability: 0.5 mutation_probability: 1 } } }\n"
      "budget { evaluations: 40 }\ndispatch { max_attempts: 2 }\nseed: 3\n");
  const auto run_dir = env.dir() / "run";
  Process run(env.dir(), "run",
              {"run", job.string(), "--plugin", EVO_TEST_MISBEHAVING4, "--workers", "2",
               "--run-dir", run_dir.string(), "--quiet"});
  ASSERT_EQ(run.wait(milliseconds(60000)), 0) << run.err();
  EXPECT_EQ(summary_value(run_dir, "evaluations"), 40);
  EXPECT_EQ(summary_value(run_dir, "failed_evaluations"), 40);
  EXPECT_EQ(summary_value(run_dir, "failed_attempts"), 80);
  EXPECT_THAT(run.err(), HasSubstr("the problem threw something that is not a std::exception"));
}

TEST(PluginEndToEnd, AnExperimentOfMinimisedJobsTabulatesTheLeastBests) {
  TestEnv env("plugin-experiment");
  const auto set = env.write_file(
      "min.set", "runs 2\nbudget 1500\nmethod R " + rosenbrock_job().string() + "\n" +
                     "method R30 " + rosenbrock_job().string() + " demes.size=30\n");
  const auto out = env.dir() / "out";
  Process experiment(env.dir(), "experiment",
                     {"experiment", set.string(), "--plugin", EVO_TEST_ROSENBROCK, "--workers",
                      "2", "--out", out.string(), "--quiet"});
  ASSERT_EQ(experiment.wait(milliseconds(120000)), 0) << experiment.err();
  const auto table = read_csv(out / "table.csv");
  ASSERT_EQ(table.size(), 2u);
  for (const auto& row : table) {
    std::vector<double> bests;
    for (int seed = 1; seed <= 2; ++seed) {
      bests.push_back(summary_value(out / row.at("method") / ("seed" + std::to_string(seed)), "best"));
    }
    EXPECT_EQ(std::stod(row.at("min_best")), std::min(bests[0], bests[1])) << row.at("method");
    EXPECT_EQ(row.count("max_best"), 0u);
  }
  EXPECT_THAT(read_file(out / "table.md"), HasSubstr("| mean best | min best |"));
}

TEST(PluginEndToEnd, AWorkerWithoutThePluginRefusesTheJobNamingThePlugin) {
  TestEnv env("plugin-missing");
  const auto run_dir = env.dir() / "run";
  Process coordinator(env.dir(), "coordinator",
                      {"coordinator", rosenbrock_job().string(), "--plugin", EVO_TEST_ROSENBROCK,
                       "--run-dir", run_dir.string(), "--quiet"});
  Process worker(env.dir(), "worker", {"worker", "--jobs", "rosenbrock", "--idle-exit", "3"});
  EXPECT_TRUE(eventually([&] { return worker.err().find("cannot serve it") != std::string::npos; },
                         milliseconds(30000)));
  EXPECT_THAT(worker.err(),
              HasSubstr("its problem example.rosenbrock comes from the plugin librosenbrock.so "
                        "(rosenbrock, evo "));
  EXPECT_THAT(worker.err(), HasSubstr("which this worker has not loaded: start it with "
                                      "--plugin PATH or put the plugin into EVO_PLUGIN_PATH"));
  EXPECT_EQ(worker.wait(milliseconds(30000)), 0) << worker.err();
  EXPECT_EQ(recorded_evaluations(run_dir), 0u);
  coordinator.kill(SIGTERM);
  coordinator.wait(milliseconds(10000));
}

TEST(PluginEndToEnd, BadPluginFlagsAreInputErrorsNamingThePlugin) {
  TestEnv env("plugin-bad");
  Process problems(env.dir(), "problems", {"problems", "--plugin", "/nonexistent/libx.so"});
  EXPECT_EQ(problems.wait(milliseconds(10000)), 2);
  EXPECT_THAT(problems.err(), HasSubstr("plugin /nonexistent/libx.so: no such file or folder"));
  Process listed(env.dir(), "listed", {"problems", "--plugin", EVO_TEST_ROSENBROCK});
  EXPECT_EQ(listed.wait(milliseconds(10000)), 0);
  EXPECT_THAT(listed.out(), HasSubstr("example.rosenbrock"));
  EXPECT_THAT(listed.out(), HasSubstr("[plugin librosenbrock.so (rosenbrock, evo "));
  Process validate(env.dir(), "validate", {"validate", rosenbrock_job().string()});
  EXPECT_EQ(validate.wait(milliseconds(10000)), 2);
  EXPECT_THAT(validate.err(), HasSubstr("rosenbrock.textproto:7:"));
  EXPECT_THAT(validate.err(), HasSubstr("Could not find type \"type.googleapis.com/"
                                        "example.RosenbrockParams\" stored in google.protobuf.Any."
                                        " (a plugin's parameters: load the plugin with --plugin"));
}

// Runs `command` through the shell with its output in `log`; the exit status.
int shell(const std::string& command, const std::filesystem::path& log) {
  const std::string line = command + " > '" + log.string() + "' 2>&1";
  return std::system(line.c_str());
}

// Copies examples/plugins/NAME to `dir`/NAME and builds it against the SDK at `prefix`, as a
// user would; the plugin's path.
std::filesystem::path build_example(const std::string& name, const std::filesystem::path& dir,
                                    const std::filesystem::path& prefix) {
  const auto project = dir / name;
  const auto build = dir / (name + "-build");
  std::filesystem::copy(source_dir() / "examples/plugins" / name, project);
  const auto log = dir / (name + "-build.log");
  EXPECT_EQ(shell("cmake -S '" + project.string() + "' -B '" + build.string() +
                      "' -DCMAKE_PREFIX_PATH='" + prefix.string() + "' && cmake --build '" +
                      build.string() + "'", log), 0) << read_file(log);
  return build / ("lib" + name + ".so");
}

TEST(PluginEndToEnd, TheInstalledSdkBuildsTheExamplePluginsOutOfTreeAndRunsTheirJobs) {
  TestEnv env("plugin-sdk");
  const auto prefix = env.dir() / "prefix";
  const auto log = env.dir() / "sdk.log";
  ASSERT_EQ(shell("cmake --install '" + std::string(EVO_TEST_BUILD_DIR) + "' --prefix '" +
                      prefix.string() + "'", log), 0) << read_file(log);
  ASSERT_TRUE(std::filesystem::exists(prefix / "include/evo/plugin.hpp"));
  ASSERT_TRUE(std::filesystem::exists(prefix / "lib/cmake/evo/evoConfig.cmake"));
  ASSERT_TRUE(std::filesystem::exists(prefix / "share/evo/python/evo_evaluator.py"));
  const std::string evo = (prefix / "bin/evo").string();

  const auto rosenbrock = build_example("rosenbrock", env.dir(), prefix);
  ASSERT_TRUE(std::filesystem::exists(rosenbrock));
  const auto run_dir = env.dir() / "run";
  ASSERT_EQ(shell("'" + evo + "' run '" + (env.dir() / "rosenbrock/rosenbrock.textproto").string() +
                      "' --plugin '" + rosenbrock.string() + "' --workers 2 --quiet --run-dir '" +
                      run_dir.string() + "' --set budget.evaluations=4000", log), 0)
      << read_file(log);
  expect_minimised_progress(run_dir, 4000);

  // The robot of one's own in ODE, through the installed sim headers.
  const auto pendulum = build_example("pendulum", env.dir(), prefix);
  ASSERT_TRUE(std::filesystem::exists(pendulum));
  const auto pendulum_run = env.dir() / "pendulum-run";
  ASSERT_EQ(shell("'" + evo + "' run '" + (env.dir() / "pendulum/pendulum.textproto").string() +
                      "' --plugin '" + pendulum.string() + "' --workers 2 --quiet --run-dir '" +
                      pendulum_run.string() + "' --set budget.evaluations=600", log), 0)
      << read_file(log);
  EXPECT_EQ(summary_value(pendulum_run, "evaluations"), 600);
  EXPECT_GT(summary_value(pendulum_run, "best"), -0.99);  // better than hanging still
}

}  // namespace
}  // namespace evo::testing
