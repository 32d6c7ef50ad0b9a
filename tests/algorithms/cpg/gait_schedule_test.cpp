#include "algorithms/cpg/gait_schedule.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "algorithms/contracts.hpp"

namespace evo::algorithms::cpg {
namespace {

using ::testing::ThrowsMessage;

GaitSchedule parse(const std::string& text) {
  return GaitSchedule::parse(text, GaitScheduleSettings{}, "problem.cpg_biped14.modulation.schedules");
}

TEST(GaitSchedule, StopRampsTheBiasToZeroAndGoRampsItBackToTheLevel) {
  const GaitSchedule s = parse("2 bias=0.6; 5 stop; 8 go");
  EXPECT_DOUBLE_EQ(s.bias(1.0), 1.0);
  EXPECT_DOUBLE_EQ(s.bias(2.25), 0.8);  // half-way down the 0.5 s ramp
  EXPECT_DOUBLE_EQ(s.bias(4.0), 0.6);
  EXPECT_DOUBLE_EQ(s.bias(5.25), 0.3);
  EXPECT_DOUBLE_EQ(s.bias(7.0), 0.0);
  EXPECT_DOUBLE_EQ(s.bias(8.25), 0.3);
  EXPECT_DOUBLE_EQ(s.bias(100.0), 0.6);
  ASSERT_EQ(s.events().size(), 3u);
  EXPECT_EQ(GaitSchedule::label(s.events()[0]), "bias=0.6");
}

TEST(GaitSchedule, BiasChangedWhileStoppedTakesEffectAtGo) {
  const GaitSchedule s = parse("1 stop\n3 bias=1.5\n4 go");
  EXPECT_DOUBLE_EQ(s.bias(3.5), 0.0);
  EXPECT_DOUBLE_EQ(s.bias(5.0), 1.5);
}

TEST(GaitSchedule, SwitchDropsTheBiasAndRampsItBack) {
  GaitScheduleSettings settings;
  settings.switch_bias = 0.5;
  settings.switch_ramp = 4.0;
  const GaitSchedule s = GaitSchedule::parse("10 switch", settings, "schedule");
  EXPECT_TRUE(s.has_switch());
  EXPECT_DOUBLE_EQ(s.bias(9.99), 1.0);
  EXPECT_DOUBLE_EQ(s.bias(10.0), 0.5);
  EXPECT_DOUBLE_EQ(s.bias(12.0), 0.75);
  EXPECT_DOUBLE_EQ(s.bias(14.0), 1.0);
}

TEST(GaitSchedule, AnEventDuringARampStartsFromWhereTheRampHadGot) {
  const GaitSchedule s = parse("1 stop; 1.25 go");
  EXPECT_DOUBLE_EQ(s.bias(1.25), 0.5);
  EXPECT_DOUBLE_EQ(s.bias(1.5), 0.75);
  EXPECT_DOUBLE_EQ(s.bias(1.75), 1.0);
}

TEST(GaitSchedule, TimeScaleEventsLeaveTheBiasAlone) {
  const GaitSchedule s = parse("3 time=1.5");
  EXPECT_DOUBLE_EQ(s.bias(5.0), 1.0);
  EXPECT_EQ(s.events()[0].kind, GaitEvent::Kind::kTimeScale);
  EXPECT_DOUBLE_EQ(s.events()[0].value, 1.5);
}

TEST(GaitSchedule, BadEventsAreNamed) {
  EXPECT_THAT([] { parse("1 stop; 2 walk"); },
              ThrowsMessage<InvalidInput>("problem.cpg_biped14.modulation.schedules: event 2 ('2 walk'): unknown "
                                          "action 'walk' (bias=S, time=S, stop, go, switch, push=FX,FY[,S])"));
  EXPECT_THAT([] { parse("5 stop; 2 go"); },
              ThrowsMessage<InvalidInput>(
                  "problem.cpg_biped14.modulation.schedules: event 2 ('2 go'): times must not decrease"));
  EXPECT_THAT([] { parse("x stop"); },
              ThrowsMessage<InvalidInput>(
                  "problem.cpg_biped14.modulation.schedules: event 1 ('x stop'): 'x' is not a time >= 0 s"));
  EXPECT_THAT([] { parse("1 time=9"); },
              ThrowsMessage<InvalidInput>(
                  "problem.cpg_biped14.modulation.schedules: event 1 ('1 time=9'): time must be in [0.25, 4]"));
  EXPECT_THAT([] { parse("1 push=5"); },
              ThrowsMessage<InvalidInput>(
                  "problem.cpg_biped14.modulation.schedules: event 1 ('1 push=5'): push wants FX,FY or FX,FY,S (N, N, s)"));
  EXPECT_THAT([] { parse("1 push=5,1,"); }, ThrowsMessage<InvalidInput>(::testing::HasSubstr("push wants")));
  EXPECT_THAT([] { parse("1 push=5,x"); }, ThrowsMessage<InvalidInput>(::testing::HasSubstr("push wants")));
  EXPECT_THAT([] { parse("1 push=5,1,0"); },
              ThrowsMessage<InvalidInput>(::testing::HasSubstr("a push must last (0, 10] s")));
  EXPECT_THAT([] { parse("1 push=2000,0"); },
              ThrowsMessage<InvalidInput>(::testing::HasSubstr("within 1000 N")));
}

TEST(GaitSchedule, PushesCarryForceAndLengthAndLeaveTheBiasAlone) {
  const GaitSchedule s = parse("2 stop; 3 push=10,-4; 4 push=0,7,0.3");
  ASSERT_EQ(s.events().size(), 3u);
  const GaitEvent& a = s.events()[1];
  EXPECT_EQ(a.kind, GaitEvent::Kind::kPush);
  EXPECT_DOUBLE_EQ(a.value, 10.0);
  EXPECT_DOUBLE_EQ(a.lateral, -4.0);
  EXPECT_DOUBLE_EQ(a.seconds, GaitSchedule::kDefaultPushSeconds);
  EXPECT_DOUBLE_EQ(s.events()[2].seconds, 0.3);
  EXPECT_EQ(GaitSchedule::label(a), "push=10,-4");
  EXPECT_DOUBLE_EQ(s.bias(3.5), 0.0);  // still stopped: a push is not a go
  EXPECT_DOUBLE_EQ(parse("1 push=5,5").bias(1.05), 1.0);
}

}  // namespace
}  // namespace evo::algorithms::cpg
