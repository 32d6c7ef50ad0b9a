// Footsteps (landings after a long and high enough swing, the swings' forward travel) and
// JointJitter (the joint angles' mean |second difference|) and CoastMeter (the feet's path while
// the joints are still) and ProgressWindow (a position's progress over a sliding window).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "sim/robots/gait_measures.hpp"

namespace evo::sim {
namespace {

constexpr double kDt = 0.005;

// Drives one foot through `seconds` of samples after time t, its first sample at `from` and
// its last at `to` forward, at height `height`, on or off the floor; returns the time after.
double move(Footsteps& steps, Side side, double t, double seconds, bool on_floor, double from, double to,
            double height) {
  const int n = static_cast<int>(seconds / kDt + 0.5);
  for (int i = 1; i <= n; ++i) {
    const double share = n > 1 ? static_cast<double>(i - 1) / (n - 1) : 1.0;
    steps.update(side, on_floor, from + (to - from) * share, height, t + i * kDt);
  }
  return t + n * kDt;
}

TEST(Footsteps, ASwingLongAndHighEnoughCountsItsForwardTravelFromLiftOffToTouchDown) {
  Footsteps steps(0.1, 0.01, {0.015, 0.015});
  double t = move(steps, Side::kLeft, 0.0, 0.5, true, 0.0, 0.0, 0.015);
  t = move(steps, Side::kLeft, t, 0.3, false, 0.0, 0.25, 0.05);  // a 0.25 m swing, 3.5 cm up
  t = move(steps, Side::kLeft, t, 0.2, true, 0.25, 0.25, 0.015);
  EXPECT_EQ(steps.steps(Side::kLeft), 1);
  EXPECT_EQ(steps.steps(Side::kRight), 0);
  EXPECT_NEAR(steps.swing_travel(), 0.25, 1e-12);
  // A swing backwards subtracts.
  t = move(steps, Side::kRight, t, 0.2, false, 0.0, -0.1, 0.04);
  move(steps, Side::kRight, t, 0.1, true, -0.1, -0.1, 0.015);
  EXPECT_EQ(steps.steps(), 2);
  EXPECT_NEAR(steps.swing_travel(), 0.15, 1e-12);
}

TEST(Footsteps, SlidingShortAndLowLiftsTakeNoStepAndTravelNothing) {
  Footsteps steps(0.1, 0.01, {0.015, 0.015});
  double t = move(steps, Side::kLeft, 0.0, 1.0, true, 0.0, 0.5, 0.015);  // slides 0.5 m
  t = move(steps, Side::kLeft, t, 0.05, false, 0.5, 0.6, 0.06);          // too short
  t = move(steps, Side::kLeft, t, 0.1, true, 0.6, 0.6, 0.015);
  t = move(steps, Side::kLeft, t, 0.4, false, 0.6, 0.9, 0.02);  // too low: 5 mm up
  move(steps, Side::kLeft, t, 0.1, true, 0.9, 0.9, 0.015);
  EXPECT_EQ(steps.steps(), 0);
  EXPECT_EQ(steps.swing_travel(), 0.0);
}

TEST(Footsteps, WithoutARiseThresholdEveryLongEnoughSwingIsAStep) {
  Footsteps steps(0.05, 0.0);
  double t = move(steps, Side::kRight, 0.0, 0.06, false, 0.0, 0.0, -0.001);
  t = move(steps, Side::kRight, t, 0.1, true, 0.0, 0.0, 0.0);
  t = move(steps, Side::kRight, t, 0.04, false, 0.0, 0.0, 0.0);  // 40 ms: not a step
  move(steps, Side::kRight, t, 0.1, true, 0.0, 0.0, 0.0);
  EXPECT_EQ(steps.steps(Side::kRight), 1);
}

TEST(JointJitter, IsTheMeanAbsoluteSecondDifferenceOverStepsAndJoints) {
  // Joint 0 moves at a constant rate (no second difference); joint 1 alternates +-a.
  const double a = 0.01;
  JointJitter jitter(std::vector<double>{0.0, 0.0});
  EXPECT_EQ(jitter.mean(), 0.0);
  for (int t = 1; t <= 101; ++t) jitter.update(std::vector<double>{0.002 * t, t % 2 ? a : -a});
  // Joint 1's changes: +a, then -2a, +2a, ...: 100 second differences of 4a (the first 3a).
  EXPECT_NEAR(jitter.mean(), (3 * a + 99 * 4 * a) / (100.0 * 2.0), 1e-12);
}

TEST(JointJitter, OfASmoothWalkingSwingIsSmall) {
  // A 1 Hz swing of amplitude 0.25 rad at 5 ms steps: |second difference| <= A w^2 dt^2.
  JointJitter jitter(std::vector<double>{0.0});
  const double w = 2 * std::numbers::pi;
  for (int t = 1; t <= 400; ++t) jitter.update(std::vector<double>{0.25 * std::sin(w * 0.005 * t)});
  EXPECT_LT(jitter.mean(), 0.25 * w * w * 0.005 * 0.005);
  EXPECT_GT(jitter.mean(), 0.5 * 0.25 * w * w * 0.005 * 0.005);  // the mean of |sin| is 2/pi
}

TEST(CoastMeter, CountsThePathOfTheWindowsInWhichTheJointsHardlyTurned) {
  // Windows of 10 steps; rigid below 1 mrad of joint motion in a window.
  CoastMeter coast(10, 1e-3, std::vector<double>{0.0, 0.0}, Vec3{0.0, 0.0, 0.1});
  double x = 0.0, last = 0.0;
  // Window 1: the feet move 1 mm a step, joints still: a 1 cm coast, reported at its close.
  for (int t = 1; t <= 10; ++t) {
    x += 0.001;
    last = coast.update(std::vector<double>{0.0, 0.0}, Vec3{x, 0.0, 0.1});
    if (t < 10) {
      EXPECT_EQ(last, 0.0);
    }
  }
  EXPECT_NEAR(last, 0.01, 1e-12);
  // Window 2: a joint turns 0.2 mrad a step (2 mrad in the window): walking, not coasting.
  double y = 0.0, a = 0.0;
  for (int t = 1; t <= 10; ++t) {
    x += 0.003;
    y += 0.004;
    a += 2e-4;
    EXPECT_EQ(coast.update(std::vector<double>{a, 0.0}, Vec3{x, y, 0.1}), 0.0);
  }
  // Window 3: the joints still again (0.8 mrad in all, over two DOFs); a 3-4-5 path of 5 cm
  // in the floor plane while the feet rise 10 cm (height is not path).
  for (int t = 1; t <= 10; ++t) {
    x += 0.003;
    y += 0.004;
    const double kick = t == 5 ? 2e-4 : 0.0;
    last = coast.update(std::vector<double>{a + kick, kick}, Vec3{x, y, 0.1 + 0.01 * t});
  }
  EXPECT_NEAR(last, 0.05, 1e-12);
  EXPECT_NEAR(coast.travel(), 0.06, 1e-12);
}

TEST(CoastMeter, AStillRobotCoastsNothing) {
  CoastMeter coast(5, 1e-3, std::vector<double>{0.1}, Vec3{0.3, -0.2, 0.05});
  for (int t = 0; t < 100; ++t) EXPECT_EQ(coast.update(std::vector<double>{0.1}, Vec3{0.3, -0.2, 0.05}), 0.0);
  EXPECT_EQ(coast.travel(), 0.0);
}

TEST(ProgressWindow, IsTheProgressSinceTheStartUntilFullThenOverTheLastWindowSteps) {
  ProgressWindow window(3);
  // Positions 0.1, 0.2, ..., 0.6, then back to 0.3.
  EXPECT_DOUBLE_EQ(window.update(0.1), 0.1);  // since the start (0)
  EXPECT_FALSE(window.full());
  EXPECT_DOUBLE_EQ(window.update(0.2), 0.2);
  EXPECT_DOUBLE_EQ(window.update(0.3), 0.3);
  EXPECT_TRUE(window.full());
  EXPECT_DOUBLE_EQ(window.update(0.4), 0.4 - 0.1);  // three samples ago
  EXPECT_DOUBLE_EQ(window.update(0.6), 0.6 - 0.2);
  EXPECT_DOUBLE_EQ(window.best(), 0.4);
  EXPECT_DOUBLE_EQ(window.update(0.3), 0.3 - 0.3);
  EXPECT_DOUBLE_EQ(window.progress(), 0.0);
  EXPECT_DOUBLE_EQ(window.best(), 0.4);
}

TEST(ProgressWindow, OfAGaitThatOnlyGoesBackIsNegativeAndItsBestIsZero) {
  ProgressWindow window(2);
  for (int t = 1; t <= 5; ++t) window.update(-0.01 * t);
  EXPECT_NEAR(window.progress(), -0.02, 1e-15);
  EXPECT_EQ(window.best(), 0.0);
}

}  // namespace
}  // namespace evo::sim
