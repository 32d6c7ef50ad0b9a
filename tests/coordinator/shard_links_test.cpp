// ShardLinks: batch numbering, the checks of received batches, applying them once and in
// sequence per link, settling, and the checkpointed state.
#include "coordinator/shard_links.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "algorithms/island_model.hpp"
#include "tests/algorithms/test_support.hpp"

namespace evo::coordinator {
namespace {

using algorithms::IslandModel;
using algorithms::testing::real_genome;
using algorithms::testing::real_schema;
using algorithms::testing::sphere;
using algorithms::testing::steady_state_deme;

const proto::GenomeSchema kSchema = real_schema(2, -5, 5);

// Four demes in a ring, two shards: shard 0 owns demes 0 and 2, shard 1 demes 1 and 3.
proto::JobSpec sharded_job() {
  proto::JobSpec spec;
  spec.set_name("ring");
  *spec.mutable_demes() = steady_state_deme(4, 1.0, 1.0);
  spec.mutable_demes()->set_count(4);
  spec.mutable_budget()->set_evaluations(400);
  spec.mutable_sharding()->set_shards(2);
  spec.mutable_migration()->set_topology(proto::RING);
  spec.mutable_migration()->set_interval(8);
  spec.mutable_migration()->set_count(1);
  spec.set_seed(3);
  return spec;
}

// Evaluates the first `n` tasks of `model` (its demes can then take migrants).
void evaluate(IslandModel& model, int n) {
  for (int i = 0; i < n; ++i) {
    const auto task = model.ask_one();
    ASSERT_TRUE(task);
    model.tell(task->id, sphere(task->genome));
  }
}

// A batch of shard 1's deme 1 for shard 0's deme 2.
proto::MigrantBatch batch_from_1(std::uint64_t sequence, int migrants = 1) {
  proto::MigrantBatch batch;
  batch.set_job("ring");
  batch.set_from_shard(1);
  batch.set_from_deme(1);
  batch.set_to_deme(2);
  batch.set_sequence(sequence);
  for (int i = 0; i < migrants; ++i) {
    *batch.add_genomes() = real_genome({0.5, 0.5});
    batch.add_fitness(-0.5);
  }
  return batch;
}

TEST(ShardLinks, NumbersBatchesPerLinkAndCountsThemPerShard) {
  ShardLinks links("ring", 0, 2);
  algorithms::OutboundMigrants out;
  out.from_deme = 0;
  out.to_deme = 1;
  out.evaluations = 40;
  out.migrants.push_back({real_genome({1, 2}), -5.0});
  const proto::MigrantBatch first = links.send(out);
  EXPECT_EQ(first.job(), "ring");
  EXPECT_EQ(first.from_shard(), 0u);
  EXPECT_EQ(first.from_deme(), 0u);
  EXPECT_EQ(first.to_deme(), 1u);
  EXPECT_EQ(first.sequence(), 1u);
  EXPECT_EQ(first.evaluations(), 40u);
  ASSERT_EQ(first.genomes_size(), 1);
  EXPECT_EQ(first.fitness(0), -5.0);
  EXPECT_EQ(links.send(out).sequence(), 2u);
  out.from_deme = 2;
  out.to_deme = 3;
  EXPECT_EQ(links.send(out).sequence(), 1u);  // another link
  EXPECT_EQ(links.sent_per_shard(), (std::vector<std::uint64_t>{0, 3}));
  EXPECT_EQ(links.sent(), 3u);
  EXPECT_EQ(ShardLinks::link_key(2, 3), (std::uint64_t{2} << 32) | 3);
}

TEST(ShardLinks, TakesOnlyBatchesThatCanBeForThisShard) {
  const proto::JobSpec spec = sharded_job();
  IslandModel model(spec, kSchema, 0);
  ShardLinks links("ring", 0, 2);
  std::string why;
  EXPECT_EQ(links.take(batch_from_1(1), "ring", model, &why), ShardLinks::Taken::kWaiting);
  EXPECT_EQ(links.take(batch_from_1(1), "other", model, &why), ShardLinks::Taken::kForeign);
  proto::MigrantBatch own = batch_from_1(1);
  own.set_from_shard(0);
  EXPECT_EQ(links.take(own, "ring", model, &why), ShardLinks::Taken::kIgnored);
  proto::MigrantBatch elsewhere = batch_from_1(1);
  elsewhere.set_to_deme(3);
  EXPECT_EQ(links.take(elsewhere, "ring", model, &why), ShardLinks::Taken::kIgnored);
  proto::MigrantBatch other_link = batch_from_1(1);
  other_link.set_from_deme(3);  // shard 1's other deme
  EXPECT_EQ(links.take(other_link, "ring", model, &why), ShardLinks::Taken::kWaiting);
  proto::MigrantBatch impossible = batch_from_1(1);
  impossible.set_from_deme(2);  // shard 0's own deme
  EXPECT_EQ(links.take(impossible, "ring", model, &why), ShardLinks::Taken::kRejected);
  EXPECT_NE(why.find("cannot be"), std::string::npos) << why;
  impossible.set_from_deme(9);  // no such deme
  EXPECT_EQ(links.take(impossible, "ring", model, &why), ShardLinks::Taken::kRejected);
  proto::MigrantBatch uneven = batch_from_1(1);
  uneven.add_fitness(1.0);
  EXPECT_EQ(links.take(uneven, "ring", model, &why), ShardLinks::Taken::kRejected);
  EXPECT_NE(why.find("1 genomes and 2 fitnesses"), std::string::npos) << why;
  EXPECT_EQ(links.take(batch_from_1(0), "ring", model, &why), ShardLinks::Taken::kRejected);
  EXPECT_EQ(links.rejected(), 4u);
  links.reject();
  EXPECT_EQ(links.rejected(), 5u);
  EXPECT_EQ(links.waiting(), 2u);
}

TEST(ShardLinks, AppliesEachBatchOnceInSequenceAndCountsGapsAsLost) {
  const proto::JobSpec spec = sharded_job();
  IslandModel model(spec, kSchema, 0);
  ShardLinks links("ring", 0, 2);
  std::string why;
  std::vector<std::string> misfits;
  links.take(batch_from_1(1), "ring", model, &why);
  links.apply_waiting(model, &misfits);  // nothing evaluated yet: the batch waits
  EXPECT_EQ(links.waiting(), 1u);
  EXPECT_EQ(links.received(), 0u);
  evaluate(model, 8);
  links.take(batch_from_1(2), "ring", model, &why);
  links.take(batch_from_1(1), "ring", model, &why);  // a replay
  links.take(batch_from_1(5), "ring", model, &why);  // 3 and 4 never came
  links.apply_waiting(model, &misfits);
  EXPECT_TRUE(misfits.empty());
  EXPECT_EQ(links.waiting(), 0u);
  EXPECT_EQ(links.received(), 3u);
  EXPECT_EQ(links.duplicates(), 1u);
  EXPECT_EQ(links.lost(), 2u);
  EXPECT_EQ(links.migrants_in(), 3u);
  EXPECT_FALSE(model.take_migrations().empty());  // recorded as migrations of the model
}

TEST(ShardLinks, DropsABatchWhoseMigrantsDoNotFit) {
  const proto::JobSpec spec = sharded_job();
  IslandModel model(spec, kSchema, 0);
  evaluate(model, 8);
  ShardLinks links("ring", 0, 2);
  std::string why;
  proto::MigrantBatch wrong = batch_from_1(1);
  *wrong.mutable_genomes(0) = real_genome({1, 2, 3});  // three genes, the schema has two
  ASSERT_EQ(links.take(wrong, "ring", model, &why), ShardLinks::Taken::kWaiting);
  std::vector<std::string> misfits;
  links.apply_waiting(model, &misfits);
  ASSERT_EQ(misfits.size(), 1u);
  EXPECT_NE(misfits[0].find("do not fit"), std::string::npos) << misfits[0];
  EXPECT_EQ(links.rejected(), 1u);
  EXPECT_EQ(links.waiting(), 0u);
  links.take(batch_from_1(2), "ring", model, &why);  // the link goes on
  links.apply_waiting(model, &misfits);
  EXPECT_EQ(links.received(), 1u);
  EXPECT_EQ(links.lost(), 1u);
}

TEST(ShardLinks, SettlesWhenEverySiblingIsOverAndItsBatchesAreApplied) {
  const proto::JobSpec spec = sharded_job();
  IslandModel model(spec, kSchema, 0);
  evaluate(model, 8);
  ShardLinks links("ring", 0, 2);
  EXPECT_TRUE(links.finish(12.0));
  EXPECT_FALSE(links.finish(13.0));
  EXPECT_TRUE(links.finished());
  EXPECT_EQ(links.finished_at(), 12.0);
  EXPECT_EQ(links.waiting_for(), "shard 1 (still running)");
  proto::JobStatus sibling;
  sibling.set_state(proto::JobStatus::RUNNING);
  links.note_sibling(1, sibling);
  EXPECT_EQ(links.waiting_for(), "shard 1 (still running)");
  sibling.set_shard_finished(true);
  sibling.add_migrant_batches_sent(2);  // to shard 0
  sibling.add_migrant_batches_sent(0);
  links.note_sibling(1, sibling);
  EXPECT_EQ(links.waiting_for(), "shard 1 (0 of 2 batches)");
  std::string why;
  std::vector<std::string> misfits;
  links.take(batch_from_1(1), "ring", model, &why);
  links.take(batch_from_1(2), "ring", model, &why);
  links.apply_waiting(model, &misfits);
  EXPECT_EQ(links.waiting_for(), "");
  links.note_sibling(0, proto::JobStatus());  // itself: ignored
  links.note_sibling(7, proto::JobStatus());  // no such shard: ignored
  EXPECT_EQ(links.waiting_for(), "");
}

TEST(ShardLinks, CheckpointsLinksAndCountsAndRestoresThem) {
  const proto::JobSpec spec = sharded_job();
  IslandModel model(spec, kSchema, 0);
  evaluate(model, 8);
  ShardLinks links("ring", 0, 2);
  algorithms::OutboundMigrants out;
  out.from_deme = 0;
  out.to_deme = 1;
  out.migrants.push_back({real_genome({1, 2}), -5.0});
  links.send(out);
  links.send(out);
  std::string why;
  std::vector<std::string> misfits;
  links.take(batch_from_1(1), "ring", model, &why);
  links.apply_waiting(model, &misfits);
  proto::Checkpoint checkpoint;
  links.save(checkpoint);
  ASSERT_EQ(checkpoint.migrant_links_size(), 2);
  EXPECT_EQ(checkpoint.migrant_batches_sent_size(), 2);
  EXPECT_EQ(checkpoint.migrant_batches_received_size(), 2);

  ShardLinks restored("ring", 0, 2);
  restored.restore(checkpoint);
  EXPECT_EQ(restored.sent_per_shard(), links.sent_per_shard());
  EXPECT_EQ(restored.received(), 1u);
  EXPECT_EQ(restored.send(out).sequence(), 3u);         // numbering goes on
  restored.take(batch_from_1(1), "ring", model, &why);  // applied before the checkpoint
  restored.apply_waiting(model, &misfits);
  EXPECT_EQ(restored.duplicates(), 1u);
  proto::Checkpoint again;
  links.save(again);
  EXPECT_EQ(again.SerializeAsString(), checkpoint.SerializeAsString());

  ShardLinks unsharded("solo", 0, 1);
  proto::Checkpoint solo;
  unsharded.save(solo);
  EXPECT_EQ(solo.migrant_links_size(), 0);
  EXPECT_EQ(solo.migrant_batches_sent_size(), 1);  // one (empty) count per shard
  EXPECT_EQ(solo.migrant_batches_received_size(), 1);
  checkpoint.add_migrant_batches_sent(9);  // more shards than the job has: ignored
  ShardLinks tolerant("ring", 0, 2);
  tolerant.restore(checkpoint);
  EXPECT_EQ(tolerant.sent_per_shard().size(), 2u);
}

}  // namespace
}  // namespace evo::coordinator
