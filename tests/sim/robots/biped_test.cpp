// BipedData (Papers II and III): models, standing, sensors, falls, energy, determinism, options.
#include "sim/robots/biped.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstring>
#include <numbers>
#include <random>
#include <vector>

#include "tests/sim/robots/biped_support.hpp"

namespace evo::sim {
namespace {

// A model file with the world settings it is run with.
struct Robot {
  std::string file;
  WorldConfig config;
};

std::vector<Robot> all_robots() {
  return {{"biped26_adult.model", paper3_world_config()},
          {"biped26_child.model", paper3_world_config()},
          {"biped12.model", paper2_world_config()}};
}

int count_parts(const ArticulatedModel& model, PartShape shape) {
  return static_cast<int>(std::count(model.part_shape.begin(), model.part_shape.end(), shape));
}

int count_joints(const ArticulatedModel& model, JointType type) {
  return static_cast<int>(std::count(model.joint_type.begin(), model.joint_type.end(), type));
}

TEST(BipedWorld, AWalkerFarBeyondAKilometreIsNotABlowUpButARunawayBodyIs) {
  // The 20-minute biped14 walker (0.59 m/s) passes 1 000 m at 28 minutes: the bipeds' world
  // bounds bodies at kBipedPositionBound, not at the world's default 1 000 m.
  const WorldConfig config = biped_world_config(0.005, StepMethod::kStandard);
  EXPECT_GE(config.position_bound, 1.0e5);
  World world(config);
  const dBodyID body = world.add_body();
  dBodySetPosition(body, 1500.0, -40.0, 0.5);
  dBodySetLinearVel(body, 0.6, 0.0, 0.0);
  EXPECT_EQ(step_world(config, world), StepStatus::kOk);
  dBodySetLinearVel(body, 0.0, 0.0, kBipedSpeedBound + 1.0);
  EXPECT_EQ(step_world(config, world), StepStatus::kBlownUp);
}

TEST(BipedModels, Biped26HasThePaperIIIStructure) {
  for (const char* file : {"biped26_adult.model", "biped26_child.model"}) {
    SCOPED_TRACE(file);
    const ArticulatedModel model = load(file);
    // 22 rigid-body parts: 9 capped cylinders and 13 boxes, fused into 19 links.
    EXPECT_EQ(model.num_parts(), 22u);
    EXPECT_EQ(count_parts(model, PartShape::kCapsule), 9);
    EXPECT_EQ(count_parts(model, PartShape::kBox), 13);
    EXPECT_EQ(model.num_links(), 19u);
    // 18 joints: 8 universal and 10 hinge, 26 DOF.
    EXPECT_EQ(model.num_joints(), 18u);
    EXPECT_EQ(count_joints(model, JointType::kUniversal), 8);
    EXPECT_EQ(count_joints(model, JointType::kHinge), 10);
    EXPECT_EQ(model.num_dofs(), 26u);
    const BipedData data(model, paper3_world_config());
    EXPECT_EQ(data.world().num_bodies(), 19u);
    EXPECT_EQ(data.num_geoms(), 22u);
    EXPECT_EQ(data.num_joints(), 18u);
  }
}

TEST(BipedModels, Biped12HasThirteenBodiesAndTwelveHinges) {
  const ArticulatedModel model = load("biped12.model");
  EXPECT_EQ(model.num_links(), 13u);
  EXPECT_EQ(model.num_joints(), 12u);
  EXPECT_EQ(count_joints(model, JointType::kHinge), 12);
  EXPECT_EQ(model.num_dofs(), 12u);
  // Mass concentrated in servos, batteries and computer: the point masses outweigh the
  // shapes.
  double point_masses = 0.0;
  for (const double mass : model.point_mass_mass) point_masses += mass;
  EXPECT_GT(point_masses, 0.5 * model.total_mass());
  EXPECT_NEAR(model.height(), 0.30, 0.01);
  EXPECT_NEAR(model.total_mass(), 1.4, 0.1);
  const BipedData data(model, paper2_world_config());
  EXPECT_EQ(data.world().num_bodies(), 13u);
}

// Chin to crown: the head link's boxes (the neck capsule excluded).
double head_length(const ArticulatedModel& model) {
  double bottom = 1e9;
  double top = -1e9;
  for (std::size_t p = 0; p < model.num_parts(); ++p) {
    if (model.part_link[p] != model.head_link || model.part_shape[p] != PartShape::kBox) continue;
    bottom = std::min(bottom, model.part_bottom(p));
    top = std::max(top, model.part_top(p));
  }
  return top - bottom;
}

TEST(BipedModels, ChildHeadIsAQuarterOfItsHeight) {
  const ArticulatedModel child = load("biped26_child.model");
  const ArticulatedModel adult = load("biped26_adult.model");
  EXPECT_NEAR(head_length(child) / child.height(), 0.25, 0.01);
  EXPECT_NEAR(head_length(adult) / adult.height(), 1.0 / 8.0, 0.01);
  EXPECT_NEAR(adult.height(), 1.75, 0.01);
  EXPECT_NEAR(child.height(), 0.90, 0.01);
  // The head site is the crown.
  EXPECT_NEAR(child.head_position[2], child.height(), 1e-9);
}

TEST(BipedStanding, EachRobotStandsStillForTenSecondsHoldingItsJoints) {
  for (const Robot& robot : all_robots()) {
    SCOPED_TRACE(robot.file);
    const ArticulatedModel model = load(robot.file);
    BipedData data(model, robot.config);
    const double start = data.head_height();
    EXPECT_NEAR(start, model.height(), 1e-9);
    double lowest = start;
    double highest = start;
    for (int i = 0; i < steps_for(robot.config, 10.0); ++i) {
      ASSERT_EQ(step_biped(model, data), StepStatus::kOk);
      lowest = std::min(lowest, data.head_height());
      highest = std::max(highest, data.head_height());
    }
    EXPECT_FALSE(data.fallen());
    EXPECT_GT(lowest, 0.98 * start);
    EXPECT_LT(highest, 1.001 * start);
    EXPECT_TRUE(data.foot_on_floor(Side::kLeft));
    EXPECT_TRUE(data.foot_on_floor(Side::kRight));
    // The feet have not slid (the solver's jitter lets them creep by millimetres).
    EXPECT_NEAR(data.foot_position(Side::kLeft)[0], 0.0, 0.01);
    EXPECT_NEAR(data.foot_position(Side::kRight)[0], 0.0, 0.01);
  }
}

// Mean sensor readings over `steps` steps, and the largest deviation of a single head
// reading from the mean (the iterative solver's step-to-step jitter).
struct MeanReadings {
  Vec3 head_acceleration{};
  Vec3 head_angular_rate{};
  std::array<Vec3, 2> foot_acceleration{};
  double head_spread{0.0};
};

MeanReadings mean_readings(const ArticulatedModel& model, BipedData& data, int steps) {
  MeanReadings mean;
  std::vector<Vec3> head;
  for (int i = 0; i < steps; ++i) {
    EXPECT_EQ(step_biped(model, data), StepStatus::kOk);
    head.push_back(data.head_acceleration());
    for (std::size_t k = 0; k < 3; ++k) {
      mean.head_acceleration[k] += data.head_acceleration()[k] / steps;
      mean.head_angular_rate[k] += data.head_angular_rate()[k] / steps;
      mean.foot_acceleration[0][k] += data.foot_acceleration(Side::kLeft)[k] / steps;
      mean.foot_acceleration[1][k] += data.foot_acceleration(Side::kRight)[k] / steps;
    }
  }
  for (const Vec3& reading : head) {
    for (std::size_t k = 0; k < 3; ++k) {
      mean.head_spread =
          std::max(mean.head_spread, std::abs(reading[k] - mean.head_acceleration[k]));
    }
  }
  return mean;
}

TEST(BipedSensors, StandingStillTheImuReadsGravityUpAndNoRotation) {
  for (const Robot& robot : all_robots()) {
    SCOPED_TRACE(robot.file);
    const ArticulatedModel model = load(robot.file);
    BipedData data(model, robot.config);
    ASSERT_TRUE(run(model, data, steps_for(robot.config, 1.0)));
    const MeanReadings mean = mean_readings(model, data, steps_for(robot.config, 1.0));
    // The held posture sags by a few milliradians: g sin(0.005) = 0.05.
    EXPECT_NEAR(mean.head_acceleration[0], 0.0, 0.1);
    EXPECT_NEAR(mean.head_acceleration[1], 0.0, 0.1);
    EXPECT_NEAR(mean.head_acceleration[2], 9.81, 0.05);
    for (const double rate : mean.head_angular_rate) EXPECT_NEAR(rate, 0.0, 0.01);
    for (const Vec3& foot : mean.foot_acceleration) {
      EXPECT_NEAR(foot[0], 0.0, 0.1);
      EXPECT_NEAR(foot[2], 9.81, 0.1);
    }
    // Single readings jitter under QuickStep, within bounds.
    EXPECT_LT(mean.head_spread, 2.0);
  }
}

TEST(BipedSensors, ImuReadsGravityInTheHeadFrame) {
  // Pitch the head with the neck: gravity's reading turns into the head's x axis.
  const ArticulatedModel model = load("biped26_adult.model");
  const WorldConfig config = paper3_world_config();
  BipedData data(model, config);
  std::vector<int> directions(model.num_dofs(), 0);
  const auto neck_pitch = static_cast<std::size_t>(model.find_dof("neck.1"));
  directions[neck_pitch] = 1;
  set_direction_commands(model, data, directions);
  ASSERT_TRUE(run(model, data, steps_for(config, 0.5)));
  std::fill(directions.begin(), directions.end(), 0);
  set_direction_commands(model, data, directions);
  ASSERT_TRUE(run(model, data, steps_for(config, 1.0)));
  const double angle = data.joint_angle()[neck_pitch];
  EXPECT_NEAR(angle, 0.5 * model.dof_speed[neck_pitch], 0.1);
  const MeanReadings mean = mean_readings(model, data, steps_for(config, 1.0));
  EXPECT_FALSE(data.fallen());
  // (0, 0, g) seen from a frame pitched by the neck angle: |x| = g sin(angle).
  EXPECT_NEAR(std::hypot(mean.head_acceleration[0], mean.head_acceleration[2]), 9.81, 0.1);
  EXPECT_NEAR(std::abs(mean.head_acceleration[0]), 9.81 * std::sin(std::abs(angle)), 0.3);
}

TEST(BipedSensors, WithoutGravityTheAccelerometersReadOnlyTheBodysOwnAcceleration) {
  const ArticulatedModel model = load("biped26_adult.model");
  const WorldConfig config = paper3_world_config();
  BipedOptions options;
  options.accelerometer_gravity = false;
  BipedData data(model, config, options);
  ASSERT_TRUE(run(model, data, steps_for(config, 1.0)));
  const MeanReadings still = mean_readings(model, data, steps_for(config, 1.0));
  for (const double a : still.head_acceleration) EXPECT_NEAR(a, 0.0, 0.1);
  for (const Vec3& foot : still.foot_acceleration) {
    for (const double a : foot) EXPECT_NEAR(a, 0.0, 0.1);
  }
  // Pushed over, the head's kinematic acceleration is no longer 0.
  std::vector<int> directions(model.num_dofs(), 1);
  set_direction_commands(model, data, directions);
  double largest = 0.0;
  for (int i = 0; i < steps_for(config, 0.5) && !data.fallen(); ++i) {
    ASSERT_EQ(step_biped(model, data), StepStatus::kOk);
    largest = std::max(largest, std::hypot(data.head_acceleration()[0], data.head_acceleration()[1],
                                           data.head_acceleration()[2]));
  }
  EXPECT_GT(largest, 1.0);
}

TEST(BipedFall, HorizontalPushOnTheTorsoIsDetectedAsAFall) {
  for (const Robot& robot : all_robots()) {
    SCOPED_TRACE(robot.file);
    const ArticulatedModel model = load(robot.file);
    BipedData data(model, robot.config);
    ASSERT_TRUE(run(model, data, steps_for(robot.config, 0.5)));
    EXPECT_FALSE(data.fallen());
    // A 2 m/s shove of the whole robot's momentum, forwards.
    const double impulse = 2.0 * model.total_mass();
    push_link(model, data, model.torso_link,
              {impulse * model.forward[0], impulse * model.forward[1], 0.0});
    int steps = 0;
    while (!data.fallen() && steps < steps_for(robot.config, 5.0)) {
      ASSERT_EQ(step_biped(model, data), StepStatus::kOk);
      ++steps;
    }
    EXPECT_TRUE(data.fallen());
    EXPECT_LT(steps * robot.config.time_step, 3.0);
  }
}

TEST(BipedFall, StandingStillIsNotAFallButLyingIs) {
  const ArticulatedModel model = load("biped26_child.model");
  BipedData data(model, paper3_world_config());
  ASSERT_TRUE(run(model, data, steps_for(paper3_world_config(), 1.0)));
  EXPECT_FALSE(data.fallen());
  push_link(model, data, model.torso_link, {-30.0, 0.0, 0.0});  // backwards
  ASSERT_TRUE(run(model, data, steps_for(paper3_world_config(), 4.0)));
  EXPECT_TRUE(data.fallen());
  EXPECT_LT(data.head_height(), 0.6 * data.start_head_height());
}

TEST(BipedEnergy, HoldingStillCostsNothingAndMovingCostsWork) {
  const ArticulatedModel model = load("biped26_adult.model");
  const WorldConfig config = paper3_world_config();
  BipedData data(model, config);
  ASSERT_TRUE(run(model, data, steps_for(config, 10.0)));
  const double holding = data.total_energy();
  EXPECT_LT(holding, 1.0);  // J in 10 s: the holds' tiny corrections only
  // Swinging an arm against gravity: about m g l dphi = 3.5 * 9.81 * 0.3 * 0.5 ~ 5 J.
  const auto shoulder = static_cast<std::size_t>(model.find_dof("left_shoulder.1"));
  std::vector<int> directions(model.num_dofs(), 0);
  directions[shoulder] = 1;
  set_direction_commands(model, data, directions);
  int working_steps = 0;
  for (int i = 0; i < steps_for(config, 0.5); ++i) {
    ASSERT_EQ(step_biped(model, data), StepStatus::kOk);
    if (data.step_energy() > 0.0) ++working_steps;
  }
  // The angle is counted in steps of energy_angle_resolution: every few steps.
  EXPECT_GT(working_steps, 5);
  const double moving = data.total_energy() - holding;
  EXPECT_GT(moving, 1.0);
  EXPECT_LT(moving, 50.0);
  EXPECT_GT(moving, 20.0 * holding);
}

TEST(BipedDeterminism, SameCommandsGiveBitIdenticalTrajectories) {
  for (const Robot& robot : all_robots()) {
    SCOPED_TRACE(robot.file);
    const ArticulatedModel model = load(robot.file);
    // Two fresh robots and, third, the first one reset after its run.
    auto trajectory = [&](BipedData& data) {
      std::mt19937 random(7);
      std::uniform_int_distribution<int> direction(-1, 1);
      std::vector<int> directions(model.num_dofs(), 0);
      std::vector<double> positions;
      for (int i = 0; i < steps_for(robot.config, 3.0); ++i) {
        if (i % 10 == 0) {
          for (int& d : directions) d = direction(random);
          set_direction_commands(model, data, directions);
        }
        if (step_biped(model, data) != StepStatus::kOk) break;
        for (std::size_t l = 0; l < model.num_links(); ++l) {
          const dReal* p = dBodyGetPosition(data.body(static_cast<int>(l)));
          positions.insert(positions.end(), p, p + 3);
        }
        positions.push_back(data.total_energy());
        positions.push_back(data.head_acceleration()[0]);
      }
      return positions;
    };
    BipedData first(model, robot.config, {}, 5);
    const std::vector<double> a = trajectory(first);
    BipedData second(model, robot.config, {}, 5);
    const std::vector<double> b = trajectory(second);
    reset_biped(model, first, 5);
    const std::vector<double> c = trajectory(first);
    ASSERT_EQ(a.size(), b.size());
    ASSERT_EQ(a.size(), c.size());
    EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(double)), 0);
    EXPECT_EQ(std::memcmp(a.data(), c.data(), a.size() * sizeof(double)), 0);
  }
}

