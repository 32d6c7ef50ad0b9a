// StopRules (sim/episode/stop_rules.hpp): each rule ends an episode at the step its condition
// first holds, the rules' precedence when several hold, every rule but the fall and the time
// off by default, and settings out of range refused naming the field.
#include <gtest/gtest.h>

#include <functional>
#include <limits>
#include <numbers>
#include <optional>
#include <string>
#include <utility>

#include "algorithms/contracts.hpp"
#include "sim/episode/stop_rules.hpp"

namespace evo::sim {
namespace {

// 10 s at 0.01 s: 1000 steps.
StopRuleSettings ten_seconds() {
  StopRuleSettings s;
  s.max_time = 10.0;
  s.time_step = 0.01;
  return s;
}

// Runs the rules over the steps 1, 2, ... with the sample `at(step)`; returns the step that
// ended the episode and why.
std::pair<long, EpisodeEnd> run(const StopRuleSettings& settings, const std::function<EpisodeSample(long)>& at) {
  StopRules rules(settings);
  for (long step = 1;; ++step) {
    EpisodeSample sample = at(step);
    sample.steps = step;
    if (const auto end = rules.after_step(sample)) return {step, *end};
  }
}

TEST(StopRules, TimeEndsTheEpisodeAtItsLastStep) {
  EXPECT_EQ(StopRules(ten_seconds()).steps(), 1000);
  EXPECT_EQ(run(ten_seconds(), [](long) { return EpisodeSample{}; }), std::pair(1000L, EpisodeEnd::kTime));
  StopRuleSettings rounded = ten_seconds();
  rounded.max_time = 0.0149;  // 1.49 steps
  EXPECT_EQ(StopRules(rounded).steps(), 1);
  EXPECT_EQ(episode_steps(36.0, 0.009), 4000);  // Paper III's 4000 steps
}

TEST(StopRules, EveryRuleButFallAndTimeIsOffByDefault) {
  const auto bad = [](long) {
    EpisodeSample s;
    s.energy = 1e9;
    s.progress_sum = -1e9;
    s.coasted = 1.0;
    s.window_full = true;
    s.window_progress = -1.0;
    s.heading_turn = 3.0;
    s.at_rest = true;
    return s;
  };
  EXPECT_EQ(run(ten_seconds(), bad), std::pair(1000L, EpisodeEnd::kTime));
  const StopRules rules(ten_seconds());
  EXPECT_FALSE(rules.reads_heading());
  EXPECT_FALSE(rules.reads_rest());
  EXPECT_EQ(run(ten_seconds(), [](long step) { EpisodeSample s; s.fallen = step == 7; return s; }),
            std::pair(7L, EpisodeEnd::kFall));
}

TEST(StopRules, TheEnergyBudgetEndsTheStepTheWorkReachesIt) {
  StopRuleSettings s = ten_seconds();
  s.energy_budget = 12.5;
  // 0.5 J a step: 12.5 J after step 25.
  EXPECT_EQ(run(s, [](long step) { EpisodeSample e; e.energy = 0.5 * static_cast<double>(step); return e; }),
            std::pair(25L, EpisodeEnd::kEnergy));
}

TEST(StopRules, SlowProgressIsEquationFiveSoStandingStillEndsAtStep981) {
  StopRuleSettings s = ten_seconds();
  s.slow_progress = true;  // F_c 20, i_c 1000: (F + 1000) / t < 1.02
  EXPECT_EQ(run(s, [](long) { return EpisodeSample{}; }), std::pair(981L, EpisodeEnd::kSlowProgress));
  // 0.021 m a step keeps (0.021 t + 1000) / t above 1.02 for ever: the time ends it.
  EXPECT_EQ(run(s, [](long step) { EpisodeSample e; e.progress_sum = 0.021 * static_cast<double>(step); return e; }),
            std::pair(1000L, EpisodeEnd::kTime));
}

TEST(StopRules, CoastEndsWhenARigidWindowCoastedMoreThanOneCentimetre) {
  StopRuleSettings s = ten_seconds();
  s.coast = true;
  const auto coasting = [](long step) {
    EpisodeSample e;
    e.coasted = step == 50 ? 0.01 : step == 100 ? 0.0101 : 0.0;  // exactly 1 cm does not end it
    return e;
  };
  EXPECT_EQ(run(s, coasting), std::pair(100L, EpisodeEnd::kCoast));
}

TEST(StopRules, StallEndsOnceTheFullWindowProgressedLessThanStallProgress) {
  StopRuleSettings s = ten_seconds();
  s.stall_progress = 0.1;
  const auto window = [](long step) {
    EpisodeSample e;
    e.window_full = step >= 500;
    // 0 m before the window is full does not count; exactly 0.1 m is not a stall.
    e.window_progress = step < 500 ? 0.0 : step < 700 ? 0.1 : 0.05;
    return e;
  };
  EXPECT_EQ(run(s, window), std::pair(700L, EpisodeEnd::kStall));
}

TEST(StopRules, HeadingEndsOnceTheTurnEitherWayExceedsTheLimit) {
  StopRuleSettings s = ten_seconds();
  s.heading = 45.0;
  EXPECT_TRUE(StopRules(s).reads_heading());
  const double limit = 45.0 * std::numbers::pi / 180.0;  // exactly 45 degrees does not end it
  const auto turning = [&](long step) {
    EpisodeSample e;
    e.heading_turn = step < 30 ? limit * (step % 2 == 0 ? 1.0 : -1.0) : -1.01 * limit;
    return e;
  };
  EXPECT_EQ(run(s, turning), std::pair(30L, EpisodeEnd::kHeading));
}

TEST(StopRules, RestEndsAfterRestTimeOfStepsInARowAtRest) {
  StopRuleSettings s = ten_seconds();
  s.rest_time = 0.05;  // 5 steps
  EXPECT_TRUE(StopRules(s).reads_rest());
  // At rest for steps 10-13, moving at 14, at rest again from 15: the fifth in a row is 19.
  const auto resting = [](long step) {
    EpisodeSample e;
    e.at_rest = step >= 10 && step != 14;
    return e;
  };
  EXPECT_EQ(run(s, resting), std::pair(19L, EpisodeEnd::kRest));
}

TEST(StopRules, WhenSeveralHoldFallWinsThenEnergySlowProgressCoastStallHeadingRestAndTime) {
  StopRuleSettings s = ten_seconds();
  s.energy_budget = 1.0;
  s.slow_progress = true;
  s.coast = true;
  s.stall_progress = 0.1;
  s.heading = 10.0;
  s.rest_time = 0.01;  // 1 step
  EpisodeSample all;
  all.steps = 1000;  // the last step, and slow progress: (0 + 1000) / 1000 < 1.02
  all.fallen = true;
  all.energy = 2.0;
  all.coasted = 1.0;
  all.window_full = true;
  all.heading_turn = 1.0;
  all.at_rest = true;
  const auto first = [&](EpisodeSample sample) { return StopRules(s).after_step(sample); };
  EXPECT_EQ(first(all), EpisodeEnd::kFall);
  all.fallen = false;
  EXPECT_EQ(first(all), EpisodeEnd::kEnergy);
  all.energy = 0.0;
  EXPECT_EQ(first(all), EpisodeEnd::kSlowProgress);
  all.progress_sum = 1000.0;
  EXPECT_EQ(first(all), EpisodeEnd::kCoast);
  all.coasted = 0.0;
  EXPECT_EQ(first(all), EpisodeEnd::kStall);
  all.window_progress = 0.1;
  EXPECT_EQ(first(all), EpisodeEnd::kHeading);
  all.heading_turn = 0.0;
  EXPECT_EQ(first(all), EpisodeEnd::kRest);
  all.at_rest = false;
  EXPECT_EQ(first(all), EpisodeEnd::kTime);
  all.steps = 999;
  EXPECT_EQ(first(all), std::nullopt);
}

TEST(StopRules, SettingsOutOfRangeAreRefusedNamingTheField) {
  const auto message = [](const StopRuleSettings& s) {
    try {
      StopRules rules(s, "problem.lgp_biped26.stop");
    } catch (const InvalidInput& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  StopRuleSettings s = ten_seconds();
  s.time_step = 0.0;
  EXPECT_EQ(message(s).rfind("problem.lgp_biped26.stop.time_step: ", 0), 0u) << message(s);
  s = ten_seconds();
  s.energy_budget = -1.0;
  EXPECT_EQ(message(s).rfind("problem.lgp_biped26.stop.energy_budget: ", 0), 0u) << message(s);
  s = ten_seconds();
  s.slow_progress = true;
  s.slow_ic = 0.0;
  EXPECT_EQ(message(s).rfind("problem.lgp_biped26.stop.slow_ic: ", 0), 0u) << message(s);
  s = ten_seconds();
  s.heading = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(message(s).rfind("problem.lgp_biped26.stop.heading: ", 0), 0u) << message(s);
  EXPECT_EQ(message(ten_seconds()), "");
}

}  // namespace
}  // namespace evo::sim
