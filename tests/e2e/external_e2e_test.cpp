// End-to-end: the `external` problem over real Cyclone DDS. `evo run` (build/cli/evo as a
// child process) with two workers, each starting the user's Python evaluator: the sphere and
// cart-pole examples, and faulty evaluators written by the test (crashing every N calls,
// hanging on some genomes, printing garbage or huge lines sometimes, exiting at start). Every
// job ends DONE with exactly its budget of evaluations.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "tests/support/harness.hpp"

namespace evo::testing {
namespace {

using std::chrono::milliseconds;
using ::testing::HasSubstr;

// The rows of stats.csv at its first evaluation count after 0 (the demes' initial
// populations evaluated) and at its last.
std::pair<std::vector<std::map<std::string, std::string>>,
          std::vector<std::map<std::string, std::string>>>
first_and_last_rows(const std::filesystem::path& run_dir) {
  auto rows = read_csv(run_dir / "stats.csv");
  std::erase_if(rows, [](const auto& row) { return row.at("evaluations") == "0"; });
  std::vector<std::map<std::string, std::string>> first, last;
  if (rows.empty()) return {first, last};
  for (const auto& row : rows) {
    if (row.at("evaluations") == rows.front().at("evaluations")) first.push_back(row);
    if (row.at("evaluations") == rows.back().at("evaluations")) last.push_back(row);
  }
  return {first, last};
}

double max_of(const std::vector<std::map<std::string, std::string>>& rows, const std::string& key) {
  double best = -1e300;
  for (const auto& row : rows) best = std::max(best, std::stod(row.at(key)));
  return best;
}
double min_of(const std::vector<std::map<std::string, std::string>>& rows, const std::string& key) {
  double best = 1e300;
  for (const auto& row : rows) best = std::min(best, std::stod(row.at(key)));
  return best;
}

// Runs `evo run JOB --workers 2` to its end; returns the run folder, and its log (stderr)
// in `log` if given.
std::filesystem::path run(const TestEnv& env, const std::filesystem::path& job,
                          const std::string& label, std::string* log = nullptr,
                          int timeout_ms = 60000) {
  const auto run_dir = env.dir() / label;
  Process evo(env.dir(), label,
              {"run", job.string(), "--workers", "2", "--run-dir", run_dir.string(), "--quiet"});
  const auto code = evo.wait(milliseconds(timeout_ms));
  EXPECT_EQ(code, 0) << evo.err().substr(0, 4000);
  if (log != nullptr) *log = evo.err();
  const std::string summary = read_file(run_dir / "summary.json");
  EXPECT_THAT(summary, HasSubstr("\"state\": \"DONE\"")) << summary;
  return run_dir;
}

TEST(ExternalEndToEnd, TheSphereExampleSpendsTheExactBudgetAndImproves) {
  TestEnv env("external-sphere");
  const auto run_dir =
      run(env, source_dir() / "examples" / "external" / "sphere.textproto", "sphere");
  EXPECT_EQ(summary_value(run_dir, "evaluations"), 20000);
  EXPECT_EQ(summary_value(run_dir, "invalid_fitness"), 0);
  const auto [first, last] = first_and_last_rows(run_dir);
  ASSERT_FALSE(first.empty());
  EXPECT_EQ(last.front().at("evaluations"), "20000");
  // sphere.textproto minimises sum x^2: the best falls, and every value is sphere.py's own.
  EXPECT_LT(min_of(last, "best"), min_of(first, "best") / 10.0);
  EXPECT_GE(min_of(last, "best"), 0.0);
  EXPECT_EQ(summary_value(run_dir, "best"), min_of(last, "best"));
}

TEST(ExternalEndToEnd, TheCartPoleExampleLearnsToBalance) {
  TestEnv env("external-cartpole");
  const auto run_dir =
      run(env, source_dir() / "examples" / "external" / "cartpole.textproto", "cartpole");
  EXPECT_EQ(summary_value(run_dir, "evaluations"), 2000);
  const auto [first, last] = first_and_last_rows(run_dir);
  ASSERT_FALSE(first.empty());
  // Random linear controllers hold the pole for a few dozen steps on average; evolved ones
  // for far longer, and the best balances for (nearly) the whole episode.
  EXPECT_GT(max_of(last, "mean"), max_of(first, "mean") + 50);
  EXPECT_GE(summary_value(run_dir, "best"), max_of(first, "best"));
  EXPECT_GT(summary_value(run_dir, "best"), 200);
}

// A small job for a faulty evaluator `script` (written into the test's folder, which is the
// job file's folder and so the program's working directory).
std::string fault_job(const std::string& name, const std::string& script, long budget,
                      const std::string& external_extra = "") {
  std::ostringstream t;
  t << "name: \"" << name << "\"\n"
    << "problem {\n  name: \"external\"\n  external {\n"
    << "    command: \"/usr/bin/python3\" command: \"" << script << "\"\n"
    << "    genome { dimension: 4 lower: -5 upper: 5 }\n"
    << "    timeout_seconds: 0.5\n    " << external_extra << "\n  }\n}\n"
    << "demes {\n  count: 2\n  size: 20\n"
    << "  engine { steady_state { variant: FOUR_TOURNAMENT in_flight: 2 "
    << "crossover_probability: 0.9 mutation_probability: 1.0 } }\n"
    << "  variation { vector { crossover: UNIFORM mutation: GAUSSIAN gaussian_sigma: 0.1 } }\n"
    << "}\n"
    << "budget { evaluations: " << budget << " }\n"
    << "dispatch { max_attempts: 3 lease_seconds: 20 }\n"
    << "seed: 5\n";
  return t.str();
}

// The evaluator's common part: fitness = -sum x^2 through evo_evaluator.serve, with `hook`
// run first for every genome.
std::string evaluator(const std::string& hook) {
  return "import os, random, sys, time\n"
         "from evo_evaluator import serve\n"
         "calls = 0\n"
         "def f(g, seed):\n"
         "    global calls\n"
         "    calls += 1\n" +
         hook +
         "    return -sum(x * x for x in g)\n"
         "serve(f)\n";
}

struct Fault {
  const char* name;
  std::string script;   // the evaluator's source
  long budget;
  bool always_fails;    // every attempt fails: every task ends with -inf
  const char* error;    // in the failed attempts' error text
  std::string extra;    // problem.external fields
};

void PrintTo(const Fault& fault, std::ostream* out) { *out << fault.name; }

class ExternalFaultEndToEnd : public ::testing::TestWithParam<Fault> {};

TEST_P(ExternalFaultEndToEnd, TheJobCompletesWithTheExactBudget) {
  const Fault& fault = GetParam();
  TestEnv env(std::string("external-") + fault.name);
  env.write_file(std::string(fault.name) + ".py", fault.script);
  const std::string job_name = std::string("e2e-external-") + fault.name;
  const auto job = env.write_file(
      "job.textproto", fault_job(job_name, std::string(fault.name) + ".py", fault.budget, fault.extra));
  std::string log;
  const auto run_dir = run(env, job, "run", &log);
  EXPECT_EQ(summary_value(run_dir, "evaluations"), fault.budget);
  // The fault happened: the coordinator logs each failed attempt with the worker's error.
  EXPECT_THAT(log, HasSubstr("failed on"));
  EXPECT_THAT(log, HasSubstr(fault.error)) << log.substr(0, 4000);
  EXPECT_EQ(read_csv(run_dir / "stats.csv").back().at("evaluations"), std::to_string(fault.budget));
  // Counted: each failed attempt, and the tasks that failed all 3 (max_attempts) and got -inf.
  const double attempts = summary_value(run_dir, "failed_attempts");
  const double failed = summary_value(run_dir, "failed_evaluations");
  if (fault.always_fails) {
    EXPECT_EQ(summary_value(run_dir, "invalid_fitness"), fault.budget);
    EXPECT_EQ(failed, fault.budget);
    EXPECT_GE(attempts, 3.0 * fault.budget);
  } else {
    EXPECT_GT(attempts, 0.0);
    EXPECT_LT(failed, fault.budget / 4.0);
    EXPECT_LT(summary_value(run_dir, "invalid_fitness"), fault.budget / 4.0);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Faults, ExternalFaultEndToEnd,
    ::testing::Values(
        Fault{"crash_every_7", evaluator("    if calls % 7 == 0:\n        os._exit(1)\n"), 600,
              false, "exited with status 1 before answering request", ""},
        Fault{"hang_on_some", evaluator("    if g[0] > 4.6:\n        time.sleep(100)\n"), 400,
              false, "within 0.5 s (timeout_seconds); killed", ""},
        Fault{"garbage_sometimes",
              evaluator("    if random.random() < 0.05:\n"
                        "        sys.__stdout__.write('garbage, not json\\n')\n"),
              600, false, "with a line that is not JSON: 'garbage", ""},
        Fault{"huge_lines_sometimes",
              evaluator("    if random.random() < 0.03:\n"
                        "        sys.__stdout__.write('{\"id\": 0, \"pad\": \"' + 'x' * (2 << 20) + '\"}\\n')\n"),
              400, false, "max_line_bytes", "max_line_bytes: 1048576"},
        Fault{"exits_at_start", "import sys\nsys.exit(2)\n", 100, true,
              "exited with status 2 before answering request", ""}),
    [](const ::testing::TestParamInfo<Fault>& param) { return std::string(param.param.name); });

}  // namespace
}  // namespace evo::testing
