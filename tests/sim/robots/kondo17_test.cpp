// The kondo17 servo humanoid (Paper VII): model, set value mapping, gait playback, and the
// standard gait of Table I walking in ODE.
#include "sim/robots/kondo17.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <span>
#include <vector>

#include "sim/problems/detail/gait_walk.hpp"
#include "sim/robots/biped.hpp"

namespace evo::sim {
namespace {

// The settings gait.kondo17 uses by default (sim/problems/gait_kondo17.cpp).
detail::GaitWalkSettings default_settings() {
  detail::GaitWalkSettings settings;
  settings.world = biped_world_config(0.02, StepMethod::kStandard);
  settings.options.servo_gain = 50.0;
  settings.options.lazy_motor_bounds = true;
  settings.timing.ramp_base = 0.1;
  settings.timing.ramp_step = 0.2;
  settings.timing.start_step_time = 2.0;
  settings.gate_half_width = 0.15;
  settings.checkpoint_steps = 10;
  return settings;
}

TEST(Kondo17, ModelIsThePaperSizedSeventeenServoRobot) {
  const ArticulatedModel model = load_articulated_model("gaits/models/kondo17.model");
  EXPECT_EQ(model.num_dofs(), 17u);
  EXPECT_NEAR(model.height(), kondo17::kPaper7Height, 1e-9);
  EXPECT_NEAR(model.total_mass(), 1.18, 0.01);
  for (std::size_t d = 0; d < model.num_dofs(); ++d) {
    EXPECT_NEAR(model.dof_max_torque[d], 0.85, 1e-12);
    EXPECT_NEAR(model.dof_speed[d], 6.16, 0.01);
  }
}

TEST(Kondo17, ServoZerosMapToTheStartPoseAndOneUnitIsOneDegree) {
  const ArticulatedModel model = load_articulated_model("gaits/models/kondo17.model");
  const ServoMapping mapping = kondo17::servo_mapping(model);
  ASSERT_EQ(mapping.servos(), 17u);
  std::vector<double> values(17);
  for (int s = 0; s < 17; ++s) values[static_cast<std::size_t>(s)] = kondo17::kServoSpecs[s].zero;
  std::vector<double> targets(17);
  mapping.angles(values, targets);
  for (const double t : targets) EXPECT_EQ(t, 0.0);
  values[9] += 10;  // servo 10, the left knee: decreasing values bend it
  mapping.angles(values, targets);
  EXPECT_NEAR(targets[static_cast<std::size_t>(model.find_dof("left_knee"))],
              -10 * std::numbers::pi / 180, 1e-12);
  // Table I keeps each foot parallel to the torso: hip + knee + ankle pitch within 4 degrees.
  for (const auto& row : kondo17::kStandardGait) {
    for (int s = 0; s < 17; ++s) values[static_cast<std::size_t>(s)] = row[s];
    mapping.angles(values, targets);
    for (const char* side : {"left_", "right_"}) {
      const std::string p(side);
      const double sum = targets[static_cast<std::size_t>(model.find_dof(p + "hip_pitch"))] +
                         targets[static_cast<std::size_t>(model.find_dof(p + "knee"))] +
                         targets[static_cast<std::size_t>(model.find_dof(p + "ankle_pitch"))];
      EXPECT_LT(std::abs(sum), 4.5 * std::numbers::pi / 180) << p;
    }
  }
}

TEST(GaitPlayback, StartStepThenCyclicStatesTimedByTheRampOfTheStateLeft) {
  const ArticulatedModel model = load_articulated_model("gaits/models/kondo17.model");
  const ServoMapping mapping = kondo17::servo_mapping(model);
  GaitTiming timing;
  timing.ramp_base = 0.1;
  timing.ramp_step = 0.2;
  timing.start_step_time = 2.0;
  timing.max_states = 7;
  const proto::GaitGenome sg = kondo17::standard_gait();
  GaitPlayback playback(sg, mapping, timing);
  // Start step 2 s, then ramps of states 1..6 and 1 again: 6 3 3 6 3 3 6.
  EXPECT_NEAR(playback.end_time(), 2.0 + 7 * 0.1 + 0.2 * (6 + 3 + 3 + 6 + 3 + 3 + 6), 1e-12);
  std::vector<double> out(17);
  ASSERT_TRUE(playback.set_values_at(1.0, out));  // halfway from the zeros to state 1
  EXPECT_NEAR(out[9], (118 + 49) / 2.0, 1e-9);
  ASSERT_TRUE(playback.set_values_at(2.0 + 0.65, out));  // halfway from state 1 to state 2
  EXPECT_NEAR(out[13], (69 + 107) / 2.0, 1e-9);
  EXPECT_EQ(playback.executed_states(), 1);
  EXPECT_FALSE(playback.set_values_at(100.0, out));
  EXPECT_EQ(out[13], 107);  // the 7th transition ends in state 2
}

TEST(Kondo17, ARobotRestoredIntoAFreshWorldStepsAsTheCopyItWasSavedFrom) {
  // The standard gait's set values for 3 s, a save and restore, then 1 s more: the robot
  // restored into a fresh BipedData and the one restored into itself step bit for bit alike.
  const ArticulatedModel model = load_articulated_model("gaits/models/kondo17.model");
  const ServoMapping mapping = kondo17::servo_mapping(model);
  const detail::GaitWalkSettings settings = default_settings();
  GaitPlayback playback(kondo17::standard_gait(), mapping, settings.timing);
  BipedData walked(model, settings.world, settings.options);
  std::vector<double> values(mapping.servos());
  std::vector<double> targets(model.num_dofs());
  const auto command = [&](BipedData& data) {
    playback.set_values_at(data.time(), values);
    mapping.angles(values, targets);
    set_servo_targets(model, data, targets);
  };
  while (walked.time() < 3.0) {
    command(walked);
    ASSERT_EQ(step_biped(model, walked), StepStatus::kOk);
  }
  BipedSnapshot snapshot;
  save_biped(walked, snapshot);
  restore_biped(walked, snapshot);
  BipedData fresh(model, settings.world, settings.options);
  restore_biped(fresh, snapshot);
  EXPECT_EQ(fresh.steps(), walked.steps());
  EXPECT_EQ(fresh.time(), walked.time());
  for (int step = 0; step < 50; ++step) {
    command(walked);
    ASSERT_EQ(step_biped(model, walked), StepStatus::kOk);
    command(fresh);  // the same time: the same set values
    ASSERT_EQ(step_biped(model, fresh), StepStatus::kOk);
  }
  for (std::size_t l = 0; l < model.num_links(); ++l) {
    const dReal* a = dBodyGetPosition(walked.body(static_cast<int>(l)));
    const dReal* b = dBodyGetPosition(fresh.body(static_cast<int>(l)));
    for (int k = 0; k < 3; ++k) EXPECT_EQ(a[k], b[k]) << model.link_name[l];
  }
  EXPECT_EQ(walked.joint_angle(), fresh.joint_angle());
  EXPECT_EQ(walked.total_energy(), fresh.total_energy());
  EXPECT_EQ(walked.retaken_steps(), fresh.retaken_steps());
  // The robot moved in those steps: the comparison is not of two robots at rest.
  EXPECT_NE(walked.joint_angle(), snapshot.state.angle_);
}

TEST(Kondo17, StandsStillWithNoCommands) {
  const ArticulatedModel model = load_articulated_model("gaits/models/kondo17.model");
  BipedData data(model, biped_world_config(0.01, StepMethod::kStandard));
  const dReal* start = dBodyGetPosition(data.body(model.torso_link));
  const double x0 = start[0];
  const double z0 = start[2];
  for (int step = 0; step < 1000 && !data.fallen(); ++step) step_biped(model, data);  // 10 s
  EXPECT_FALSE(data.fallen());
  const dReal* end = dBodyGetPosition(data.body(model.torso_link));
  EXPECT_NEAR(end[0], x0, 0.005);
  EXPECT_NEAR(end[2], z0, 0.005);
}

TEST(Kondo17, StandardGaitWalksForwardWithoutFalling) {
  const ArticulatedModel model = load_articulated_model("gaits/models/kondo17.model");
  const ServoMapping mapping = kondo17::servo_mapping(model);
  const detail::GaitWalkResult walk =
      detail::walk_gait(model, mapping, kondo17::standard_gait(), default_settings(), 0);
  EXPECT_FALSE(walk.fell);
  EXPECT_FALSE(walk.blown_up);
  EXPECT_TRUE(walk.crossed);
  EXPECT_TRUE(walk.in_gate);
  EXPECT_NEAR(walk.forward, 0.53, 0.01);
  // Paper VII's robot took 36.4 s; ours, with our ramp timing, between 25 and 60 s.
  EXPECT_GT(walk.time, 25.0);
  EXPECT_LT(walk.time, 60.0);
  EXPECT_LT(walk.executed_states, 100);
}

TEST(Kondo17, LazyMotorBoundsTakeTheStepsOfBoundingEveryMotor) {
  // gait.kondo17's stepping (20 ms, gain 50 /s): the standard gait saturates servos in some
  // steps, so both paths of BipedOptions::lazy_motor_bounds run: free motors, and steps
  // taken again with a motor bounded.
  const ArticulatedModel model = load_articulated_model("gaits/models/kondo17.model");
  const ServoMapping mapping = kondo17::servo_mapping(model);
  detail::GaitWalkSettings settings = default_settings();
  std::vector<std::vector<double>> paths[2];
  std::vector<std::uint64_t> retaken[2];  // steps taken again so far, after each step
  for (int lazy = 0; lazy < 2; ++lazy) {
    settings.options.lazy_motor_bounds = lazy == 1;
    detail::walk_gait(model, mapping, kondo17::standard_gait(), settings, 0,
                      [&](const BipedData& data, std::span<const double>) {
                        std::vector<double> state;
                        for (std::size_t l = 0; l < model.num_links(); ++l) {
                          const dReal* p = dBodyGetPosition(data.body(static_cast<int>(l)));
                          state.insert(state.end(), p, p + 3);
                        }
                        paths[lazy].push_back(state);
                        retaken[lazy].push_back(data.retaken_steps());
                      });
  }
  EXPECT_EQ(retaken[0].back(), 0u);
  // 5 s: the start step and the first states. Later the rounding differences grow, as in
  // any walk: 1e-13 m at 5 s is millimetres by 10 s.
  const std::size_t compared = 250;
  ASSERT_GE(paths[0].size(), compared);
  ASSERT_GE(paths[1].size(), compared);
  double largest = 0.0;
  for (std::size_t k = 0; k < compared; ++k) {
    for (std::size_t i = 0; i < paths[0][k].size(); ++i) {
      largest = std::max(largest, std::abs(paths[0][k][i] - paths[1][k][i]));
    }
  }
  EXPECT_LT(largest, 1e-9) << "m, largest link position difference in " << compared << " steps";
  // Both paths ran within the compared steps; few steps are taken twice.
  EXPECT_GT(retaken[1][compared - 1], 0u);
  EXPECT_LT(retaken[1].back(), paths[1].size() / 4);
}

TEST(Kondo17, LazyMotorBoundsDriveAJointIntoItsStopAsBoundedMotorsDo) {
  // Both arms driven at full speed into their stops for 2 s: at a stop a motor stays bounded
  // (ODE then applies its limit as a torque of its own; an unbounded one there would blow the
  // world up), so the lazy and the bounded robot move alike.
  const ArticulatedModel model = load_articulated_model("gaits/models/kondo17.model");
  const int elbow = model.find_dof("left_elbow");
  const int shoulder = model.find_dof("right_shoulder_pitch");
  std::vector<int> directions(model.num_dofs(), 0);
  directions[static_cast<std::size_t>(elbow)] = 1;
  directions[static_cast<std::size_t>(shoulder)] = -1;
  std::vector<double> angles[2];
  for (int lazy = 0; lazy < 2; ++lazy) {
    BipedOptions options;
    options.lazy_motor_bounds = lazy == 1;
    BipedData data(model, biped_world_config(0.02, StepMethod::kStandard), options);
    for (int step = 0; step < 100; ++step) {
      set_direction_commands(model, data, directions);
      ASSERT_EQ(step_biped(model, data), StepStatus::kOk) << "lazy " << lazy << " step " << step;
      angles[lazy].push_back(data.joint_angle()[static_cast<std::size_t>(elbow)]);
      angles[lazy].push_back(data.joint_angle()[static_cast<std::size_t>(shoulder)]);
    }
    EXPECT_NEAR(data.joint_angle()[static_cast<std::size_t>(elbow)],
                model.dof_upper_limit[static_cast<std::size_t>(elbow)], 0.02);
    EXPECT_NEAR(data.joint_angle()[static_cast<std::size_t>(shoulder)],
                model.dof_lower_limit[static_cast<std::size_t>(shoulder)], 0.02);
  }
  for (std::size_t k = 0; k < angles[0].size(); ++k) {
    EXPECT_NEAR(angles[1][k], angles[0][k], 1e-9) << "sample " << k;
  }
}

TEST(Kondo17, StandardGaitWithFastestRampsFalls) {
  // Paper VII §IV: reducing the ramps of the SG alone "was shown to lead to a highly
  // unstable gait".
  const ArticulatedModel model = load_articulated_model("gaits/models/kondo17.model");
  const ServoMapping mapping = kondo17::servo_mapping(model);
  proto::GaitGenome fast = kondo17::standard_gait();
  for (auto& state : *fast.mutable_states()) state.set_ramp(0);
  const detail::GaitWalkResult walk =
      detail::walk_gait(model, mapping, fast, default_settings(), 0);
  EXPECT_TRUE(walk.fell);
  EXPECT_FALSE(walk.crossed);
}

}  // namespace
}  // namespace evo::sim