// Every reading is a finite number.
bool sensors_finite(const BipedData& data) {
  bool finite = std::isfinite(data.head_height()) && std::isfinite(data.total_energy());
  for (const double angle : data.joint_angle()) finite = finite && std::isfinite(angle);
  for (int k = 0; k < 3; ++k) {
    const auto i = static_cast<std::size_t>(k);
    finite = finite && std::isfinite(data.head_acceleration()[i]) &&
             std::isfinite(data.head_angular_rate()[i]) &&
             std::isfinite(data.foot_acceleration(Side::kLeft)[i]) &&
             std::isfinite(data.foot_position(Side::kRight)[i]);
  }
  return finite;
}

TEST(BipedRobustness, RandomMotorCommandsFor36SecondsNeverGiveNaN) {
  for (const Robot& robot : all_robots()) {
    SCOPED_TRACE(robot.file);
    const ArticulatedModel model = load(robot.file);
    for (const std::uint64_t seed : {1u, 2u}) {
      BipedData data(model, robot.config, {}, seed);
      std::mt19937 random(static_cast<unsigned>(seed));
      std::uniform_int_distribution<int> direction(-1, 1);
      std::vector<int> directions(model.num_dofs(), 0);
      const int steps = steps_for(robot.config, 36.0);
      int done = 0;
      for (; done < steps; ++done) {
        // A new random command every 3 steps (Paper III's eta), ignoring falls.
        if (done % 3 == 0) {
          for (int& d : directions) d = direction(random);
          set_direction_commands(model, data, directions);
        }
        if (step_biped(model, data) == StepStatus::kBlownUp) break;
        ASSERT_TRUE(sensors_finite(data)) << "step " << done;
      }
      // A blow-up would be flagged, not crash; these models do not blow up.
      EXPECT_EQ(data.blown_up(), done < steps);
      EXPECT_FALSE(data.blown_up());
    }
  }
}

