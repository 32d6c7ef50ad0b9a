#include "sim/robots/wheeled.hpp"

#include <cmath>
#include <numbers>
#include <string>

#include <gtest/gtest.h>

namespace evo::sim {
namespace {

constexpr double kDegree = std::numbers::pi / 180.0;

WorldConfig planar_world(double time_step) {
  WorldConfig config;
  config.time_step = time_step;
  config.gravity = 0.0;
  return config;
}

// One robot in an arena given as text, stepped by hand.
struct Rig {
  Rig(const std::string& text, double time_step = 0.02, double energy = 1.0)
      : config(planar_world(time_step)),
        arena(parse_arena(text, "test.arena")),
        model(paper_wheeled_robot()),
        world(config),
        scene(build_arena_scene(arena, world)),
        robot(make_wheeled_robot(model, scene, world, arena.start, energy)) {}

  // Drives for one step; returns true if the robot touches an obstacle afterwards.
  bool step(double left, double right, bool charging = false) {
    drive(model, left, right, robot);
    EXPECT_EQ(step_world(config, world), StepStatus::kOk);
    update_after_step(model, config.time_step, charging, robot);
    return touches_obstacle(model, scene, robot);
  }

  WorldConfig config;
  ArenaModel arena;
  WheeledRobotModel model;
  World world;
  ArenaScene scene;
  WheeledRobotData robot;
};

// The file comment's model, written out again independently: c1/d^2 + c2 with reading 1
// at 0.1 m and 0 at 0.5 m, weighted by cos(pi delta / (2 * 0.5)).
double hand_ray(double d, double delta) {
  if (d >= 0.5) return 0.0;
  const double c1 = 1.0 / (100.0 - 4.0);
  const double intensity = std::min(1.0, std::max(0.0, c1 / (d * d) - c1 * 4.0));
  return std::cos(std::numbers::pi * delta) * intensity;
}

// Reading of a sensor whose axis is `axis` off the normal of a flat wall at perpendicular
// distance `gap` from the sensor's origin (five rays over 0.5 rad).
double hand_sensor(double gap, double axis) {
  double sum = 0.0;
  double weights = 0.0;
  for (int j = 0; j < 5; ++j) {
    const double delta = 0.5 * (j / 4.0 - 0.5);
    const double angle = axis + delta;
    const double d = std::cos(angle) > 0.0 ? gap / std::cos(angle) : 1e9;
    sum += hand_ray(d, delta);
    weights += std::cos(std::numbers::pi * delta);
  }
  return sum / weights;
}

TEST(WheeledRobot, PaperConstants) {
  const WheeledRobotModel model = paper_wheeled_robot();
  EXPECT_DOUBLE_EQ(model.ir_sensor_angle[0], -60.0 * kDegree);
  EXPECT_DOUBLE_EQ(model.ir_sensor_angle[4], 60.0 * kDegree);
  EXPECT_DOUBLE_EQ(model.ir_opening_angle, 0.5);
  EXPECT_DOUBLE_EQ(model.ir_range, 0.5);
  EXPECT_NEAR(steady_speed(model, 1.0), 0.35, 1e-12);
  EXPECT_NEAR(model.battery_drain_at_rest + model.battery_drain_per_metre * 0.35, 1.0 / 25.0,
              1e-12);
  EXPECT_DOUBLE_EQ(model.battery_charge_rate, 0.1);
}

TEST(WheeledRobot, IrReadingsMatchHandGeometry) {
  // A wall whose near face is the line x = 0.45; the robot (radius 0.15) at the origin
  // facing +x: the front sensor's origin is 0.30 m from the face.
  Rig rig("wall 0.46 -3 0.46 3 0.02 0.5\nstart 0 0 0\n");
  sense(rig.model, rig.scene, {}, rig.robot);
  const auto& s = rig.robot.ir_reading;
  EXPECT_NEAR(s[2], hand_sensor(0.30, 0.0), 1e-9);
  EXPECT_GT(s[2], 0.05);
  // +-30 degree sensors: origins at x = 0.15 cos 30, axis 30 degrees off the normal.
  const double side_gap = 0.45 - 0.15 * std::cos(30 * kDegree);
  EXPECT_NEAR(s[1], hand_sensor(side_gap, 30 * kDegree), 1e-9);
  EXPECT_NEAR(s[3], s[1], 1e-12);
  // +-60 degree sensors: the nearest ray (35.7 degrees off) needs 0.47 m; nearly nothing.
  const double far_gap = 0.45 - 0.15 * std::cos(60 * kDegree);
  EXPECT_NEAR(s[0], hand_sensor(far_gap, 60 * kDegree), 1e-9);
  EXPECT_NEAR(s[4], s[0], 1e-12);
  EXPECT_LT(s[0], s[1]);
  EXPECT_LT(s[1], s[2]);
}

TEST(WheeledRobot, ASensorFacingAWallAtAnAngleReadsAsHeadOn) {
  // The robot turned 30 degrees left: its -30 degree sensor now faces the wall head-on.
  Rig rig("wall 0.46 -3 0.46 3 0.02 0.5\nstart 0 0 30\n");
  sense(rig.model, rig.scene, {}, rig.robot);
  EXPECT_NEAR(rig.robot.ir_reading[1], hand_sensor(0.30, 0.0), 1e-9);
  const double side_gap = 0.45 - 0.15 * std::cos(30 * kDegree);
  EXPECT_NEAR(rig.robot.ir_reading[2], hand_sensor(side_gap, 30 * kDegree), 1e-9);
}

TEST(WheeledRobot, ReadsOneAtSaturationAndZeroOutOfRange) {
  // Face at 0.23: gap 0.08, so even the outer rays (0.25 rad off) hit within 0.1 m.
  Rig near("wall 0.24 -3 0.24 3 0.02 0.5\nstart 0 0 0\n");
  sense(near.model, near.scene, {}, near.robot);
  EXPECT_NEAR(near.robot.ir_reading[2], 1.0, 1e-9);
  Rig far("wall 0.81 -3 0.81 3 0.02 0.5\nstart 0 0 0\n");  // gap 0.65 > range
  sense(far.model, far.scene, {}, far.robot);
  for (const double reading : far.robot.ir_reading) EXPECT_EQ(reading, 0.0);
}

TEST(WheeledRobot, SeesAPillar) {
  Rig rig("pillar 0.6 0 0.1 0.5\nstart 0 0 0\n");  // near surface at 0.5: gap 0.35
  sense(rig.model, rig.scene, {}, rig.robot);
  // The central ray hits the surface at 0.35 m exactly.
  EXPECT_GT(rig.robot.ir_reading[2], 0.0);
  EXPECT_EQ(rig.robot.ir_reading[0], 0.0);
}

TEST(WheeledRobot, BatteryLastsAbout25SecondsOfDriving) {
  Rig rig("start 0 0 0\n");
  double t = 0.0;
  while (rig.robot.energy > 0.0 && t < 40.0) {
    rig.step(1.0, 1.0);
    t += rig.config.time_step;
  }
  // The speed-up transient (time constant 0.25 s) costs a little less than top speed.
  EXPECT_NEAR(t, 25.0, 0.3);
  EXPECT_NEAR(rig.robot.distance, 0.35 * (t - 0.25), 0.05);
}

TEST(WheeledRobot, ChargesFromEmptyToFullInTenSeconds) {
  Rig rig("start 0 0 0\n", 0.02, 0.0);
  int steps = 0;
  while (rig.robot.energy < 1.0 - 1e-9) {
    rig.step(0.0, 0.0, true);
    ++steps;
  }
  EXPECT_NEAR(steps * 0.02, 10.0, 0.021);
  EXPECT_EQ(rig.robot.energy, 1.0);
}

TEST(WheeledRobot, StandingStillDrainsOnlyTheRestRate) {
  Rig rig("start 0 0 0\n", 0.02, 0.5);
  for (int i = 0; i < 500; ++i) rig.step(0.0, 0.0);
  EXPECT_NEAR(rig.robot.energy, 0.5 - 0.01 * 10.0, 1e-9);
}

TEST(WheeledRobot, DrivingStraightHitsTheBoxWallAtTheExpectedTime) {
  // Inner faces at x = +-2; the sphere (radius 0.15) touches after 1.85 m.
  Rig rig("wall 2.05 -3 2.05 3 0.1 0.5\nwall -2.05 -3 -2.05 3 0.1 0.5\n"
          "wall -2.1 2.05 2.1 2.05 0.1 0.5\nwall -2.1 -2.05 2.1 -2.05 0.1 0.5\n"
          "start 0 0 0\n");
  double t = 0.0;
  bool hit = false;
  while (!hit && t < 20.0) {
    hit = rig.step(1.0, 1.0);
    t += rig.config.time_step;
  }
  ASSERT_TRUE(hit);
  // x(t) = v (t - tau (1 - exp(-t / tau))), v = 0.35 m/s, tau = m / c = 3 / 12 s.
  const double v = 0.35;
  const double tau = 0.25;
  double expected = 1.85 / v;
  for (int i = 0; i < 20; ++i) {
    const double x = v * (expected - tau * (1.0 - std::exp(-expected / tau)));
    expected -= (x - 1.85) / (v * (1.0 - std::exp(-expected / tau)));
  }
  EXPECT_NEAR(t, expected, 0.05);
  EXPECT_NEAR(robot_pose(rig.robot).y, 0.0, 1e-9);
  EXPECT_NEAR(robot_pose(rig.robot).heading, 0.0, 1e-12);
}

TEST(WheeledRobot, OppositeSignalsTurnOnTheSpot) {
  Rig rig("start 1 1 0\n");
  for (int i = 0; i < 100; ++i) rig.step(-1.0, 1.0);
  const Pose2 pose = robot_pose(rig.robot);
  EXPECT_NEAR(pose.x, 1.0, 1e-9);
  EXPECT_NEAR(pose.y, 1.0, 1e-9);
  EXPECT_GT(rig.robot.angular_speed, 1.0);  // counter-clockwise
  EXPECT_NEAR(rig.robot.distance, 0.0, 1e-9);
}

TEST(WheeledRobot, BeaconNeedsALineOfSight) {
  Rig open("charger 2 0 0.3\nstart 0 0 90\n");
  sense(open.model, open.scene, open.arena.stations, open.robot);
  EXPECT_NEAR(open.robot.beacon_intensity, 1.0 - 2.0 / 4.0, 1e-12);
  EXPECT_NEAR(open.robot.beacon_bearing, -std::numbers::pi / 2, 1e-12);
  EXPECT_FALSE(open.robot.on_station);
  Rig blocked("charger 2 0 0.3\npillar 1 0 0.2 0.5\nstart 0 0 90\n");
  sense(blocked.model, blocked.scene, blocked.arena.stations, blocked.robot);
  EXPECT_EQ(blocked.robot.beacon_intensity, 0.0);
  Rig on("charger 0.1 0 0.3\nstart 0 0 0\n");
  sense(on.model, on.scene, on.arena.stations, on.robot);
  EXPECT_TRUE(on.robot.on_station);
}

}  // namespace
}  // namespace evo::sim
