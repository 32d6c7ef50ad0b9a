#include "tests/invalid_input.hpp"
#include "algorithms/island_model.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <map>

#include "algorithms/contracts.hpp"
#include "tests/algorithms/test_support.hpp"

namespace evo::algorithms {
namespace {

using ::testing::StartsWith;
using testing::generational_deme;
using testing::rastrigin;
using testing::real_schema;
using testing::sphere;
using testing::steady_state_deme;

proto::JobSpec job(std::uint32_t demes, const proto::DemeSpec& deme, std::uint64_t budget,
                   std::uint64_t seed = 1) {
  proto::JobSpec spec;
  spec.set_name("test");
  *spec.mutable_demes() = deme;
  spec.mutable_demes()->set_count(demes);
  spec.mutable_budget()->set_evaluations(budget);
  spec.set_seed(seed);
  return spec;
}

void set_migration(proto::JobSpec& spec, proto::Topology topology, std::uint64_t interval,
                   std::uint32_t count, bool synchronous = false) {
  proto::MigrationSpec& migration = *spec.mutable_migration();
  migration.set_topology(topology);
  migration.set_interval(interval);
  migration.set_count(count);
  migration.set_synchronous(synchronous);
}

using test_support::message_of;

// A coordinator stand-in: keeps up to `window` tasks out and answers a random one of them, so
// results come back out of order. Deterministic given its seed.
class Driver {
 public:
  Driver(IslandModel& model, std::size_t window, std::uint64_t seed,
         double (*fitness)(const proto::Genome&) = sphere)
      : model_(model), window_(window), rng_(seed), fitness_(fitness) {}

  /// One step: fill the window, then answer one task. False once nothing is left to do.
  bool step(std::vector<Task>* asked = nullptr) {
    while (out_.size() < window_) {
      std::optional<Task> task = model_.ask_one();
      if (!task) break;
      if (asked) asked->push_back(*task);
      out_.push_back(std::move(*task));
    }
    if (out_.empty()) return false;
    const std::size_t pick = static_cast<std::size_t>(rng_.below(out_.size()));
    const Task task = out_[pick];
    out_.erase(out_.begin() + static_cast<std::ptrdiff_t>(pick));
    EXPECT_EQ(model_.tell(task.id, fitness_(task.genome)), TellOutcome::kApplied);
    outbound_ += model_.take_outbound().size();  // sharded models: as the coordinator does
    return true;
  }
  void run() {
    while (step()) {
    }
  }
  std::vector<Task>& out() { return out_; }
  std::size_t outbound() const { return outbound_; }

