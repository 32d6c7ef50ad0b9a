// End-to-end: Paper VII's evaluations on the physical robot, over DDS. A gait.kondo17 job
// pinned to the operator worker `evo worker --operator` (dispatch.workers), whose stdin is a
// FIFO this test types into as a person at the robot would: it waits for each gait to be
// shown, checks the gait file written for the robot's board, answers with bad lines first
// and then the outcome. A simulating worker on the same domain gets nothing; the job's lease
// is 1 s but the operator worker's own long lease keeps its slow first answer from being
// re-issued.
#include <fcntl.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "tests/support/harness.hpp"

namespace evo::testing {
namespace {

using std::chrono::milliseconds;
using ::testing::HasSubstr;
using ::testing::Not;
using ::testing::StartsWith;

constexpr const char* kShown = "---- evaluate on the robot";

std::string operator_job(const std::string& name) {
  std::ostringstream t;
  t << "name: \"" << name << "\"\n"
    << "problem { name: \"gait.kondo17\" }\n"
    << "demes { count: 1 size: 4\n"
    << "  engine { generational { tournament_size: 2 crossover_probability: 0\n"
    << "    mutation_probability: 1 elitism: 1 } }\n"
    << "  variation { gait {} } }\n"
    << "budget { evaluations: 6 }\n"
    << "dispatch { lease_seconds: 1 workers: \"robot-1\" }\n"
    << "stats_every: 2\n"
    << "seed: 5\n";
  return t.str();
}

// One evaluation's typing: lines refused first, then the outcome.
struct Answer {
  std::vector<std::string> refused;
  std::string outcome;
  double fitness;  // with --t-sg 40
};

TEST(OperatorEndToEnd, APinnedOperatorWorkerEvaluatesEveryTaskFromTypedOutcomes) {
  TestEnv env("operator");
  const auto job = env.write_file("job.textproto", operator_job("operator-e2e"));
  const auto run_dir = env.dir() / "run";
  const auto fifo = env.dir() / "operator.in";
  const auto gait_file = env.dir() / "robot.gait";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // Held open for writing first, so that the worker's open for reading does not block.
  const int keyboard = ::open(fifo.c_str(), O_RDWR);
  ASSERT_GE(keyboard, 0);

  Process coordinator(env.dir(), "coordinator",
                      {"coordinator", job.string(), "--run-dir", run_dir.string()});  // its info lines are read
  Process bystander(env.dir(), "bystander",
                    {"worker", "--jobs", "operator-e2e", "--name", "bystander", "--exit-when-done"});
  Process robot(env.dir(), "robot",
                {"worker", "--jobs", "operator-e2e", "--name", "robot-1", "--exit-when-done",
                 "--operator", "--gait-out", gait_file.string(), "--t-sg", "40"},
                fifo);

  const std::vector<Answer> answers = {
      {{"soon", "-2"}, "40", 1.0},  // answered 2.5 s after it is shown: beyond the job's lease
      {{}, "fell", 0.0},
      {{""}, " MISSED ", 0.1},
      {{"20 s"}, "20", 2.0},
      {{}, "32", 1.25},
      {{"nan", "1e9"}, "25", 1.6},
  };
  std::size_t refused = 0;
  for (std::size_t k = 0; k < answers.size(); ++k) {
    ASSERT_TRUE(eventually([&] { return count_of(robot.out(), kShown) == k + 1; },
                           milliseconds(90000)))
        << "gait " << k + 1 << " never shown:\n" << robot.out() << robot.err();
    // The board's file holds the gait just shown, in the documented text format.
    const std::string gait = read_file(gait_file);
    EXPECT_THAT(gait, StartsWith("gait "));
    EXPECT_THAT(gait, HasSubstr("\nend\n"));
    const std::string out = robot.out();
    EXPECT_THAT(out.substr(out.rfind(kShown)), HasSubstr(gait));
    if (k == 0) std::this_thread::sleep_for(milliseconds(2500));
    std::string typed;
    for (const std::string& line : answers[k].refused) typed += line + "\n";
    typed += answers[k].outcome + "\n";
    ASSERT_EQ(::write(keyboard, typed.data(), typed.size()), static_cast<ssize_t>(typed.size()));
    refused += answers[k].refused.size();
    const std::string expected_fitness = "fitness " + [&] {
      std::ostringstream f;
      f << answers[k].fitness;
      return f.str();
    }();
    // (The answer itself is not echoed: "fitness" follows the prompt on its line.)
    ASSERT_TRUE(eventually([&] { return count_of(robot.out(), "fitness ") == k + 1; },
                           milliseconds(30000)))
        << robot.out();
    EXPECT_THAT(robot.out().substr(robot.out().rfind("fitness ")),
                StartsWith(expected_fitness + "\n"));
  }
  ASSERT_EQ(coordinator.wait(milliseconds(60000)), 0) << coordinator.err();
  EXPECT_EQ(robot.wait(milliseconds(20000)), 0) << robot.err();
  bystander.wait(milliseconds(20000));
  ::close(keyboard);

  EXPECT_EQ(count_of(robot.out(), "refused: "), refused);
  EXPECT_EQ(count_of(robot.out(), kShown), answers.size());  // each gait shown once
  EXPECT_EQ(summary_value(run_dir, "evaluations"), 6);
  EXPECT_EQ(summary_value(run_dir, "reissued"), 0);  // the operator's lease outlasted its wait
  EXPECT_EQ(summary_value(run_dir, "robot-1"), 6);
  EXPECT_DOUBLE_EQ(summary_value(run_dir, "best"), 2.0);
  EXPECT_THAT(read_file(run_dir / "summary.json"), Not(HasSubstr("bystander")));
  EXPECT_THAT(coordinator.err(), HasSubstr("worker bystander is not in dispatch.workers"));
}

}  // namespace
}  // namespace evo::testing
