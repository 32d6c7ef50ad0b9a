// lgp.biped12 (Paper II): the open-loop controller's states, targets and pinned best.
#include <gtest/gtest.h>

#include <numbers>

#include "sim/problems/detail/lgp_biped.hpp"
#include "tests/sim/problems/genome_files.hpp"
#include "tests/sim/problems/lgp_biped_support.hpp"

namespace evo::sim {
namespace {

TEST(LgpBiped12, StandingStillScoresNearZeroAndFitnessFollowsEquationOne) {
  const auto problem = make("lgp.biped12", "servo_units: false");
  EXPECT_EQ(problem->schema().lgp().io_registers(), 12u);
  EXPECT_EQ(problem->schema().lgp().calculation_registers(), 12u);
  // Radian states: r12 = r0 * r0: joint 0's target stays 0 (the start pose), the others
  // keep theirs.
  Code hold;
  hold.op(0, 0, kMul, 12);
  const Evaluation e = problem->evaluate(hold.genome, 1);
  EXPECT_EQ(measure(e, "fell"), 0.0);
  EXPECT_NEAR(measure(e, "time"), 20.0, 1e-9);
  EXPECT_NEAR(e.fitness, 0.0, 0.05);
  const double w = 10.0;
  EXPECT_NEAR(e.fitness,
              w * (1.0 - measure(e, "head_height_start") / measure(e, "head_height")) +
                  2.0 * measure(e, "distance"),
              1e-9);
}

TEST(LgpBiped12, ATargetStateBeyondTheLimitsIsClampedAndTheRobotFallsOrEndsFinite) {
  const auto problem = make("lgp.biped12");
  // Every target = 0.1 / 0.0 protected = 1e8 rad: clamped to the upper limits.
  Code wild;
  for (std::uint32_t j = 0; j < 12; ++j) wild.op(0, 0, kDiv, 12 + j);
  const Evaluation e = problem->evaluate(wild.genome, 1);
  EXPECT_EQ(measure(e, "blown_up"), 0.0);
  EXPECT_TRUE(std::isfinite(e.fitness));
}

// Paper II's integer state registers: servo set values, 128 = the start pose.
TEST(LgpBiped12, ServoUnitStatesAreRoundedIntegersClampedToTheJointLimits) {
  const auto problem = make("lgp.biped12");
  const auto& settings = dynamic_cast<const detail::LgpBipedProblem&>(*problem).settings();
  ASSERT_TRUE(settings.servo_units);
  EXPECT_EQ(settings.servo_zero, 128.0);
  const double unit = std::numbers::pi / 255.0;
  EXPECT_NEAR(settings.servo_rad_per_unit, unit, 1e-15);
  // DOF 0, left ankle roll, limits +-30 degrees = +-42.5 units: set values 86 .. 170.
  auto next = detail::next_open_loop_state(settings, 0, 150.4, 128.0, 0.0);
  EXPECT_EQ(next.state, 150.0);
  EXPECT_NEAR(next.target, 22.0 * unit, 1e-12);
  next = detail::next_open_loop_state(settings, 0, 128.0 + 128.0, 128.0, 0.0);
  EXPECT_EQ(next.state, 170.0);
  EXPECT_NEAR(next.target, 42.0 * unit, 1e-12);
  next = detail::next_open_loop_state(settings, 0, 1e8, 128.0, 0.0);
  EXPECT_EQ(next.state, 170.0);
  next = detail::next_open_loop_state(settings, 0, -3.0, 128.0, 0.0);
  EXPECT_EQ(next.state, 86.0);
  EXPECT_NEAR(next.target, -42.0 * unit, 1e-12);
  // DOF 10, left shoulder, limits -90 .. 150 degrees: the servo's range [0, 255] binds.
  EXPECT_EQ(detail::next_open_loop_state(settings, 10, 1e8, 128.0, 0.0).state, 255.0);
  EXPECT_EQ(detail::next_open_loop_state(settings, 10, -1e8, 128.0, 0.0).state, 1.0);
  // A non-finite output keeps the state and the target.
  next = detail::next_open_loop_state(settings, 0, std::nan(""), 140.0, 0.2);
  EXPECT_EQ(next.state, 140.0);
  EXPECT_EQ(next.target, 0.2);
}

TEST(LgpBiped12, SignedSetValuesPutTheStraightPoseAtZero) {
  const auto problem = make("lgp.biped12", "servo_zero: 0");
  const auto& settings = dynamic_cast<const detail::LgpBipedProblem&>(*problem).settings();
  EXPECT_EQ(settings.servo_zero, 0.0);
  const double unit = std::numbers::pi / 255.0;
  // The left ankle roll's +-42.5 units: -42 .. 42; x - x = 0 is angle 0.
  EXPECT_EQ(detail::next_open_loop_state(settings, 0, 0.0, 0.0, 0.0).target, 0.0);
  EXPECT_EQ(detail::next_open_loop_state(settings, 0, 22.4, 0.0, 0.0).state, 22.0);
  EXPECT_NEAR(detail::next_open_loop_state(settings, 0, 22.4, 0.0, 0.0).target, 22.0 * unit, 1e-12);
  EXPECT_EQ(detail::next_open_loop_state(settings, 0, -1e8, 0.0, 0.0).state, -42.0);
  // The left shoulder's -90 .. 150 degrees within the servo's [-128, 127].
  EXPECT_EQ(detail::next_open_loop_state(settings, 10, 1e8, 0.0, 0.0).state, 127.0);
  EXPECT_EQ(detail::next_open_loop_state(settings, 10, -1e8, 0.0, 0.0).state, -127.0);
  // The straight start state is all 0, which r0 - r0 keeps: the robot stands still.
  Code hold;
  hold.op(0, 0, kSub, 12);
  EXPECT_NEAR(problem->evaluate(hold.genome, 1).fitness, 0.0, 1e-3);
}

TEST(LgpBiped12, RadianStatesAreClampedToTheLimitsNotRounded) {
  const auto problem = make("lgp.biped12", "servo_units: false");
  const auto& settings = dynamic_cast<const detail::LgpBipedProblem&>(*problem).settings();
  ASSERT_FALSE(settings.servo_units);
  auto next = detail::next_open_loop_state(settings, 0, 0.1234, 0.0, 0.0);
  EXPECT_EQ(next.state, 0.1234);
  EXPECT_EQ(next.target, 0.1234);
  EXPECT_NEAR(detail::next_open_loop_state(settings, 0, 1e8, 0.0, 0.0).state, 30.0 * std::numbers::pi / 180.0, 1e-9);
}

TEST(LgpBiped12, InServoUnitsTheStartStateIsTheCentreSoAHoldingProgramStandsStill) {
  const auto problem = make("lgp.biped12");
  // r12 = r0 + r0 = 256, r12 = r12 - r0 = 128: every state stays at the start pose.
  Code hold;
  hold.op(0, 0, kAdd, 12).op(12, 0, kSub, 12);
  const Evaluation e = problem->evaluate(hold.genome, 1);
  EXPECT_EQ(measure(e, "fell"), 0.0);
  EXPECT_NEAR(measure(e, "time"), 20.0, 1e-9);
  EXPECT_NEAR(e.fitness, 0.0, 0.05);
  // Every move is reached at once: one program run per step.
  EXPECT_NEAR(measure(e, "program_runs"), 2500.0, 1.0);
  // r12 = r0 - r0 = 0: the left ankle roll's target leaves the start pose (to -42 units),
  // so the robot no longer stands still, unlike the same program on radian states.
  Code drop;
  drop.op(0, 0, kSub, 12);
  const Evaluation moved = problem->evaluate(drop.genome, 1);
  const Evaluation held = make("lgp.biped12", "servo_units: false")->evaluate(drop.genome, 1);
  EXPECT_NEAR(held.fitness, 0.0, 0.05);
  EXPECT_GT(std::abs(moved.fitness - held.fitness) + measure(moved, "fell"), 0.01);
}

TEST(LgpBiped12, TheWOnePointFiveBestCreepsForwardInATwoStateCycleWithoutAFall) {
  // examples/lgp-bipeds/genomes/biped12_w15_creep.textproto, from examples/lgp-bipeds/biped12_w15.textproto:
  // 7 effective instructions of 41.
  const auto problem = make("lgp.biped12", "w: 1.5");
  const Evaluation e = problem->evaluate(genome_file("lgp-bipeds/genomes/biped12_w15_creep.textproto"), 1);
  EXPECT_NEAR(e.fitness, 0.98533287574244377, 1e-9);
  EXPECT_EQ(measure(e, "fell"), 0.0);
  EXPECT_NEAR(measure(e, "time"), 20.0, 1e-6);
  EXPECT_EQ(measure(e, "state_period"), 2.0);
  EXPECT_EQ(measure(e, "effective_length"), 7.0);
  EXPECT_GT(measure(e, "distance"), 0.54);
  EXPECT_NEAR(e.fitness,
              1.5 * (1.0 - measure(e, "head_height_start") / measure(e, "head_height")) + 2.0 * measure(e, "distance"),
              1e-9);
  // Paper II's W = 10 ranks it lower for the 7 % it crouches: 0.36.
  const Evaluation w10 = make("lgp.biped12")->evaluate(genome_file("lgp-bipeds/genomes/biped12_w15_creep.textproto"), 1);
  EXPECT_NEAR(w10.fitness,
              10.0 * (1.0 - measure(e, "head_height_start") / measure(e, "head_height")) + 2.0 * measure(e, "distance"),
              1e-9);
}

TEST(LgpBiped12, StatePeriodIsOneForAHeldPoseAndTwoForAnAlternatingKnee) {
  const auto problem = make("lgp.biped12");
  Code hold;
  hold.op(0, 0, kAdd, 12).op(12, 0, kSub, 12);
  EXPECT_EQ(measure(problem->evaluate(hold.genome, 1), "state_period"), 1.0);
  // r22 = r10 + r10: the left shoulder goes to 255 and stays; r14 = r10 - r2: the left knee
  // becomes the shoulder's state minus its own: 128, then 0 (clamped to 121, -5 degrees),
  // 255 - 121 = 134, 121, 134, ...: a cycle of two states.
  Code swing;
  swing.op(10, 10, kAdd, 22).op(10, 2, kSub, 14);
  const Evaluation e = problem->evaluate(swing.genome, 1);
  EXPECT_EQ(measure(e, "fell"), 0.0);
  EXPECT_EQ(measure(e, "state_period"), 2.0);
  EXPECT_GT(measure(e, "program_runs"), 10.0);
  // The closed-loop controller has no state sequence.
  Code closed;
  closed.op(kIo, kIo, kMul, kCalc);
  EXPECT_EQ(make("lgp.biped26")->evaluate(closed.genome, 1).measures.count("state_period"), 0u);
}

}  // namespace
}  // namespace evo::sim