 private:
  IslandModel& model_;
  std::size_t window_;
  Rng rng_;
  double (*fitness_)(const proto::Genome&);
  std::vector<Task> out_;
  std::size_t outbound_{0};
};

const proto::GenomeSchema kSchema = real_schema(4, -5, 5);

TEST(IslandModel, HandsOutExactlyTheBudget) {
  IslandModel model(job(3, steady_state_deme(8, 0.8, 0.5), 101), kSchema);
  Driver driver(model, 5, 1);
  driver.run();
  EXPECT_EQ(model.asked(), 101u);
  EXPECT_EQ(model.evaluations(), 101u);
  EXPECT_TRUE(model.budget_spent());
  EXPECT_TRUE(model.finished());
  EXPECT_FALSE(model.ask_one().has_value());
  std::uint64_t per_deme = 0;
  for (const auto& stats : model.stats()) per_deme += stats.evaluations();
  EXPECT_EQ(per_deme, 101u);
}

TEST(IslandModel, TaskIdsAreSequentialAndDemesTakeTurns) {
  IslandModel model(job(3, steady_state_deme(4, 1, 1), 0), kSchema);
  for (std::uint64_t id = 1; id <= 9; ++id) {
    const auto task = model.ask_one();
    ASSERT_TRUE(task.has_value());
    EXPECT_EQ(task->id, id);
    EXPECT_EQ(task->deme, (id - 1) % 3);
  }
  EXPECT_EQ(model.pending().size(), 9u);
  EXPECT_EQ(model.pending().front().id, 1u);
}

TEST(IslandModel, TheCursorSkipsDemesThatWait) {
  IslandModel model(job(2, steady_state_deme(4, 1, 1), 0), kSchema);
  std::vector<std::uint32_t> demes;
  for (int i = 0; i < 8; ++i) demes.push_back(model.ask_one()->deme);
  EXPECT_EQ(demes, (std::vector<std::uint32_t>{0, 1, 0, 1, 0, 1, 0, 1}));
  EXPECT_FALSE(model.ask_one().has_value());  // both wait for their initial results
  EXPECT_EQ(model.tell(2, 1.0), TellOutcome::kApplied);  // deme 1 still waits for 3 more
  EXPECT_FALSE(model.ask_one().has_value());
}

TEST(IslandModel, UnknownAndDuplicateTellsChangeNothing) {
  IslandModel model(job(1, steady_state_deme(4, 1, 1), 0), kSchema);
  const auto task = model.ask_one();
  EXPECT_EQ(model.tell(task->id + 1, 1.0), TellOutcome::kUnknownId);
  EXPECT_EQ(model.tell(task->id, 1.0), TellOutcome::kApplied);
  EXPECT_EQ(model.tell(task->id, 2.0), TellOutcome::kUnknownId);
  EXPECT_EQ(model.evaluations(), 1u);
  EXPECT_EQ(model.best()->second.fitness, 1.0);
}

TEST(IslandModel, NonFiniteFitnessIsCountedAndStoredAsMinusInfinity) {
  IslandModel model(job(1, steady_state_deme(4, 1, 1), 0), kSchema);
  EXPECT_FALSE(model.best().has_value());
  std::vector<Task> tasks;
  for (int i = 0; i < 4; ++i) tasks.push_back(*model.ask_one());
  model.tell(tasks[0].id, std::nan(""));
  model.tell(tasks[1].id, std::numeric_limits<double>::infinity());
  model.tell(tasks[2].id, -std::numeric_limits<double>::infinity());  // valid, just bad
  model.tell(tasks[3].id, -2.0);
  EXPECT_EQ(model.invalid(), 2u);
  const proto::DemeStats stats = model.stats().front();
  EXPECT_EQ(stats.invalid(), 2u);
  EXPECT_EQ(stats.best(), -2.0);
  EXPECT_EQ(stats.mean(), -2.0);  // over finite fitnesses only
  EXPECT_EQ(stats.std(), 0.0);
  EXPECT_EQ(stats.size(), 4u);
  EXPECT_EQ(model.best()->second.fitness, -2.0);
}

TEST(IslandModel, StatsDescribeEachDeme) {
  IslandModel model(job(2, steady_state_deme(4, 1, 1), 0), kSchema);
  std::map<std::uint64_t, double> fitness = {{1, 1.0}, {3, 3.0}, {5, 5.0}, {7, 7.0}};
  for (int i = 0; i < 8; ++i) {
    const Task task = *model.ask_one();
    model.tell(task.id, task.deme == 0 ? fitness[task.id] : -1.0);
  }
  const auto stats = model.stats();
  ASSERT_EQ(stats.size(), 2u);
  EXPECT_EQ(stats[0].deme(), 0u);
  EXPECT_EQ(stats[0].evaluations(), 4u);
  EXPECT_EQ(stats[0].best(), 7.0);
  EXPECT_EQ(stats[0].mean(), 4.0);
  EXPECT_DOUBLE_EQ(stats[0].std(), std::sqrt(5.0));
  EXPECT_GT(stats[0].diversity(), 0.0);
  EXPECT_EQ(stats[1].best(), -1.0);
  EXPECT_EQ(model.best()->first, 0u);
  EXPECT_EQ(model.best()->second.fitness, 7.0);
}

TEST(IslandModel, AsyncMigrationHappensAtTheIntervalAndMovesTheBest) {
  proto::JobSpec spec = job(2, steady_state_deme(8, 0.8, 0.5), 0);
  set_migration(spec, proto::RING, 8, 2);
  IslandModel model(spec, kSchema);
  // Both initial populations out, then told: deme 0's 8th result (task 15) is its migration.
  std::vector<Task> tasks;
  for (int i = 0; i < 16; ++i) tasks.push_back(*model.ask_one());
  double best_of_deme0 = -std::numeric_limits<double>::infinity();
  proto::Genome best_genome;
  for (const Task& task : tasks) {
    const double fitness = sphere(task.genome);
    if (task.deme == 0 && fitness > best_of_deme0) {
      best_of_deme0 = fitness;
      best_genome = task.genome;
    }
    model.tell(task.id, fitness);
    if (task.id < 15) {
      EXPECT_TRUE(model.take_migrations().empty()) << task.id;
    }
  }
  const auto records = model.take_migrations();
  ASSERT_EQ(records.size(), 2u);
  EXPECT_EQ(records[0].from_deme, 0u);
  EXPECT_EQ(records[0].to_deme, 1u);
  EXPECT_EQ(records[0].count, 2u);
  EXPECT_EQ(records[0].best_fitness, best_of_deme0);
  EXPECT_EQ(records[0].evaluations, 15u);
  EXPECT_EQ(records[1].from_deme, 1u);
  EXPECT_EQ(records[1].to_deme, 0u);
  EXPECT_EQ(records[1].evaluations, 16u);
  // Deme 0's best now lives in deme 1 too.
  const auto snapshot = model.snapshot();
  bool found = false;
  for (const auto& member : snapshot.demes(1).engine().steady_state().members()) {
    found |= member.genome().SerializeAsString() == best_genome.SerializeAsString();
  }
  EXPECT_TRUE(found);
  EXPECT_EQ(model.stats()[0].migrations_out(), 1u);
  EXPECT_EQ(model.stats()[1].migrations_in(), 1u);
}

TEST(IslandModel, AsyncDemesMigrateOncePerIntervalAndNeverWait) {
  proto::JobSpec spec = job(4, steady_state_deme(12, 0.8, 0.5, 2), 1000);
  set_migration(spec, proto::BIDIRECTIONAL_RING, 25, 1);
  IslandModel model(spec, kSchema);
  Driver(model, 7, 3).run();
  std::uint64_t records = 0;
  for (const auto& stats : model.stats()) {
    EXPECT_EQ(stats.migrations_out(), 2 * (stats.evaluations() / 25)) << stats.deme();
    EXPECT_EQ(stats.barrier_waits(), 0u);
    records += stats.migrations_out();
  }
  EXPECT_EQ(model.take_migrations().size(), records);
  EXPECT_TRUE(model.take_migrations().empty());  // taking clears the list
}

TEST(IslandModel, SyncModeKeepsDemesWithinOneIntervalAndCountsBarrierWaits) {
  proto::JobSpec spec = job(3, steady_state_deme(8, 0.8, 0.5), 600);
  set_migration(spec, proto::RING, 10, 2, /*synchronous=*/true);
  IslandModel model(spec, kSchema);
  Driver driver(model, 5, 4);
  std::vector<std::uint64_t> handed(3, 0);
  std::vector<Task> asked;
  std::size_t migrations = 0;
  while (driver.step(&asked)) {
    for (const Task& task : asked) ++handed[task.deme];
    asked.clear();
    const auto [low, high] = std::minmax_element(handed.begin(), handed.end());
    ASSERT_LE(*high - *low, 10u);
    const auto records = model.take_migrations();
    if (!records.empty()) {
      // A barrier: every deme migrates, in deme order, after exactly k intervals each.
      ASSERT_EQ(records.size(), 3u);
      for (std::uint32_t d = 0; d < 3; ++d) EXPECT_EQ(records[d].from_deme, d);
      ++migrations;
      for (const std::uint64_t count : handed) EXPECT_EQ(count, 10 * migrations);
    }
  }
  EXPECT_EQ(migrations, 20u);  // 600 / (3 demes x 10): the last barrier releases once all are told
  std::uint64_t waits = 0;
  for (const auto& stats : model.stats()) waits += stats.barrier_waits();
  EXPECT_GT(waits, 0u);
  EXPECT_TRUE(model.finished());
}

TEST(IslandModel, GenerationalDemesRunAndMigrate) {
  proto::JobSpec spec = job(2, generational_deme(10, 3, 0.8, 0.5, 0.5, 1), 400);
  set_migration(spec, proto::RING, 30, 2);
  IslandModel model(spec, kSchema);
  Driver(model, 6, 5).run();
  EXPECT_EQ(model.evaluations(), 400u);
  EXPECT_GT(model.stats()[0].migrations_out(), 0u);
}

TEST(IslandModel, StopEndsAskingButPendingTasksMayStillBeTold) {
  IslandModel model(job(2, steady_state_deme(4, 1, 1), 0), kSchema);
  const Task task = *model.ask_one();
  model.stop();
  EXPECT_FALSE(model.ask_one().has_value());
  EXPECT_TRUE(model.budget_spent());
  EXPECT_FALSE(model.finished());
  EXPECT_EQ(model.tell(task.id, 1.0), TellOutcome::kApplied);
  EXPECT_TRUE(model.finished());
}

void expect_identical_continuation(const proto::JobSpec& spec, std::size_t warmup,
                                   std::uint32_t shard = 0) {
  IslandModel original(spec, kSchema, shard);
  Driver first(original, 6, 7);
  for (std::size_t i = 0; i < warmup; ++i) ASSERT_TRUE(first.step());
  const proto::IslandModelSnapshot snapshot = original.snapshot();
  IslandModel restored = IslandModel::restore(spec, kSchema, snapshot, shard);
  EXPECT_EQ(restored.snapshot().SerializeAsString(), snapshot.SerializeAsString());
  // The coordinator re-issues pending() with the same ids after a restore.
  const std::vector<Task> pending = restored.pending();
  ASSERT_EQ(pending.size(), first.out().size());
  std::vector<Task> sorted_out = first.out();
  std::sort(sorted_out.begin(), sorted_out.end(),
            [](const Task& a, const Task& b) { return a.id < b.id; });
  for (std::size_t i = 0; i < pending.size(); ++i) {
    ASSERT_EQ(pending[i].id, sorted_out[i].id);
    ASSERT_EQ(pending[i].genome.SerializeAsString(), sorted_out[i].genome.SerializeAsString());
  }
  // Both continue with the same window contents and the same answering order.
  Driver a(original, 6, 99);
  Driver b(restored, 6, 99);
  a.out() = first.out();
  b.out() = first.out();
  std::vector<Task> asked_a;
  std::vector<Task> asked_b;
  for (;;) {
    const bool more_a = a.step(&asked_a);
    const bool more_b = b.step(&asked_b);
    ASSERT_EQ(more_a, more_b);
    if (!more_a) break;
  }
  ASSERT_EQ(asked_a.size(), asked_b.size());
  for (std::size_t i = 0; i < asked_a.size(); ++i) {
    ASSERT_EQ(asked_a[i].id, asked_b[i].id);
    ASSERT_EQ(asked_a[i].deme, asked_b[i].deme);
    ASSERT_EQ(asked_a[i].genome.SerializeAsString(), asked_b[i].genome.SerializeAsString());
  }
  EXPECT_EQ(original.snapshot().SerializeAsString(), restored.snapshot().SerializeAsString());
}

TEST(IslandModel, SnapshotRestoreContinuesIdenticallyAsync) {
  proto::JobSpec spec = job(3, steady_state_deme(10, 0.8, 0.5, 2), 700);
  set_migration(spec, proto::RANDOM_K, 15, 2);
  spec.mutable_migration()->set_selection(proto::SELECT_TOURNAMENT);
  spec.mutable_migration()->set_replacement(proto::REPLACE_RANDOM);
  expect_identical_continuation(spec, 250);
}

TEST(IslandModel, SnapshotRestoreContinuesIdenticallySync) {
  proto::JobSpec spec = job(4, steady_state_deme(8, 0.8, 0.5), 600);
  set_migration(spec, proto::TORUS, 12, 1, /*synchronous=*/true);
  expect_identical_continuation(spec, 137);
}

TEST(IslandModel, SnapshotRestoreContinuesIdenticallyGenerational) {
  proto::JobSpec spec = job(2, generational_deme(9, 3, 0.7, 0.5, 0.5, 2), 500);
  set_migration(spec, proto::FULLY_CONNECTED, 20, 2);
  spec.mutable_migration()->set_replacement(proto::REPLACE_TOURNAMENT_LOSER);
  expect_identical_continuation(spec, 111);
}

TEST(IslandModel, SameSeedSameRun) {
  proto::JobSpec spec = job(3, steady_state_deme(10, 0.8, 0.5), 300);
  set_migration(spec, proto::RING, 20, 2);
  IslandModel a(spec, kSchema);
  IslandModel b(spec, kSchema);
  Driver(a, 4, 1).run();
  Driver(b, 4, 1).run();
  EXPECT_EQ(a.snapshot().SerializeAsString(), b.snapshot().SerializeAsString());
  spec.set_seed(2);
  IslandModel c(spec, kSchema);
  Driver(c, 4, 1).run();
  EXPECT_NE(a.snapshot().SerializeAsString(), c.snapshot().SerializeAsString());
}

TEST(IslandModel, RestoreRejectsASnapshotOfAnotherShape) {
  IslandModel three(job(3, steady_state_deme(8, 1, 1), 0), kSchema);
  EXPECT_THAT(message_of([&] {
                IslandModel::restore(job(2, steady_state_deme(8, 1, 1), 0), kSchema,
                                     three.snapshot());
              }),
              StartsWith("snapshot: "));
}

TEST(IslandModel, ARunOnRastriginImprovesTheBest) {
  const proto::GenomeSchema schema = real_schema(5, -5.12, 5.12);
  proto::JobSpec spec = job(4, steady_state_deme(20, 0.8, 0.8, 2), 6000);
  set_migration(spec, proto::RING, 100, 2);
  IslandModel model(spec, schema);
  Driver driver(model, 8, 11, rastrigin);
  for (int i = 0; i < 80; ++i) driver.step();  // the initial populations
  const double initial_best = model.best()->second.fitness;
  driver.run();
  const double final_best = model.best()->second.fitness;
  EXPECT_GT(final_best, initial_best);
  EXPECT_GT(final_best, -5.0);  // well into the basin (random genomes score about -50 to -90)
  EXPECT_LT(initial_best, -15.0);
}

TEST(IslandModel, SpecErrorsNameTheField) {
  EXPECT_THAT(message_of([] { IslandModel(job(2, steady_state_deme(3, 1, 1), 0), kSchema); }),
              StartsWith("demes.size: "));
  proto::JobSpec spec = job(2, steady_state_deme(8, 1, 1), 0);
  set_migration(spec, proto::RING, 10, 9);
  EXPECT_THAT(message_of([&] { IslandModel(spec, kSchema); }), StartsWith("migration.count: "));
  spec = job(4, steady_state_deme(8, 1, 1), 0);
  set_migration(spec, proto::TORUS, 10, 1);
  spec.mutable_migration()->set_torus_rows(3);
  EXPECT_THAT(message_of([&] { IslandModel(spec, kSchema); }),
              StartsWith("migration.torus_rows: "));
  spec = job(2, steady_state_deme(8, 1, 1), 0);
  spec.mutable_demes()->mutable_variation()->mutable_vector()->set_gene_fraction(2);
  EXPECT_THAT(message_of([&] { IslandModel(spec, kSchema); }),
              StartsWith("demes.variation.vector.gene_fraction: "));
}

// ---- Coordinator shards (spec.sharding) ----

proto::JobSpec sharded(std::uint32_t demes, std::uint32_t shards, std::uint64_t budget) {
  proto::JobSpec spec = job(demes, steady_state_deme(8, 0.8, 0.5), budget);
  spec.mutable_sharding()->set_shards(shards);
  set_migration(spec, proto::RING, 8, 2);
  return spec;
}

TEST(IslandModelShards, BudgetsFollowTheDemesOwnedAndSumToTheJobBudget) {
  EXPECT_EQ(shard_budget(1000, 4, 0, 2), 500u);
  EXPECT_EQ(shard_budget(1000, 4, 1, 2), 500u);
  EXPECT_EQ(shard_budget(1000, 5, 0, 2), 600u);  // demes 0, 2, 4
  EXPECT_EQ(shard_budget(1000, 5, 1, 2), 400u);  // demes 1, 3
  EXPECT_EQ(shard_budget(0, 4, 1, 2), 0u);        // unlimited stays unlimited
  EXPECT_EQ(shard_budget(1000, 4, 0, 1), 1000u);
  for (const std::uint64_t budget : {1ull, 7ull, 999ull, 123457ull, ~0ull / 3}) {
    for (std::uint32_t demes = 1; demes <= 9; ++demes) {
      for (std::uint32_t shards = 1; shards <= demes; ++shards) {
        std::uint64_t total = 0;
        for (std::uint32_t k = 0; k < shards; ++k) total += shard_budget(budget, demes, k, shards);
        EXPECT_EQ(total, budget) << budget << " " << demes << " " << shards;
      }
    }
  }
}

TEST(IslandModelShards, AShardAsksOnlyItsOwnDemesAndHandsOutItsShare) {
  const proto::JobSpec spec = sharded(4, 2, 1000);
  IslandModel model(spec, kSchema, 1);
  EXPECT_FALSE(model.owns(0));
  EXPECT_TRUE(model.owns(1));
  EXPECT_FALSE(model.owns(2));
  EXPECT_TRUE(model.owns(3));
  EXPECT_EQ(model.deme_count(), 4u);
  std::vector<Task> asked;
  Driver driver(model, 5, 2);
  while (driver.step(&asked)) {
  }
  EXPECT_EQ(asked.size(), 500u);
  for (const Task& task : asked) ASSERT_EQ(task.deme % 2, 1u);
  EXPECT_EQ(model.evaluations(), 500u);
  const auto stats = model.stats();
  ASSERT_EQ(stats.size(), 2u);
  EXPECT_EQ(stats[0].deme(), 1u);
  EXPECT_EQ(stats[1].deme(), 3u);
  // Ring 1 -> 2 and 3 -> 0: every migration of shard 1 leaves the shard.
  EXPECT_EQ(driver.outbound(), stats[0].migrations_out() + stats[1].migrations_out());
  EXPECT_GT(driver.outbound(), 0u);
  EXPECT_TRUE(model.take_migrations().empty());
}

TEST(IslandModelShards, OwnedDemesStartAsTheyWouldUnsharded) {
  IslandModel whole(job(4, steady_state_deme(8, 0.8, 0.5), 0), kSchema);
  IslandModel shard(sharded(4, 2, 0), kSchema, 1);
  std::vector<std::string> from_whole;
  std::vector<std::string> from_shard;
  for (int i = 0; i < 32; ++i) {
    const Task task = *whole.ask_one();
    if (task.deme == 1) from_whole.push_back(task.genome.SerializeAsString());
  }
  for (int i = 0; i < 16; ++i) {
    const Task task = *shard.ask_one();
    if (task.deme == 1) from_shard.push_back(task.genome.SerializeAsString());
  }
  ASSERT_EQ(from_whole.size(), 8u);
  EXPECT_EQ(from_shard, from_whole);
}

TEST(IslandModelShards, MigrantsLeaveForTheOtherShardAndArriveThroughImmigrate) {
  const proto::JobSpec spec = sharded(2, 2, 0);
  IslandModel zero(spec, kSchema, 0);
  IslandModel one(spec, kSchema, 1);
  // Shard 1's deme 1 evaluates its initial population so that members may be replaced.
  for (int i = 0; i < 8; ++i) {
    const Task task = *one.ask_one();
    one.tell(task.id, -1e9);  // worse than any sphere value
  }
  EXPECT_EQ(one.take_outbound().size(), 1u);  // its own migration, 1 -> 0
  // Shard 0's deme 0: its 8th result is its migration, to deme 1 (shard 1's).
  std::vector<OutboundMigrants> outbound;
  double best = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < 8; ++i) {
    const Task task = *zero.ask_one();
    best = std::max(best, sphere(task.genome));
    zero.tell(task.id, sphere(task.genome));
    for (auto& batch : zero.take_outbound()) outbound.push_back(std::move(batch));
  }
  EXPECT_TRUE(zero.take_migrations().empty());  // recorded where they arrive
  ASSERT_EQ(outbound.size(), 1u);
  EXPECT_EQ(outbound[0].from_deme, 0u);
  EXPECT_EQ(outbound[0].to_deme, 1u);
  ASSERT_EQ(outbound[0].migrants.size(), 2u);
  EXPECT_EQ(outbound[0].migrants[0].fitness, best);  // SELECT_BEST
  EXPECT_EQ(outbound[0].evaluations, 8u);
  EXPECT_EQ(zero.stats()[0].migrations_out(), 1u);

