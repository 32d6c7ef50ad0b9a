// Footsteps: landings after a long and high enough swing, and the swings' forward travel.
#include <gtest/gtest.h>

#include "sim/robots/footsteps.hpp"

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

}  // namespace
}  // namespace evo::sim
