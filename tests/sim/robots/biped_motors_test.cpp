// BipedData (Papers II and III): direction, servo and PD motor commands.
#include "sim/robots/biped.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <numbers>
#include <vector>

#include "tests/sim/robots/biped_support.hpp"

namespace evo::sim {
namespace {

TEST(BipedMotors, DirectionCommandMovesTheJointAtThePresetSpeed) {
  const ArticulatedModel model = load("biped26_adult.model");
  const WorldConfig config = paper3_world_config();
  BipedData data(model, config);
  const auto elbow = static_cast<std::size_t>(model.find_dof("left_elbow"));
  std::vector<int> directions(model.num_dofs(), 0);
  directions[elbow] = 1;
  set_direction_commands(model, data, directions);
  ASSERT_TRUE(run(model, data, steps_for(config, 0.5)));
  const double expected = 0.5 * model.dof_speed[elbow];
  EXPECT_NEAR(data.joint_angle()[elbow], expected, 0.1 * expected);
  // Reversing brings it back at the same speed.
  directions[elbow] = -1;
  set_direction_commands(model, data, directions);
  ASSERT_TRUE(run(model, data, steps_for(config, 0.25)));
  EXPECT_NEAR(data.joint_angle()[elbow], 0.5 * expected, 0.1 * expected);
  // 0 holds it there.
  directions[elbow] = 0;
  set_direction_commands(model, data, directions);
  const double held = data.joint_angle()[elbow];
  ASSERT_TRUE(run(model, data, steps_for(config, 1.0)));
  EXPECT_NEAR(data.joint_angle()[elbow], held, 0.01);
  EXPECT_FALSE(data.fallen());
}

TEST(BipedMotors, SpeedScaleScalesThePresetSpeedOfEveryJoint) {
  const ArticulatedModel model = load("biped26_adult.model");
  const WorldConfig config = paper3_world_config();
  BipedOptions options;
  options.speed_scale = 0.5;
  BipedData data(model, config, options);
  const auto elbow = static_cast<std::size_t>(model.find_dof("left_elbow"));
  const auto shoulder = static_cast<std::size_t>(model.find_dof("right_shoulder.1"));
  std::vector<int> directions(model.num_dofs(), 0);
  directions[elbow] = 1;
  directions[shoulder] = 1;
  set_direction_commands(model, data, directions);
  ASSERT_TRUE(run(model, data, steps_for(config, 0.5)));
  for (const std::size_t dof : {elbow, shoulder}) {
    const double expected = 0.5 * 0.5 * model.dof_speed[dof];
    EXPECT_NEAR(data.joint_angle()[dof], expected, 0.1 * expected) << model.dof_name[dof];
  }
}

TEST(BipedMotors, DirectionCommandStopsAtTheJointLimit) {
  const ArticulatedModel model = load("biped12.model");
  const WorldConfig config = paper2_world_config();
  BipedData data(model, config);
  const auto shoulder = static_cast<std::size_t>(model.find_dof("left_shoulder"));
  std::vector<int> directions(model.num_dofs(), 0);
  directions[shoulder] = -1;
  set_direction_commands(model, data, directions);
  ASSERT_TRUE(run(model, data, steps_for(config, 1.5)));
  EXPECT_NEAR(data.joint_angle()[shoulder], model.dof_lower_limit[shoulder], 0.05);
}

TEST(BipedMotors, AHoldOnAStopServoesTheStopMarginInsideIt) {
  const ArticulatedModel model = load("biped12.model");
  const WorldConfig config = paper2_world_config();
  BipedOptions options;
  options.servo_stop_margin = 0.035;
  BipedData data(model, config, options);
  const auto shoulder = static_cast<std::size_t>(model.find_dof("left_shoulder"));
  std::vector<int> directions(model.num_dofs(), 0);
  directions[shoulder] = -1;
  set_direction_commands(model, data, directions);
  ASSERT_TRUE(run(model, data, steps_for(config, 1.5)));
  EXPECT_NEAR(data.joint_angle()[shoulder], model.dof_lower_limit[shoulder], 0.02);  // on its stop
  directions[shoulder] = 0;  // hold
  set_direction_commands(model, data, directions);
  ASSERT_TRUE(run(model, data, steps_for(config, 1.0)));
  EXPECT_NEAR(data.joint_angle()[shoulder], model.dof_lower_limit[shoulder] + 0.035, 0.01);
}

TEST(BipedMotors, ServoTargetIsReachedAtThePresetSpeed) {
  const ArticulatedModel model = load("biped12.model");
  const WorldConfig config = paper2_world_config();
  BipedData data(model, config);
  const auto shoulder = static_cast<std::size_t>(model.find_dof("right_shoulder"));
  std::vector<double> targets(model.num_dofs(), 0.0);
  targets[shoulder] = 1.2;
  set_servo_targets(model, data, targets);
  EXPECT_EQ(data.motor_mode(), MotorMode::kServoTarget);
  ASSERT_TRUE(run(model, data, steps_for(config, 0.2)));
  // Still on the way: the speed is capped at the preset speed.
  EXPECT_LT(data.joint_angle()[shoulder], 0.2 * model.dof_speed[shoulder] + 0.02);
  EXPECT_GT(data.joint_angle()[shoulder], 0.5 * 0.2 * model.dof_speed[shoulder]);
  ASSERT_TRUE(run(model, data, steps_for(config, 1.0)));
  EXPECT_NEAR(data.joint_angle()[shoulder], 1.2, 0.01);
  // Out-of-range targets are clamped to the limits, NaN holds.
  targets[shoulder] = 1e9;
  targets[0] = std::nan("");
  set_servo_targets(model, data, targets);
  ASSERT_TRUE(run(model, data, steps_for(config, 1.5)));
  EXPECT_NEAR(data.joint_angle()[shoulder], model.dof_upper_limit[shoulder], 0.02);
  EXPECT_NEAR(data.joint_angle()[0], 0.0, 0.01);
}

// A 1 kg arm (or `arm_kg`), 0.4 m long, on a hinge at the top of a 40 kg block standing on
// the floor: the arm's weight loads the hinge with 1 kg x 9.81 x 0.2 m = 1.96 N m while it is
// horizontal.
ArticulatedModel arm_on_a_block(double lower_stop_degrees, double arm_kg = 1.0) {
  std::string text =
      "name arm\nforward 1 0 0\n"
      "link block\nbox block link block size 0.6 0.6 0.4 mass 40 at 0 0 0.2\n"
      "link arm\nbox arm link arm size 0.4 0.04 0.04 mass " + std::to_string(arm_kg) + " at 0.2 0 0.45\n"
      "hinge shoulder parent block child arm anchor 0 0 0.45 axis 0 1 0 limits " +
      std::to_string(lower_stop_degrees) + " 90 speed 360 torque 10\n"
      "imu block\nhead block at 0 0 0.4\ntorso block\nfoot left block\nfoot right block\n";
  return parse_articulated_model(text, "arm.model");
}

TEST(BipedMotors, APdServoHoldsALoadWithTheDeflectionItsStiffnessGivesInEverySolver) {
  const ArticulatedModel model = arm_on_a_block(-90);
  BipedOptions options;
  options.pd_stiffness = 2.0;  // x 10 N m: 20 N m per rad
  options.pd_damping = 0.05;   // 0.5 N m s per rad
  struct Case {
    const char* name;
    WorldConfig config;
    bool warm_start;
  };
  const std::vector<Case> cases = {{"quick, warm start", biped_world_config(0.005), true},
                                   {"quick, cold start", biped_world_config(0.005), false},
                                   {"dWorldStep", biped_world_config(0.005, StepMethod::kStandard), true}};
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    options.warm_start = c.warm_start;
    BipedData data(model, c.config, options);
    const std::vector<double> targets{0.0};
    set_servo_targets(model, data, targets);
    ASSERT_TRUE(run(model, data, steps_for(c.config, 3.0)));
    // The arm sags until the spring carries its weight: 20 N m/rad x |angle| = 1.96 cos(angle) N m.
    const double sag = std::abs(data.joint_angle()[0]);
    EXPECT_NEAR(sag, 1.962 * std::cos(sag) / 20.0, 0.004);
    EXPECT_NEAR(data.joint_rate()[0], 0.0, 1e-3);
  }
}

TEST(BipedMotors, APdServoIsDampedByItsDampingAndNotBoundByThePresetSpeed) {
  const ArticulatedModel model = arm_on_a_block(-90);
  const WorldConfig config = biped_world_config(0.005);
  // From 0 to `target` (rad); returns how far the arm swings past where it settles, and the
  // fastest it moves.
  auto swing = [&](double stiffness, double damping, double target) {
    BipedOptions options;
    options.pd_stiffness = stiffness;
    options.pd_damping = damping;
    BipedData data(model, config, options);
    const std::vector<double> targets{target};
    set_servo_targets(model, data, targets);
    double peak = 0.0, fastest = 0.0;
    for (int t = 0; t < steps_for(config, 6.0); ++t) {
      EXPECT_EQ(step_biped(model, data), StepStatus::kOk);
      peak = std::max(peak, data.joint_angle()[0]);
      fastest = std::max(fastest, std::abs(data.joint_rate()[0]));
    }
    const double kp = stiffness * model.dof_max_torque[0];
    EXPECT_NEAR(data.joint_angle()[0], target - 1.962 * std::cos(target) / kp, 0.002);
    return std::pair{peak - data.joint_angle()[0], fastest};
  };
  // 50 N m/rad on the arm's 0.054 kg m^2 about the hinge: critical damping is 2 sqrt(50 x
  // 0.054) = 3.3 N m s/rad, 0.33 per unit of the 10 N m max torque. Aimed 0.1 rad up, the arm
  // settles 0.061 rad up (its weight takes 0.039).
  EXPECT_GT(swing(5.0, 0.01, 0.1).first, 0.05);   // damping ratio 0.03: exp(-0.03 pi) = 0.91 of that past
  EXPECT_LT(swing(5.0, 1.0, 0.1).first, 0.001);   // 3: creeps up without passing the target
  // A 1 rad step saturates the motor: with little damping the arm moves faster than the
  // velocity servo's preset speed (360 deg/s) would let it.
  EXPECT_GT(swing(10.0, 0.02, 1.0).second, 2.0 * model.dof_speed[0]);
}

TEST(BipedMotors, AnImplicitPdSpringSettlesWhereTheExplicitOneOutrunsItsDamping) {
  // A 10 g arm (5.3e-4 kg m^2 about the hinge): its inertia barely slows the motor row, so
  // the explicit spring is stable only while step x k_p is below about k_d + I / step.
  const ArticulatedModel model = arm_on_a_block(-90, 0.01);
  const WorldConfig config = biped_world_config(0.005);
  // 400 N m/rad with 0.5 N m s/rad: 0.005 x 400 = 2 against 0.5 + 0.11.
  auto hold = [&](bool implicit) {
    BipedOptions options;
    options.pd_stiffness = 40.0;
    options.pd_damping = 0.05;
    options.pd_implicit_spring = implicit;
    BipedData data(model, config, options);
    const std::vector<double> targets{0.0};
    set_servo_targets(model, data, targets);
    double last_second_rate = 0.0;
    for (int t = 0; t < steps_for(config, 3.0); ++t) {
      if (step_biped(model, data) != StepStatus::kOk) return std::pair{data.joint_angle()[0], 1e9};
      if (t >= steps_for(config, 2.0)) last_second_rate = std::max(last_second_rate, std::abs(data.joint_rate()[0]));
    }
    return std::pair{data.joint_angle()[0], last_second_rate};
  };
  const auto [angle, rate] = hold(true);
  EXPECT_NEAR(std::abs(angle), 0.01962 * std::cos(angle) / 400.0, 1e-5);
  EXPECT_LT(rate, 1e-3);
  EXPECT_GT(hold(false).second, 1.0);  // the explicit spring keeps the arm swinging (or blows up)
}

TEST(BipedMotors, APdServoPressedOnAStopRestsThereWithoutChatter) {
  // The stop at -5 degrees; the target on it; the arm's weight presses it onto the stop.
  const ArticulatedModel model = arm_on_a_block(-5);
  ASSERT_NEAR(model.dof_lower_limit[0], -5.0 * std::numbers::pi / 180.0, 1e-9);
  const WorldConfig config = biped_world_config(0.005);
  BipedOptions options;
  options.pd_stiffness = 5.0;
  BipedData data(model, config, options);
  const std::vector<double> targets{-1.0};  // clamped onto the stop
  set_servo_targets(model, data, targets);
  ASSERT_TRUE(run(model, data, steps_for(config, 1.0)));
  double largest_step = 0.0;
  for (int t = 0; t < steps_for(config, 2.0); ++t) {
    const double before = data.joint_angle()[0];
    ASSERT_EQ(step_biped(model, data), StepStatus::kOk);
    largest_step = std::max(largest_step, std::abs(data.joint_angle()[0] - before));
  }
  EXPECT_NEAR(data.joint_angle()[0], model.dof_lower_limit[0], 0.01);
  EXPECT_LT(largest_step, 0.002);
}

}  // namespace
}  // namespace evo::sim
