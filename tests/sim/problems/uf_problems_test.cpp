#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "algorithms/contracts.hpp"
#include "algorithms/uf/terms.hpp"
#include "sim/controllers/utility.hpp"
#include "sim/problems/builtin.hpp"
#include "sim/problems/detail/uf_episode.hpp"
#include "sim/problems/detail/uf_problem.hpp"
#include "tests/sim/problems/test_genomes.hpp"

namespace evo::sim {
namespace {

using ::testing::HasSubstr;

// A complete genome of `degree` whose coefficients follow a fixed pattern; `constants[j]`
// is added to polynomial j's constant term (the bias that decides who wins by default).
proto::Genome complete_genome(UfTask task, std::uint32_t degree,
                              const std::vector<double>& constants, double pattern = 0.0) {
  proto::Genome genome;
  auto& utility = *genome.mutable_utility();
  const auto& counts = utility_variable_counts(task);
  int k = 0;
  for (std::size_t j = 0; j < counts.size(); ++j) {
    auto& polynomial = *utility.add_polynomials();
    bool first = true;
    for (const auto& exponents : algorithms::uf::complete_exponents(counts[j], degree)) {
      auto& term = *polynomial.add_terms();
      term.set_coefficient((first ? constants[j] : 0.0) + pattern * std::sin(1.7 * ++k));
      first = false;
      for (const auto e : exponents) term.add_exponents(e);
    }
  }
  return genome;
}

// Always the same behaviour, or B1 and B3 on alternate steps.
class ScriptedSelector final : public BehaviourSelector {
 public:
  explicit ScriptedSelector(Behaviour behaviour, bool toggle = false)
      : behaviour_(behaviour), toggle_(toggle) {}
  Behaviour select(const WheeledRobotData&, const Hormones&) override {
    if (!toggle_) return behaviour_;
    odd_ = !odd_;
    return odd_ ? Behaviour::kStraightLine : Behaviour::kBatteryCharging;
  }