  EXPECT_EQ(one.immigrate(0, 1, outbound[0].migrants), 2u);
  const auto records = one.take_migrations();
  ASSERT_EQ(records.size(), 1u);
  EXPECT_EQ(records[0].from_deme, 0u);
  EXPECT_EQ(records[0].to_deme, 1u);
  EXPECT_EQ(records[0].count, 2u);
  EXPECT_EQ(records[0].best_fitness, best);
  EXPECT_EQ(one.stats()[0].migrations_in(), 1u);
  EXPECT_EQ(one.stats()[0].best(), best);
  bool found = false;
  const proto::IslandModelSnapshot snapshot = one.snapshot();
  for (const auto& member : snapshot.demes(1).engine().steady_state().members()) {
    found |= member.genome().SerializeAsString() ==
             outbound[0].migrants[0].genome.SerializeAsString();
  }
  EXPECT_TRUE(found);
}

TEST(IslandModelShards, ImmigrateRefusesDemesItCannotTakeAndGenomesThatDoNotFit) {
  const proto::JobSpec spec = sharded(4, 2, 0);
  IslandModel one(spec, kSchema, 1);
  for (int i = 0; i < 16; ++i) one.tell(one.ask_one()->id, 0.0);
  one.take_outbound();
  IslandModel zero(spec, kSchema, 0);
  const Individual migrant{zero.ask_one()->genome, 1.0};
  EXPECT_THAT(message_of([&] { one.immigrate(0, 2, {migrant}); }),
              StartsWith("migrants for deme 2, which this shard does not own"));
  EXPECT_THAT(message_of([&] { one.immigrate(3, 1, {migrant}); }),
              StartsWith("migrants from deme 3, which is not another shard's"));
  Individual wrong = migrant;
  wrong.genome.mutable_real()->add_values(0.0);  // 5 genes for a 4-gene schema
  EXPECT_NE(message_of([&] { one.immigrate(0, 1, {wrong}); }), "(no InvalidInput)");
  EXPECT_EQ(one.stats()[0].migrations_in(), 0u);
  // A NaN fitness from the wire is stored as -inf, like a told one.
  EXPECT_EQ(one.immigrate(0, 1, {Individual{migrant.genome, std::nan("")}}), 1u);
}

TEST(IslandModelShards, ShardSnapshotRestoreContinuesIdentically) {
  proto::JobSpec spec = sharded(5, 2, 900);
  spec.mutable_demes()->mutable_engine()->mutable_steady_state()->set_in_flight(2);
  expect_identical_continuation(spec, 120, 0);
  expect_identical_continuation(spec, 77, 1);
}

TEST(IslandModelShards, RestoreRefusesAnotherShardsSnapshot) {
  const proto::JobSpec spec = sharded(4, 2, 0);
  IslandModel zero(spec, kSchema, 0);
  EXPECT_THAT(message_of([&] { IslandModel::restore(spec, kSchema, zero.snapshot(), 1); }),
              StartsWith("snapshot: deme 0 belongs to another shard"));
}

TEST(IslandModelShards, SpecErrorsNameTheField) {
  EXPECT_THAT(message_of([] { IslandModel(sharded(2, 3, 0), kSchema); }),
              StartsWith("sharding.shards: 3 shards for 2 demes"));
  proto::JobSpec spec = sharded(4, 2, 0);
  spec.mutable_migration()->set_synchronous(true);
  EXPECT_THAT(message_of([&] { IslandModel(spec, kSchema); }),
              StartsWith("sharding.shards: synchronous migration"));
  EXPECT_EQ(message_of([] { IslandModel(sharded(2, 0, 0), kSchema); }),
            "sharding.shards: 0 is outside [1, 4294967295] (leave it unset for one coordinator)");
}

}  // namespace
}  // namespace evo::algorithms
