// The operator evaluator: input checking, the gait text shown and written, Paper VII's
// fitness from the typed outcome (a scripted stdin).
#include "worker/operator_evaluator.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "algorithms/contracts.hpp"
#include "sim/problems/builtin.hpp"
#include "sim/robots/kondo17.hpp"

namespace evo::worker {
namespace {

using ::testing::HasSubstr;

TEST(OperatorOutcome, ParsesTimesFellAndMissed) {
  std::string error;
  auto time = parse_operator_outcome(" 36.4 ", error);
  ASSERT_TRUE(time.has_value());
  EXPECT_DOUBLE_EQ(time->time, 36.4);
  EXPECT_FALSE(time->fell);
  auto fell = parse_operator_outcome("FELL", error);
  ASSERT_TRUE(fell.has_value());
  EXPECT_TRUE(fell->fell);
  auto missed = parse_operator_outcome("missed\r", error);
  ASSERT_TRUE(missed.has_value());
  EXPECT_TRUE(missed->missed_gate);
}

TEST(OperatorOutcome, RejectsBadInputWithAReason) {
  for (const char* bad : {"", "abc", "-3", "0", "1e9", "12s", "nan", "inf", "fell down"}) {
    std::string error;
    EXPECT_FALSE(parse_operator_outcome(bad, error).has_value()) << bad;
    EXPECT_FALSE(error.empty()) << bad;
  }
}

proto::Genome standard_gait_genome() {
  proto::Genome genome;
  *genome.mutable_gait() = sim::kondo17::standard_gait();
  return genome;
}

std::unique_ptr<const algorithms::Problem> kondo_problem() {
  proto::ProblemSpec spec;
  spec.set_name("gait.kondo17");
  return sim::builtin_problems().make(spec);
}

TEST(OperatorProblem, ShowsTheGaitAsksUntilTheInputIsValidAndScoresAsPaper7) {
  const auto file = std::filesystem::temp_directory_path() / "operator_gait_out.txt";
  std::filesystem::remove(file);
  std::istringstream in("bogus\n-1\n18.2\n");
  std::ostringstream out;
  OperatorIo io;
  io.in = &in;
  io.out = &out;
  io.gait_out = file.string();
  OperatorProblem problem(kondo_problem(), io);
  EXPECT_EQ(problem.name(), "gait.kondo17");
  const algorithms::Evaluation evaluation = problem.evaluate(standard_gait_genome(), 0);
  EXPECT_DOUBLE_EQ(evaluation.fitness, 36.4 / 18.2);  // T_SG / T
  EXPECT_EQ(evaluation.measures.at("time"), 18.2);
  const std::string shown = out.str();
  EXPECT_THAT(shown, HasSubstr("gait 6 17\nstate 1: 9 11 90 120 150 169 90 97 85 49 127 80 103 "
                               "69 114 46 78 R 6\n"));
  EXPECT_EQ(std::count(shown.begin(), shown.end(), '?'), 3);  // asked three times
  EXPECT_THAT(shown, HasSubstr("refused: 'bogus'"));
  std::ifstream written(file);
  std::stringstream content;
  content << written.rdbuf();
  EXPECT_EQ(content.str(), gait_text(sim::kondo17::standard_gait()));
  std::filesystem::remove(file);
}

TEST(OperatorProblem, FallScoresZeroMissedGateScoresOneTenthAndEndOfInputFails) {
  std::istringstream in("fell\nmissed\n");
  std::ostringstream out;
  OperatorIo io;
  io.in = &in;
  io.out = &out;
  OperatorProblem problem(kondo_problem(), io);
  EXPECT_EQ(problem.evaluate(standard_gait_genome(), 0).fitness, 0.0);
  EXPECT_DOUBLE_EQ(problem.evaluate(standard_gait_genome(), 0).fitness, 0.1);
  EXPECT_THROW(problem.evaluate(standard_gait_genome(), 0), std::runtime_error);
  proto::Genome bad = standard_gait_genome();
  bad.mutable_gait()->mutable_states(0)->set_ramp(9);
  EXPECT_THROW(problem.evaluate(bad, 0), InvalidInput);
}

TEST(OperatorProblem, RegistryWrapsEveryBuiltinProblem) {
  std::istringstream in;
  std::ostringstream out;
  OperatorIo io;
  io.in = &in;
  io.out = &out;
  const algorithms::ProblemRegistry registry = operator_registry(sim::builtin_problems(), io);
  EXPECT_EQ(registry.list().size(), sim::builtin_problems().list().size());
  EXPECT_TRUE(registry.contains("gait.kondo17"));
  EXPECT_THAT(registry.list().front().second, HasSubstr("operator-evaluated"));
}

}  // namespace
}  // namespace evo::worker
