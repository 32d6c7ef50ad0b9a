// Fields by dotted path (algorithms/field_path.hpp): what `--set`, experiment sets and the
// problem tests' set_param write.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/invalid_input.hpp"
#include "algorithms/contracts.hpp"
#include "algorithms/field_path.hpp"
#include "proto/evo.pb.h"

namespace evo::algorithms {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

using test_support::message_of;

TEST(FieldPath, AMessageFieldTakesItsFieldsWithOrWithoutBraces) {
  proto::JobSpec spec;
  set_field(spec, "budget", "evaluations: 40 wall_seconds: 9");
  EXPECT_EQ(spec.budget().evaluations(), 40u);
  set_field(spec, "budget", "{ evaluations: 7 }");
  EXPECT_EQ(spec.budget().evaluations(), 7u);
  EXPECT_EQ(spec.budget().wall_seconds(), 0.0);  // replaced, not merged
}

TEST(FieldPath, AMapPathAloneReplacesTheWholeMap) {
  proto::JobSpec spec;
  set_field(spec, "problem.params.p", "2");
  set_field(spec, "problem.params.q", "3");
  set_field(spec, "problem.params", "[{ key: \"r\" value: 5 }]");
  ASSERT_EQ(spec.problem().params().size(), 1u);
  EXPECT_EQ(spec.problem().params().at("r"), 5.0);
}

TEST(FieldPath, ClearedFieldsReadAsUnset) {
  proto::JobSpec spec;
  set_field(spec, "budget.target_fitness", "1.5");
  ASSERT_TRUE(spec.budget().has_target_fitness());
  clear_field(spec, "budget.target_fitness");
  EXPECT_FALSE(spec.budget().has_target_fitness());
  EXPECT_TRUE(spec.has_budget());
}

TEST(FieldPath, ErrorsNameThePathAndLeaveTheMessageUnchanged) {
  proto::JobSpec spec;
  spec.mutable_budget()->set_evaluations(10);
  EXPECT_THAT(message_of([&] { set_field(spec, "budget.evaluations", "many"); }),
              StartsWith("budget.evaluations: 'many' is not a valid uint64"));
  EXPECT_THAT(message_of([&] { set_field(spec, "budget.evals", "3"); }),
              AllOf(StartsWith("budget.evals: BudgetSpec has no field 'evals' (fields: "),
                    HasSubstr("evaluations")));
  EXPECT_EQ(message_of([&] { clear_field(spec, "budget..x"); }), "budget..x: not a field path (e.g. demes.size)");
  EXPECT_EQ(message_of([&] { set_field(spec, "budget.evaluations.x", "3"); }),
            "budget.evaluations.x: evaluations is not a message field, so it has no 'x'");
  EXPECT_EQ(spec.budget().evaluations(), 10u);
}

}  // namespace
}  // namespace evo::algorithms