TEST(BipedRobustness, BlownUpPhysicsIsFlaggedAndStepsStop) {
  const ArticulatedModel model = load("biped12.model");
  BipedData data(model, paper2_world_config());
  push_link(model, data, model.torso_link, {1e300, 0.0, 0.0});
  StepStatus status = StepStatus::kOk;
  for (int i = 0; i < 10 && status == StepStatus::kOk; ++i) status = step_biped(model, data);
  EXPECT_EQ(status, StepStatus::kBlownUp);
  EXPECT_TRUE(data.blown_up());
  const double time = data.time();
  EXPECT_EQ(step_biped(model, data), StepStatus::kBlownUp);
  EXPECT_EQ(data.time(), time);
  // A reset makes it usable again.
  reset_biped(model, data);
  EXPECT_FALSE(data.blown_up());
  EXPECT_EQ(step_biped(model, data), StepStatus::kOk);
}

TEST(BipedOptions, ObstacleStandsInFrontOfTheFeetAtAFractionOfTheFootHeight) {
  const ArticulatedModel model = load("biped26_adult.model");
  BipedOptions options;
  options.obstacle_height_fraction = 0.5;
  const BipedData plain(model, paper3_world_config());
  const BipedData data(model, paper3_world_config(), options);
  EXPECT_EQ(dSpaceGetNumGeoms(plain.world().static_space()), 1);  // the floor
  ASSERT_EQ(dSpaceGetNumGeoms(data.world().static_space()), 2);
  dGeomID box = dSpaceGetGeom(data.world().static_space(), 0);
  if (dGeomGetClass(box) != dBoxClass) box = dSpaceGetGeom(data.world().static_space(), 1);
  ASSERT_EQ(dGeomGetClass(box), dBoxClass);
  dVector3 size;
  dGeomBoxGetLengths(box, size);
  EXPECT_NEAR(size[2], 0.5 * 0.06, 1e-9);  // the adult's sole is 6 cm high
  const dReal* center = dGeomGetPosition(box);
  // Toes end at 0.165 m; then 0.05 m gap and half the 0.10 m depth.
  EXPECT_NEAR(center[0], 0.165 + 0.05 + 0.05, 1e-9);
  EXPECT_NEAR(center[2], 0.5 * size[2], 1e-9);
}

