// Typed parameters: defaults, bounds, required fields and help, read from the declarations'
// custom options (algorithms/params.hpp, proto/options.proto).
#include "algorithms/params.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "algorithms/contracts.hpp"
#include "tests/algorithms/params/params_test.pb.h"

namespace evo::algorithms {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

test::AllKinds valid() {
  test::AllKinds params;
  params.set_model("robot.model");
  return params;
}

TEST(Params, UnsetParametersTakeTheirDeclaredDefaults) {
  test::AllKinds params = valid();
  complete_params(params, "problem.all");
  EXPECT_EQ(params.count(), 3);
  EXPECT_EQ(params.step(), 0.01);
  EXPECT_TRUE(params.on());
  EXPECT_EQ(params.mode(), test::AllKinds::EXACT);
  EXPECT_FALSE(params.has_free());  // no default: stays unset
  EXPECT_TRUE(params.has_inner());   // a group is always filled in
}

TEST(Params, SetParametersAreKeptAndNestedMessagesCompleted) {
  test::AllKinds params = valid();
  params.set_count(7);
  params.set_on(false);
  params.set_mode(test::AllKinds::FAST);
  params.mutable_inner();
  complete_params(params, "problem.all");
  EXPECT_EQ(params.count(), 7);
  EXPECT_FALSE(params.on());
  EXPECT_EQ(params.mode(), test::AllKinds::FAST);  // the enum's zero, set: not the default
  EXPECT_EQ(params.inner().gain(), 0.5);
}

TEST(Params, BoundsAreCheckedNamingTheFieldAndTheRange) {
  test::AllKinds params = valid();
  params.set_count(11);
  EXPECT_THAT([&] { complete_params(params, "problem.all"); },
              ThrowsMessage<InvalidInput>("problem.all.count: 11 is outside [1, 10]"));
  params.set_count(1);
  params.set_step(0.0);
  EXPECT_THAT([&] { complete_params(params, "problem.all"); },
              ThrowsMessage<InvalidInput>("problem.all.step: 0 is outside (0, 1]"));
  params.set_step(std::nan(""));
  EXPECT_THAT([&] { complete_params(params, "problem.all"); },
              ThrowsMessage<InvalidInput>("problem.all.step: nan is not finite"));
  params.clear_step();
  params.add_weights(1.0);
  params.add_weights(-3.0);
  EXPECT_THAT([&] { complete_params(params, "problem.all"); },
              ThrowsMessage<InvalidInput>("problem.all.weights[1]: -3 is outside [-2, 2]"));
  params.clear_weights();
  params.mutable_inner()->set_gain(2);
  EXPECT_THAT([&] { complete_params(params, "problem.all"); },
              ThrowsMessage<InvalidInput>("problem.all.inner.gain: 2 is outside [0, 1]"));
}

TEST(Params, AGroupTakesTheJobsValuesThenItsFieldsDefaultsThenItsOwn) {
  test::AllKinds params = valid();
  params.mutable_tuned()->set_steps(9);
  complete_params(params, "problem.all");
  EXPECT_EQ(params.tuned().gain(), 0.25);  // the field's default_value
  EXPECT_EQ(params.tuned().steps(), 9);    // the job's
  EXPECT_THAT(params.tuned().joints(), ::testing::ElementsAre("hip"));
  EXPECT_EQ(params.inner().steps(), 4);    // the group's own
  // A repeated field the job sets replaces the default list.
  test::AllKinds listed = valid();
  listed.mutable_tuned()->add_joints("knee");
  complete_params(listed, "problem.all");
  EXPECT_THAT(listed.tuned().joints(), ::testing::ElementsAre("knee"));
  // The help shows each group's effective defaults.
  const std::string text = describe_params(*test::AllKinds::descriptor(), false);
  EXPECT_THAT(text, HasSubstr("  tuned.gain (double, default 0.25, [0, 1])\n"));
  EXPECT_THAT(text, HasSubstr("  inner.gain (double, default 0.5, [0, 1])\n"));
}

TEST(Params, AnOldNameOrAFieldNameFindsTheParametersPath) {
  EXPECT_EQ(find_param(*test::AllKinds::descriptor(), "old_steps"), "inner.steps");
  EXPECT_EQ(find_param(*test::AllKinds::descriptor(), "gain"), "inner.gain");
  EXPECT_EQ(find_param(*test::AllKinds::descriptor(), "count"), "count");
  EXPECT_EQ(find_param(*test::AllKinds::descriptor(), "nothing"), "");
}

TEST(Params, ARequiredParameterMustBeSet) {
  test::AllKinds params;
  EXPECT_THAT([&] { complete_params(params, "problem.all"); },
              ThrowsMessage<InvalidInput>("problem.all.model: required"));
}

TEST(Params, TheHelpListsEveryParameterWithTypeDefaultRangeUnitAndMeaning) {
  const std::string text = describe_params(*test::AllKinds::descriptor(), false);
  EXPECT_THAT(text, HasSubstr("  count (int32, default 3, [1, 10])\n      how many\n"));
  EXPECT_THAT(text, HasSubstr("  step (double, default 0.01, (0, 1], s)\n      the step\n"));
  EXPECT_THAT(text, HasSubstr("  mode (FAST | EXACT, default EXACT)\n"));
  EXPECT_THAT(text, HasSubstr("  model (string, required)\n"));
  EXPECT_THAT(text, HasSubstr("  weights (repeated double, [-2, 2])\n"));
  EXPECT_THAT(text, HasSubstr("  inner.gain (double, default 0.5, [0, 1])\n"));
  const std::string table = describe_params(*test::AllKinds::descriptor(), true);
  EXPECT_THAT(table, HasSubstr("| `step` | double | 0.01 | (0, 1] | s | the step |\n"));
  EXPECT_EQ(params_problem(*test::AllKinds::descriptor()), "test.all");
  EXPECT_EQ(params_summary(*test::AllKinds::descriptor()), "every kind");
}

}  // namespace
}  // namespace evo::algorithms
