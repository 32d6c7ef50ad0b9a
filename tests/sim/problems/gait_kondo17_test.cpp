// gait.kondo17 (Paper VII): fitness T_SG / T, 0 for a fall, 0.1 for missing the gate.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include "algorithms/contracts.hpp"
#include "algorithms/representation.hpp"
#include "tests/sim/problems/typed_spec.hpp"
#include "sim/problems/builtin.hpp"
#include "sim/problems/detail/gait_problem.hpp"
#include "sim/robots/kondo17.hpp"

namespace evo::sim {
namespace {

proto::Genome genome_of(const proto::GaitGenome& gait) {
  proto::Genome genome;
  *genome.mutable_gait() = gait;
  return genome;
}

const algorithms::Problem& problem() {
  static const std::unique_ptr<const algorithms::Problem> built = [] {
    proto::ProblemSpec spec;
    spec.set_name("gait.kondo17");
    return builtin_problems().make(spec);
  }();
  return *built;
}

TEST(GaitKondo17, StandardGaitScoresOneAndTSgIsMeasured) {
  const auto& gait = dynamic_cast<const detail::GaitKondo17Problem&>(problem());
  EXPECT_GT(gait.t_sg(), 25.0);
  EXPECT_LT(gait.t_sg(), 60.0);
  const algorithms::Evaluation sg = problem().evaluate(genome_of(kondo17::standard_gait()), 5);
  EXPECT_DOUBLE_EQ(sg.fitness, 1.0);
  EXPECT_EQ(sg.measures.at("fell"), 0.0);
  EXPECT_EQ(sg.measures.at("states"), 6.0);
  EXPECT_DOUBLE_EQ(sg.measures.at("t_sg"), gait.t_sg());
  EXPECT_LT(sg.measures.at("coast_travel"), 0.01 * sg.measures.at("distance"));  // it walks
}

TEST(GaitKondo17, SchemaSeedsTheStandardGaitWithPaper7FrozenServos) {
  const proto::GenomeSchema schema = problem().schema();
  EXPECT_EQ(schema.kind(), proto::GenomeSchema::GAIT);
  EXPECT_EQ(schema.gait().servos(), 17u);
  EXPECT_THAT(schema.gait().frozen(), ::testing::ElementsAre(7, 11, 12, 16));
  EXPECT_EQ(schema.gait().seed().SerializeAsString(),
            kondo17::standard_gait().SerializeAsString());
  const auto rep = algorithms::make_representation(schema, {});
  EXPECT_EQ(rep->name(), "gait");
}

TEST(GaitKondo17, FallScoresZeroAndStandingStillScoresTheMissedGateValue) {
  proto::GaitGenome fast = kondo17::standard_gait();
  for (auto& state : *fast.mutable_states()) state.set_ramp(0);
  const algorithms::Evaluation fell = problem().evaluate(genome_of(fast), 0);
  EXPECT_EQ(fell.fitness, 0.0);
  EXPECT_EQ(fell.measures.at("fell"), 1.0);
  // One state at the servo zeros: the robot stands until the board's 100 states are done.
  proto::GaitGenome still;
  proto::GaitState& state = *still.add_states();
  for (const auto& spec : kondo17::kServoSpecs) state.add_angles(spec.zero);
  state.set_ramp(0);
  const algorithms::Evaluation stood = problem().evaluate(genome_of(still), 0);
  EXPECT_DOUBLE_EQ(stood.fitness, detail::kPaper7MissedGateFitness);
  EXPECT_EQ(stood.measures.at("fell"), 0.0);
  EXPECT_EQ(stood.measures.at("crossed"), 0.0);
  EXPECT_EQ(stood.measures.at("executed_states"), 100.0);
  EXPECT_LT(stood.measures.at("coast_travel"), 1e-4);  // rigid, and nowhere to go
}

TEST(GaitKondo17, LoweringTheStandardGaitsRampsDoesNotMakeItFaster) {
  // Paper VII §III: reducing the standard gait's ramping parameters alone "was shown to lead
  // to a highly unstable gait". Here every R - 1 walks out of the gate and every R - 2 falls.
  for (const int lower : {1, 2}) {
    proto::GaitGenome quicker = kondo17::standard_gait();
    for (auto& state : *quicker.mutable_states()) state.set_ramp(std::max(0, state.ramp() - lower));
    const algorithms::Evaluation walk = problem().evaluate(genome_of(quicker), 0);
    EXPECT_LT(walk.fitness, 1.0) << "R - " << lower;
    if (lower == 1) {
      EXPECT_DOUBLE_EQ(walk.fitness, detail::kPaper7MissedGateFitness);
      EXPECT_EQ(walk.measures.at("fell"), 0.0);
      EXPECT_GT(std::abs(walk.measures.at("lateral")), 0.15);
    } else {
      EXPECT_EQ(walk.fitness, 0.0);
      EXPECT_EQ(walk.measures.at("fell"), 1.0);
    }
  }
}

TEST(GaitKondo17, BadGenomesAndParametersAreRejected) {
  proto::GaitGenome bad = kondo17::standard_gait();
  bad.mutable_states(0)->set_angles(3, 300);
  EXPECT_THROW(problem().evaluate(genome_of(bad), 0), InvalidInput);
  // The old form is refused, naming the typed field.
  proto::ProblemSpec spec;
  spec.set_name("gait.kondo17");
  (*spec.mutable_params())["servo_gain"] = 50;
  EXPECT_THAT([&] { builtin_problems().make(spec); },
              ::testing::ThrowsMessage<InvalidInput>(::testing::HasSubstr(
                  "this one is now problem.gait_kondo17.servos.gain")));
  EXPECT_THAT([] { builtin_problems().make(typed_spec("gait.kondo17", "physics { time_step: 1 }")); },
              ::testing::ThrowsMessage<InvalidInput>(::testing::HasSubstr(
                  "problem.gait_kondo17.physics.time_step: 1 is outside [0.0001, 0.05]")));
}

TEST(GaitKondo17, ReplayWritesTrajectoryStatesAndJointPlots) {
  const auto dir = std::filesystem::temp_directory_path() / "gait_kondo17_replay_test";
  std::filesystem::remove_all(dir);
  ASSERT_TRUE(problem().write_replay(genome_of(kondo17::standard_gait()), 0, dir, "best"));
  for (const char* file : {"best.csv", "best.svg", "best.json", "best_states.csv", "best_joints.svg"}) {
    EXPECT_TRUE(std::filesystem::exists(dir / file)) << file;
  }
  std::ifstream states(dir / "best_states.csv");
  std::string header, first;
  std::getline(states, header);
  std::getline(states, first);
  EXPECT_EQ(first, "1,9,11,90,120,150,169,90,97,85,49,127,80,103,69,114,46,78,6");
  std::ifstream json(dir / "best.json");
  std::stringstream buffer;
  buffer << json.rdbuf();
  const std::string text = buffer.str();
  EXPECT_THAT(text, ::testing::HasSubstr("\"fitness\":1,"));
  EXPECT_THAT(text, ::testing::HasSubstr("lateral"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace evo::sim
