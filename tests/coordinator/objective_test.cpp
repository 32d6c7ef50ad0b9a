// Objective: engines maximise, users see their problem's own values (coordinator/objective.hpp).
#include "coordinator/objective.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace evo::coordinator {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(Objective, AMaximisedJobsValuesPassThroughBitForBit) {
  const Objective objective(false);
  for (const double v : {0.0, -0.0, 1.25, -3.5e-300, kInf, -kInf}) {
    EXPECT_EQ(std::signbit(objective.internal(v)), std::signbit(v));
    EXPECT_EQ(objective.internal(v), v);
    EXPECT_EQ(objective.user(v), v);
  }
  EXPECT_TRUE(std::isnan(objective.user(std::nan(""))));
  EXPECT_EQ(objective.worst(), -kInf);
  EXPECT_TRUE(objective.better(2.0, 1.0));
}

TEST(Objective, AMinimisedJobIsNegatedForTheEnginesAndBackForTheUser) {
  const Objective objective(true);
  EXPECT_EQ(objective.internal(3.0), -3.0);
  EXPECT_EQ(objective.user(objective.internal(0.1)), 0.1);
  // A failed evaluation is -inf to the engines: the worst value, +inf to the user.
  EXPECT_EQ(objective.user(-kInf), kInf);
  EXPECT_EQ(objective.worst(), kInf);
  EXPECT_TRUE(objective.better(1.0, 2.0));
  EXPECT_FALSE(objective.better(2.0, 1.0));
  // The engine's best of a deme is the largest internal value: the user's smallest.
  proto::DemeStats stats;
  stats.set_best(-1.5);
  stats.set_mean(-7.0);
  stats.set_std(2.0);
  stats.set_diversity(0.25);
  const proto::DemeStats shown = objective.user(stats);
  EXPECT_EQ(shown.best(), 1.5);
  EXPECT_EQ(shown.mean(), 7.0);
  EXPECT_EQ(shown.std(), 2.0);
  EXPECT_EQ(shown.diversity(), 0.25);
}

TEST(Objective, TheJobSpecsMinimizeFieldDecides) {
  proto::JobSpec spec;
  EXPECT_FALSE(Objective(spec).minimize());
  spec.mutable_problem()->set_minimize(true);
  EXPECT_TRUE(Objective(spec).minimize());
}

}  // namespace
}  // namespace evo::coordinator
