// The elvina12 servo humanoid (Paper I): model, set value mapping, the 126-gene layout and
// the hand-coded gait walking in ODE.
#include "sim/robots/elvina12.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "sim/problems/detail/gait_walk.hpp"
#include "sim/robots/biped.hpp"

namespace evo::sim {
namespace {

detail::GaitWalkSettings walk_settings(int cycles) {
  detail::GaitWalkSettings settings;
  settings.world = biped_world_config(0.01, StepMethod::kStandard);
  settings.timing.start_step_time = 2.0;
  settings.timing.max_states = cycles * elvina12::kStates;
  settings.distance = 100.0;
  settings.gate_half_width = 100.0;
  return settings;
}

detail::GaitWalkResult walk(const std::vector<std::int64_t>& genes, int cycles) {
  const ArticulatedModel model = load_articulated_model("gaits/models/elvina12.model");
  const ServoMapping mapping = elvina12::servo_mapping(model);
  const auto timing = elvina12::state_timing(genes);
  GaitTiming board;
  board.start_step_time = 2.0;
  board.max_states = cycles * elvina12::kStates;
  return detail::walk_playback(model, mapping,
                               GaitPlayback(elvina12::gait_states(genes), mapping, board, timing),
                               walk_settings(cycles), 0);
}

TEST(Elvina12, ModelIsThePaperSizedTwelveServoRobot) {
  const ArticulatedModel model = load_articulated_model("gaits/models/elvina12.model");
  EXPECT_EQ(model.num_dofs(), 12u);
  EXPECT_NEAR(model.height(), elvina12::kPaper1Height, 1e-9);
  EXPECT_NEAR(model.total_mass(), elvina12::kPaper1Mass, 0.02);
  int strong = 0;
  for (std::size_t d = 0; d < model.num_dofs(); ++d) strong += model.dof_max_torque[d] > 0.5;
  // Thesis §5.2: servos of 0.87 N m and 0.38 N m; ours has 6 of each (the model's comment).
  EXPECT_EQ(strong, 6);
}

TEST(Elvina12, HandCodedGenesFollowPaper1Layout) {
  const std::vector<std::int64_t> genes = elvina12::hand_coded_genes();
  ASSERT_EQ(genes.size(), 126u);
  for (const std::int64_t gene : genes) {
    EXPECT_GE(gene, 0);
    EXPECT_LE(gene, 255);
  }
  const proto::GaitGenome gait = elvina12::gait_states(genes);
  ASSERT_EQ(gait.states_size(), 9);
  EXPECT_EQ(gait.states(3).angles(9), 108);  // state 4, servo 10 (right knee): gene 3 * 14 + 9
  const auto timing = elvina12::state_timing(genes);
  EXPECT_NEAR(timing[0].transition, (256 - 226) * 0.01, 1e-12);  // gene 12
  EXPECT_NEAR(timing[0].hold, 5 * 0.01, 1e-12);                  // gene 13
  EXPECT_NEAR(timing[1].hold, 0.0, 1e-12);
}

TEST(Elvina12, ServoCentresMapToTheStartPoseExceptTheOffsetKnees) {
  const ArticulatedModel model = load_articulated_model("gaits/models/elvina12.model");
  const ServoMapping mapping = elvina12::servo_mapping(model);
  std::vector<double> values(12, 128.0);
  values[4] = 240;
  values[9] = 15;
  std::vector<double> targets(12);
  mapping.angles(values, targets);
  for (const double t : targets) EXPECT_EQ(t, 0.0);
  values[9] = 15 + 255;  // the right knee's whole range: 180 degrees of bend
  mapping.angles(values, targets);
  EXPECT_NEAR(targets[static_cast<std::size_t>(model.find_dof("right_knee"))], std::numbers::pi,
              1e-12);
}

TEST(Elvina12, HandCodedGaitWalksForwardWithoutFalling) {
  const detail::GaitWalkResult result = walk(elvina12::hand_coded_genes(), 4);
  EXPECT_FALSE(result.fell);
  EXPECT_FALSE(result.blown_up);
  EXPECT_GT(result.forward, 0.1);
  EXPECT_LT(std::abs(result.heading), 0.5);
  EXPECT_EQ(result.executed_states, 36);
}

}  // namespace
}  // namespace evo::sim
