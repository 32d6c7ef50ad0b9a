// Malformed input through the real `evo`, as a user or a script meets it: a job file, a
// `--set` override, a flag or an environment variable whose value is out of bounds
// (algorithms/input_limits.hpp) ends the command with exit 2 and a message naming the file,
// line and field, or the option or variable, and the valid values. Each child runs with its
// address space limited to 1 GiB, so a large allocation before the check would fail it with
// bad_alloc (exit 1) instead of going unnoticed; its time is bounded only by a generous
// timeout (speed is measured by hand, not asserted).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "tests/support/harness.hpp"

extern char** environ;

namespace evo::testing {
namespace {

using ::testing::HasSubstr;

constexpr rlim_t kAddressSpace = rlim_t{1} << 30;
constexpr auto kTimeout = std::chrono::seconds(60);

struct Outcome {
  std::optional<int> code;  // nullopt: still running at the timeout (then killed)
  std::string err;
};

// Runs `evo args...` with `variables` ("NAME=value") added to the environment and its
// address space limited to kAddressSpace; stderr is kept in `dir`/`label`.err.
Outcome run_bounded(const TestEnv& env, const std::string& label,
                    const std::vector<std::string>& args,
                    const std::vector<std::string>& variables = {}) {
  const char* from_env = std::getenv("EVO_BIN");
  const std::string binary = from_env != nullptr && *from_env != '\0' ? from_env : EVO_BIN_DEFAULT;
  const std::string err_path = (env.dir() / (label + ".err")).string();
  std::vector<std::string> all = {binary};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::vector<std::string> entries;
  for (char** e = environ; *e != nullptr; ++e) entries.emplace_back(*e);
  for (const std::string& v : variables) {
    const std::string name = v.substr(0, v.find('=') + 1);
    std::erase_if(entries, [&](const std::string& e) { return e.rfind(name, 0) == 0; });
    entries.push_back(v);
  }
  std::vector<char*> envp;
  for (auto& e : entries) envp.push_back(e.data());
  envp.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    const struct rlimit limit{kAddressSpace, kAddressSpace};
    ::setrlimit(RLIMIT_AS, &limit);
    const int in = ::open("/dev/null", O_RDONLY);
    const int out = ::open((err_path + ".out").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int err = ::open(err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(in, 0);
    ::dup2(out, 1);
    ::dup2(err, 2);
    ::execve(binary.c_str(), argv.data(), envp.data());
    ::_exit(127);
  }
  Outcome outcome;
  const auto deadline = std::chrono::steady_clock::now() + kTimeout;
  while (true) {
    int status = 0;
    if (::waitpid(pid, &status, WNOHANG) == pid) {
      outcome.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      break;
    }
    if (std::chrono::steady_clock::now() > deadline) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  outcome.err = read_file(err_path);
  return outcome;
}

// A small valid job with `count` demes of `size`.
std::string job_text(const std::string& count, const std::string& size) {
  return "name: \"bounds\"\n"
         "problem { name: \"bench.rastrigin\" bench_rastrigin { dimension: 4 } }\n"
         "demes {\n"
         "  count: " + count + "\n"
         "  size: " + size + "\n"
         "  engine { steady_state { crossover_probability: 0.9 mutation_probability: 1 } }\n"
         "  variation { vector { crossover: UNIFORM mutation: GAUSSIAN } }\n"
         "}\n"
         "budget { evaluations: 100 }\n";
}

void expect_refused(const Outcome& outcome, const std::string& message) {
  ASSERT_TRUE(outcome.code.has_value()) << "still running after the timeout: " << outcome.err;
  EXPECT_EQ(*outcome.code, 2) << outcome.err;
  EXPECT_THAT(outcome.err, HasSubstr(message));
  EXPECT_THAT(outcome.err, ::testing::Not(HasSubstr("bad_alloc")));
}

TEST(BadInput, AValidJobValidatesWithinTheSameAddressSpace) {
  // The control: the limit itself does not stop evo.
  TestEnv env("bad-input-control");
  const auto path = env.write_file("ok.textproto", job_text("2", "10"));
  const Outcome outcome = run_bounded(env, "ok", {"validate", path.string()});
  EXPECT_EQ(outcome.code, 0) << outcome.err;
}

TEST(BadInput, AHugeDemeSizeInAJobFileIsAFieldErrorOnItsLine) {
  TestEnv env("bad-input-deme-size");
  const auto path = env.write_file("size.textproto", job_text("2", "4000000000"));
  expect_refused(run_bounded(env, "size", {"validate", path.string()}),
                 path.string() + ":5: demes.size: 4000000000 exceeds the limit of 1000000 "
                                 "individuals per deme");
}

TEST(BadInput, AHugePopulationOverAllDemesIsAFieldErrorOnItsLine) {
  TestEnv env("bad-input-population");
  const auto path = env.write_file("population.textproto", job_text("4000", "1000"));
  expect_refused(run_bounded(env, "population", {"validate", path.string()}),
                 path.string() + ":5: demes.size: 4000 demes of 1000 are 4000000 individuals, "
                                 "above the limit of 2000000");
}

TEST(BadInput, AJobFileAboveTheSizeLimitIsRefusedUnread) {
  TestEnv env("bad-input-big-file");
  const auto path = env.dir() / "big.textproto";
  {
    std::ofstream out(path);
    const std::string line = "# " + std::string(1021, 'x') + "\n";
    for (int i = 0; i < 10 * 1024; ++i) out << line;  // 10 MiB of comments
  }
  expect_refused(run_bounded(env, "big", {"validate", path.string()}),
                 path.string() + ": the job file has 10485760 bytes, above the limit of 4194304");
  expect_refused(run_bounded(env, "big-run", {"run", path.string(), "--workers", "0", "--run-dir",
                                              (env.dir() / "run").string()}),
                 "above the limit of 4194304");
}

TEST(BadInput, HugeSetOverridesAreFieldErrors) {
  TestEnv env("bad-input-set");
  const std::string run_dir = (env.dir() / "run").string();
  expect_refused(run_bounded(env, "set-size", {"run", "--workers", "0", "--run-dir", run_dir, "--set",
                                               "demes.size=4000000000"}),
                 "--set: demes.size: 4000000000 exceeds the limit of 1000000 individuals per deme");
  expect_refused(run_bounded(env, "set-count", {"run", "--workers", "0", "--run-dir", run_dir, "--set",
                                                "demes.count=4000", "--set", "demes.size=1000"}),
                 "--set: demes.size: 4000 demes of 1000 are 4000000 individuals");
  expect_refused(run_bounded(env, "set-dimension",
                             {"run", "--workers", "0", "--run-dir", run_dir, "--set",
                              "problem.bench_rastrigin.dimension=100000", "--set", "demes.size=1000"}),
                 "above the limit of 100000000 (demes.count x demes.size x genome values)");
  expect_refused(run_bounded(env, "set-malformed", {"run", "--workers", "0", "--set", "demes.size"}),
                 "--set demes.size: expected FIELD.PATH=VALUE");
}

TEST(BadInput, AnExperimentGridOfTooManyPointsIsRefusedBeforeItIsExpanded) {
  TestEnv env("bad-input-grid");
  env.write_file("job.textproto", job_text("2", "10"));
  std::string values;
  for (int v = 1; v <= 20; ++v) values += " " + std::to_string(v);
  // 20^4 = 160 000 methods.
  const auto set = env.write_file("grid.set", "grid g job.textproto\n"
                                              "axis a seed" + values + "\n"
                                              "axis b budget.evaluations" + values + "\n"
                                              "axis c demes.size" + values + "\n"
                                              "axis d stats_every" + values + "\n");
  expect_refused(run_bounded(env, "grid", {"experiment", set.string(), "--dry-run"}),
                 "grid g (line 1): more than 4096 methods in the set");
}

TEST(BadInput, FlagsOutOfRangeOrEmptyNameTheFlagAndItsValues) {
  TestEnv env("bad-input-flags");
  expect_refused(run_bounded(env, "run-dir", {"run", "--run-dir", "", "--workers", "0"}),
                 "--run-dir: empty; give a folder or file name (unset: runs/NAME)");
  for (const std::string workers : {"100000", "-1", "two", ""}) {
    expect_refused(run_bounded(env, "workers" + workers, {"run", "--workers", workers}),
                   "--workers: '" + workers + "' is not an integer in [0, 512]");
  }
  expect_refused(run_bounded(env, "window", {"run", "--window", "0"}),
                 "--window: '0' is not an integer in [1, 4096]");
  expect_refused(run_bounded(env, "shard", {"coordinator", "job.textproto", "--shard", "99999"}),
                 "--shard: '99999' is not an integer in [0, 4095]");
  expect_refused(run_bounded(env, "heartbeat", {"worker", "--heartbeat", "nan"}),
                 "--heartbeat: 'nan' is not a number in [0.1, 30]");
  expect_refused(run_bounded(env, "wait", {"status", "--wait", "1e400"}),
                 "--wait: '1e400' is not a number in [0.1, 600]");
  expect_refused(run_bounded(env, "seed", {"replay", "run", "--seed", "-1"}),
                 "--seed: '-1' is not a non-negative integer");
}

TEST(BadInput, AnInvalidWorkerNameIsRefusedBeforeTheWorkerStarts) {
  TestEnv env("bad-input-worker-name");
  expect_refused(run_bounded(env, "name", {"worker", "--name", "bad name!"}),
                 "--name: 'bad name!' is not a worker name (1 to 96 characters of A-Z a-z 0-9 _ . -)");
  expect_refused(run_bounded(env, "long", {"worker", "--name", std::string(97, 'w')}),
                 "is not a worker name");
  expect_refused(run_bounded(env, "procs", {"worker", "--name", std::string(95, 'w'), "--procs", "20"}),
                 "is too long for --procs 20");
  expect_refused(run_bounded(env, "jobs", {"worker", "--jobs", "a,b c"}),
                 "--jobs: 'b c' is not a job name");
}

TEST(BadInput, BadEnvironmentVariablesAreNamedWithTheirValidValues) {
  TestEnv env("bad-input-environment");
  expect_refused(run_bounded(env, "domain", {"status", "--wait", "0.1"}, {"EVO_DDS_DOMAIN=999"}),
                 "EVO_DDS_DOMAIN: '999' is not a DDS domain id (an integer from 0 to 230; unset: 0)");
  expect_refused(run_bounded(env, "domain-text", {"worker"}, {"EVO_DDS_DOMAIN=one"}),
                 "EVO_DDS_DOMAIN: 'one' is not a DDS domain id");
  expect_refused(run_bounded(env, "level", {"problems"}, {"EVO_LOG_LEVEL=chatty"}),
                 "EVO_LOG_LEVEL: 'chatty' is not a log level (trace, debug, info, warn, error, "
                 "critical, off)");
  expect_refused(run_bounded(env, "plugins", {"problems"}, {"EVO_PLUGIN_PATH=/nonexistent/p.so"}),
                 "EVO_PLUGIN_PATH: '/nonexistent/p.so' does not exist");
  expect_refused(run_bounded(env, "data", {"problems"}, {"EVO_DATA_DIR=/nonexistent"}),
                 "EVO_DATA_DIR: '/nonexistent' is not a folder");
  expect_refused(run_bounded(env, "uri", {"status"}, {"CYCLONEDDS_URI=file:///nonexistent.xml"}),
                 "CYCLONEDDS_URI: '/nonexistent.xml' is not a file");
  expect_refused(run_bounded(env, "identity", {"status"},
                             {"EVO_DDS_SECURITY=" + env.dir().string(), "EVO_DDS_IDENTITY=a/b"}),
                 "EVO_DDS_IDENTITY: 'a/b' is not an identity name");
}

}  // namespace
}  // namespace evo::testing