 private:
  Behaviour behaviour_;
  bool toggle_;
  bool odd_{false};
};

detail::UfEpisodeModel apartment_model(const std::string& arena_text) {
  detail::UfEpisodeModel model;
  model.task = UfTask::kApartment;
  model.arena = parse_arena(arena_text, "test.arena");
  model.world = detail::make_uf_world_config(0.05);
  return model;
}

const char* kOpenFloor = "start 0 0 0\n";

TEST(UfEpisode, TogglingB1AndB3EveryStepScoresZero) {
  const auto model = apartment_model(kOpenFloor);
  ScriptedSelector toggler(Behaviour::kStraightLine, true);
  const auto result = detail::run_uf_episode(model, toggler, 0);
  EXPECT_EQ(result.fitness, 0.0);
  EXPECT_NEAR(result.time_in[0], 50.0, 1e-9);
  EXPECT_NEAR(result.time, 100.0, 1e-9);  // the trick keeps the battery up: no early end
  EXPECT_FALSE(result.battery_empty);
}

TEST(UfEpisode, ACollisionEndsTheRunAndTheStayCounts) {
  // Face of the wall at x = 2.0; the robot (radius 0.15) starts at x = 0 facing it.
  const auto model = apartment_model("wall 2.05 -3 2.05 3 0.1 0.5\nstart 0 0 0\n");
  ScriptedSelector driver(Behaviour::kStraightLine);
  const auto result = detail::run_uf_episode(model, driver, 0);
  EXPECT_TRUE(result.collided);
  EXPECT_FALSE(result.battery_empty);
  // 1.85 m at 0.35 m/s after a 0.25 s speed-up: about 5.54 s.
  EXPECT_NEAR(result.time, 1.85 / 0.35 + 0.25, 0.1);
  EXPECT_NEAR(result.fitness, result.time - 1.0, 1e-9);
  EXPECT_NEAR(result.distance, 1.85, 0.02);
}

TEST(UfEpisode, AnEmptyBatteryEndsTheRun) {
  // Driving on an open floor from half charge: 12.5 s at the 25 s full-battery rate.
  const auto model = apartment_model(kOpenFloor);
  ScriptedSelector driver(Behaviour::kStraightLine);
  const auto result = detail::run_uf_episode(model, driver, 0);
  EXPECT_TRUE(result.battery_empty);
  EXPECT_NEAR(result.time, 12.5, 0.2);
  EXPECT_NEAR(result.fitness, result.time - 1.0, 1e-9);
}

TEST(UfEpisode, ChargingAnywhereKeepsTheRobotAliveForTheFullTime) {
  const auto model = apartment_model(kOpenFloor);
  ScriptedSelector charger(Behaviour::kBatteryCharging);
  const auto result = detail::run_uf_episode(model, charger, 0);
  EXPECT_EQ(result.fitness, 0.0);
  EXPECT_NEAR(result.time, 100.0, 1e-9);
  EXPECT_EQ(result.energy_at_end, 1.0);
}

TEST(UfEpisode, GuardChargesOnlyOnAStation) {
  auto model = apartment_model("charger 3 3 0.3\nstart 0 0 0\n");
  model.task = UfTask::kGuard;
  model.charge_anywhere = false;
  ScriptedSelector charger(Behaviour::kBatteryCharging);
  const auto result = detail::run_uf_episode(model, charger, 0);
  EXPECT_TRUE(result.battery_empty);  // standing off-station drains at k_r = 0.01/s
  EXPECT_NEAR(result.time, 50.0, 0.1);
}

TEST(UfEpisode, CornerSeekingReachesTheStationAndCharges) {
  auto model = apartment_model("charger 2 1 0.3\nstart 0 0 180\n");
  model.task = UfTask::kGuard;
  model.charge_anywhere = false;
  ScriptedSelector seeker(Behaviour::kCornerSeeking);
  Trajectory trajectory = detail::make_uf_trajectory();
  detail::run_uf_episode(model, seeker, 0, &trajectory);
  const Pose2 end = trajectory.pose(trajectory.size() - 1);
  EXPECT_LT(std::hypot(end.x - 2.0, end.y - 1.0), 0.3);
}

TEST(UfEpisode, RecordsEveryStep) {
  const auto model = apartment_model("wall 2.05 -3 2.05 3 0.1 0.5\nstart 0 0 0\n");
  ScriptedSelector driver(Behaviour::kStraightLine);
  Trajectory trajectory = detail::make_uf_trajectory();
  const auto result = detail::run_uf_episode(model, driver, 0, &trajectory);
  ASSERT_EQ(trajectory.size(), result.steps);
  EXPECT_EQ(trajectory.behaviour(0), 0);
  EXPECT_GT(trajectory.channel(trajectory.size() - 1, 2), 0.5);  // s3 sees the wall
}

class UfProblemsTest : public ::testing::Test {
 protected:
  std::unique_ptr<const algorithms::Problem> make(const std::string& name) {
    return builtin_problems().make(test::spec_named(name));
  }
};

TEST_F(UfProblemsTest, SchemasAreUtilityWithThePapersCounts) {
  const auto apartment = make("uf.apartment")->schema();
  EXPECT_EQ(apartment.kind(), proto::GenomeSchema::UTILITY);
  EXPECT_THAT(apartment.utility().variables(), ::testing::ElementsAre(6u, 7u, 2u));
  EXPECT_EQ(apartment.utility().degree(), 3u);
  const auto guard = make("uf.guard")->schema();
  EXPECT_THAT(guard.utility().variables(), ::testing::ElementsAre(4u, 3u, 3u, 2u, 1u));
  EXPECT_EQ(guard.utility().degree(), 2u);
  proto::ProblemSpec spec = test::spec_named("uf.guard");
  spec.mutable_uf_guard()->set_degree(4);
  EXPECT_EQ(builtin_problems().make(spec)->schema().utility().degree(), 4u);
  spec.mutable_uf_guard()->set_degree(5);
  EXPECT_THAT([&] { builtin_problems().make(spec); },
              ::testing::ThrowsMessage<InvalidInput>(
                  HasSubstr("problem.uf_guard.degree: 5 is outside [1, 4]")));
  spec.mutable_uf_guard()->set_degree(2);
  spec.mutable_uf_guard()->set_max_time(0.01);
  EXPECT_THAT([&] { builtin_problems().make(spec); },
              ::testing::ThrowsMessage<InvalidInput>(
                  HasSubstr("problem.uf_guard.max_time: 0.01 is below time_step 0.05")));
}

TEST_F(UfProblemsTest, NanCoefficientScoresZeroWithoutACrash) {
  auto genome = complete_genome(UfTask::kApartment, 3, {1.0, 0.0, 0.0});
  genome.mutable_utility()->mutable_polynomials(1)->mutable_terms(5)->set_coefficient(
      std::numeric_limits<double>::quiet_NaN());
  const auto evaluation = make("uf.apartment")->evaluate(genome, 0);
  EXPECT_EQ(evaluation.fitness, 0.0);
  EXPECT_EQ(evaluation.measures.at("nan_coefficients"), 1.0);
}

TEST_F(UfProblemsTest, AWrongGenomeIsInvalidInput) {
  EXPECT_THROW(make("uf.apartment")->evaluate(test::real_genome({1.0}), 0), InvalidInput);
  auto genome = complete_genome(UfTask::kGuard, 2, {1, 0, 0, 0, 0});
  EXPECT_THROW(make("uf.apartment")->evaluate(genome, 0), InvalidInput);
}

TEST_F(UfProblemsTest, SameGenomeAndSeedGiveBitIdenticalResults) {
  for (const char* name : {"uf.apartment", "uf.guard"}) {
    const auto problem = make(name);
    const UfTask task = std::string(name) == "uf.guard" ? UfTask::kGuard : UfTask::kApartment;
    const auto genome = complete_genome(
        task, problem->schema().utility().degree(),
        std::vector<double>(utility_variable_counts(task).size(), 0.0), 1.0);
    const auto first = problem->evaluate(genome, 42);
    const auto second = problem->evaluate(genome, 42);
    EXPECT_EQ(first.fitness, second.fitness) << name;
    EXPECT_EQ(first.measures, second.measures) << name;
    EXPECT_GT(first.measures.at("steps"), 0.0) << name;
  }
}

TEST_F(UfProblemsTest, ApartmentDriverScoresItsStayUntilTheWall) {
  // U1 = 1, U2 = U3 = 0: always B1; from (1, 1) facing +x the wall face at x = 3.95 ends it.
  const auto evaluation =
      make("uf.apartment")->evaluate(complete_genome(UfTask::kApartment, 3, {1, 0, 0}), 0);
  EXPECT_EQ(evaluation.measures.at("collisions"), 1.0);
  const double expected_time = (3.95 - 0.15 - 1.0) / 0.35 + 0.25;
  EXPECT_NEAR(evaluation.measures.at("time_b1"), expected_time, 0.1);
  EXPECT_NEAR(evaluation.fitness, evaluation.measures.at("time_b1") - 1.0, 1e-9);
  EXPECT_EQ(evaluation.measures.at("time_b2"), 0.0);
  EXPECT_EQ(evaluation.measures.at("time_b3"), 0.0);
}

TEST_F(UfProblemsTest, ABrokenArenaFileNamesItsLine) {
  const std::string path = ::testing::TempDir() + "broken.arena";
  {
    std::ofstream file(path);
    file << "# fine\nstart 1 1 0\nwall 0 0 1 0 0.1 0.5\npillar 1 1 -1 0.5\n";
  }
  proto::ProblemSpec spec = test::spec_named("uf.guard");
  spec.mutable_uf_guard()->set_arena(path);
  EXPECT_THAT([&] { builtin_problems().make(spec); },
              ::testing::ThrowsMessage<InvalidInput>(
                  HasSubstr(path + ":4: pillar: radius -1 must be positive")));
  spec.mutable_uf_guard()->set_arena("no/such.arena");
  EXPECT_THAT([&] { builtin_problems().make(spec); },
              ::testing::ThrowsMessage<InvalidInput>(HasSubstr("arena file 'no/such.arena'")));
  std::remove(path.c_str());
}

}  // namespace
}  // namespace evo::sim
