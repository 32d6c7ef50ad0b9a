#include "sim/controllers/utility.hpp"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "algorithms/uf/utility_set.hpp"

namespace evo::sim {
namespace {

TEST(Hormones, FearFollowsTheStrongestReadingUpAndDecaysSlowly) {
  const HormoneParameters parameters;
  Hormones hormones;
  update_hormones(parameters, 0.8, false, 0.05, hormones);
  EXPECT_DOUBLE_EQ(hormones.fear, 0.8);
  for (int i = 0; i < 40; ++i) update_hormones(parameters, 0.0, false, 0.05, hormones);
  EXPECT_NEAR(hormones.fear, 0.8 * std::exp(-2.0 / 2.0), 1e-12);  // 2 s later: one tau
  update_hormones(parameters, 0.1, false, 0.05, hormones);
  // A weaker reading does not cut the fear short: it keeps decaying from 0.29.
  EXPECT_NEAR(hormones.fear, 0.8 * std::exp(-2.05 / 2.0), 1e-12);
}

TEST(Hormones, InverseSatiationRisesWithoutChargingAndFallsWhileCharging) {
  const HormoneParameters parameters;
  Hormones hormones;
  for (int i = 0; i < 400; ++i) update_hormones(parameters, 0.0, false, 0.05, hormones);
  EXPECT_NEAR(hormones.inverse_satiation, 1.0 - std::exp(-20.0 / 20.0), 1e-12);
  const double hungry = hormones.inverse_satiation;
  for (int i = 0; i < 40; ++i) update_hormones(parameters, 0.0, true, 0.05, hormones);
  EXPECT_NEAR(hormones.inverse_satiation, hungry * std::exp(-1.0), 1e-12);
}

TEST(Behaviours, NavigationDrivesBothMotorsForward) {
  BehaviourMemory memory;
  const WheeledRobotData robot;
  const MotorSignals signals =
      behaviour_signals(BehaviourParameters{}, Behaviour::kStraightLine, robot, memory);
  EXPECT_EQ(signals.left, 1.0);
  EXPECT_EQ(signals.right, 1.0);
}

TEST(Behaviours, AvoidanceTurnsAwayFromTheNearSideUntilTheFrontIsFree) {
  BehaviourMemory memory;
  WheeledRobotData robot;
  robot.ir_reading = {0.6, 0.4, 0.3, 0.0, 0.0};  // obstacle on the right
  MotorSignals signals =
      behaviour_signals(BehaviourParameters{}, Behaviour::kObstacleAvoidance, robot, memory);
  EXPECT_EQ(signals.left, -0.5);  // counter-clockwise: away to the left
  EXPECT_EQ(signals.right, 0.5);
  robot.ir_reading = {0.0, 0.0, 0.3, 0.5, 0.6};  // now more on the left: keeps its direction
  signals = behaviour_signals(BehaviourParameters{}, Behaviour::kObstacleAvoidance, robot, memory);
  EXPECT_EQ(signals.right, 0.5);
  robot.ir_reading = {0.0, 0.01, 0.0, 0.01, 0.9};  // front sector free: stop
  signals = behaviour_signals(BehaviourParameters{}, Behaviour::kObstacleAvoidance, robot, memory);
  EXPECT_EQ(signals.left, 0.0);
  EXPECT_EQ(signals.right, 0.0);
  // Re-entering B2 with the obstacle on the left turns clockwise.
  behaviour_signals(BehaviourParameters{}, Behaviour::kBatteryCharging, robot, memory);
  robot.ir_reading = {0.0, 0.0, 0.3, 0.5, 0.6};
  signals = behaviour_signals(BehaviourParameters{}, Behaviour::kObstacleAvoidance, robot, memory);
  EXPECT_EQ(signals.left, 0.5);
}

TEST(Behaviours, CornerSeekingSearchesTurnsThenApproaches) {
  BehaviourMemory memory;
  WheeledRobotData robot;
  const BehaviourParameters parameters;
  MotorSignals signals = behaviour_signals(parameters, Behaviour::kCornerSeeking, robot, memory);
  EXPECT_LT(signals.left, 0.0);  // no beacon: rotate
  robot.beacon_intensity = 0.5;
  robot.beacon_bearing = -1.0;  // to the right: turn clockwise
  signals = behaviour_signals(parameters, Behaviour::kCornerSeeking, robot, memory);
  EXPECT_GT(signals.left, 0.0);
  EXPECT_LT(signals.right, 0.0);
  robot.beacon_bearing = 0.05;  // ahead: approach
  signals = behaviour_signals(parameters, Behaviour::kCornerSeeking, robot, memory);
  EXPECT_EQ(signals.left, 0.5);
  EXPECT_EQ(signals.right, 0.5);
  robot.on_station = true;
  signals = behaviour_signals(parameters, Behaviour::kCornerSeeking, robot, memory);
  EXPECT_EQ(signals.left, 0.0);
}

TEST(Arbitration, HighestWinsTiesGoLowNanNeverWins) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double a[3] = {1.0, 3.0, 2.0};
  EXPECT_EQ(arbitrate(a, 3), 1u);
  const double b[3] = {2.0, 2.0, 1.0};
  EXPECT_EQ(arbitrate(b, 3), 0u);
  const double c[3] = {nan, -5.0, nan};
  EXPECT_EQ(arbitrate(c, 3), 1u);
}

TEST(UtilityVariables, CountsMatchThePapers) {
  const auto& apartment = utility_variable_counts(UfTask::kApartment);
  ASSERT_EQ(apartment.size(), 3u);
  std::uint64_t terms = 0;
  for (const auto n : apartment) terms += algorithms::uf::complete_term_count(n, 3);
  EXPECT_EQ(terms, 214u);  // Paper V eq. 8
  const auto& guard = utility_variable_counts(UfTask::kGuard);
  const std::uint64_t expected[4] = {18, 44, 89, 160};  // Paper IV
  for (std::uint32_t p = 1; p <= 4; ++p) {
    std::uint64_t count = 0;
    for (const auto n : guard) count += algorithms::uf::complete_term_count(n, p);
    EXPECT_EQ(count, expected[p - 1]) << "p = " << p;
  }
}

TEST(UtilityVariables, GuardGroupsTheSensors) {
  WheeledRobotData robot;
  robot.ir_reading = {0.1, 0.2, 0.3, 0.4, 0.5};
  robot.energy = 0.7;
  robot.beacon_intensity = 0.25;
  robot.on_station = true;
  double values[8] = {};
  ASSERT_EQ(utility_variables(UfTask::kGuard, 0, robot, Hormones{}, values), 4u);
  EXPECT_EQ(values[0], 0.5);  // left = max(s4, s5)
  EXPECT_EQ(values[1], 0.3);
  EXPECT_EQ(values[2], 0.2);  // right = max(s1, s2)
  EXPECT_EQ(values[3], 0.7);
  ASSERT_EQ(utility_variables(UfTask::kGuard, 4, robot, Hormones{}, values), 1u);
  EXPECT_EQ(values[0], 1.0);
  Hormones hormones{0.3, 0.9};
  ASSERT_EQ(utility_variables(UfTask::kApartment, 1, robot, hormones, values), 7u);
  EXPECT_EQ(values[6], 0.3);
  ASSERT_EQ(utility_variables(UfTask::kApartment, 2, robot, hormones, values), 2u);
  EXPECT_EQ(values[1], 0.9);
}

}  // namespace
}  // namespace evo::sim