TEST(BipedOptions, LiftSpringHoldsUpASinkingTorso) {
  const ArticulatedModel model = load("biped26_child.model");
  const WorldConfig config = paper3_world_config();
  // Bend both knees: the torso sinks; a spring of C = m g / 5 cm carries the robot's weight
  // after 5 cm, so the torso sinks less (the motors' torque limits are the same).
  auto torso_drop = [&](double spring) {
    BipedOptions options;
    options.lift_spring_constant = spring;
    BipedData data(model, config, options);
    const double start = dBodyGetPosition(data.body(model.torso_link))[2];
    std::vector<int> directions(model.num_dofs(), 0);
    for (const char* knee : {"left_knee", "right_knee"}) {
      directions[static_cast<std::size_t>(model.find_dof(knee))] = 1;
    }
    set_direction_commands(model, data, directions);
    run(model, data, steps_for(config, 1.5));
    return start - dBodyGetPosition(data.body(model.torso_link))[2];
  };
  const double free = torso_drop(0.0);
  const double lifted = torso_drop(model.total_mass() * 9.81 / 0.05);
  EXPECT_GT(free, 0.05);
  EXPECT_LT(lifted, free);
}

TEST(BipedProjection, ForwardCoordinateProjectsOnTheForwardAxis) {
  const ArticulatedModel model = load("biped12.model");
  EXPECT_DOUBLE_EQ(forward_coordinate(model, {0.3, 0.7, 0.1}), 0.3);
  const BipedData data(model, paper2_world_config());
  EXPECT_NEAR(forward_coordinate(model, data.foot_position(Side::kLeft)), 0.0, 1e-12);
}

TEST(BipedProjection, HeadingTurnIsTheShortWayRoundPositiveToTheLeft) {
  constexpr double kPi = std::numbers::pi;
  EXPECT_NEAR(heading_turn(0.1, 0.4), 0.3, 1e-12);
  EXPECT_NEAR(heading_turn(0.4, 0.1), -0.3, 1e-12);
  // Across the +-pi seam: from facing 170 degrees left to 170 right is a 20 degree left turn.
  EXPECT_NEAR(heading_turn(170.0 / 180.0 * kPi, -170.0 / 180.0 * kPi), 20.0 / 180.0 * kPi, 1e-12);
  EXPECT_NEAR(heading_turn(-170.0 / 180.0 * kPi, 170.0 / 180.0 * kPi), -20.0 / 180.0 * kPi, 1e-12);
}

}  // namespace
}  // namespace evo::sim
