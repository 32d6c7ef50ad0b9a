// The gait walks' checkpoints and walk cache (sim/problems/detail/gait_walk.hpp): a walk
// resumed from a cached checkpoint is the walk from the start, bit for bit.
#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "algorithms/representation.hpp"
#include "algorithms/rng.hpp"
#include "tests/sim/problems/typed_spec.hpp"
#include "sim/problems/builtin.hpp"
#include "sim/problems/detail/gait_problem.hpp"
#include "sim/robots/biped.hpp"
#include "sim/robots/kondo17.hpp"

namespace evo::sim {
namespace {

std::unique_ptr<const algorithms::Problem> gait_problem(int walk_cache) {
  return builtin_problems().make(
      typed_spec("gait.kondo17", "walk_cache: " + std::to_string(walk_cache)));
}

// Children of children of the standard gait, as a run makes them: most share a prefix of
// their walk with an earlier one.
std::vector<proto::Genome> lineage(const algorithms::Problem& problem, int count) {
  const proto::GenomeSchema schema = problem.schema();
  const auto representation = algorithms::make_representation(schema, {});
  algorithms::Rng rng(11);
  std::vector<proto::Genome> genomes;
  proto::Genome seed;
  *seed.mutable_gait() = kondo17::standard_gait();
  genomes.push_back(seed);
  while (static_cast<int>(genomes.size()) < count) {
    proto::Genome child = genomes[rng.uniform_int(0, static_cast<int>(genomes.size()) - 1)];
    representation->mutate(child, rng);
    genomes.push_back(child);
  }
  return genomes;
}

TEST(GaitWalkCache, AWalkResumedFromACheckpointScoresAsTheWalkFromTheStart) {
  const auto cached = gait_problem(2048);
  const auto uncached = gait_problem(0);
  const auto& counted = dynamic_cast<const detail::GaitKondo17Problem&>(*cached);
  EXPECT_EQ(counted.t_sg(), dynamic_cast<const detail::GaitKondo17Problem&>(*uncached).t_sg());
  const std::vector<proto::Genome> genomes = lineage(*cached, 12);
  for (std::size_t i = 0; i < genomes.size(); ++i) {
    const algorithms::Evaluation a = cached->evaluate(genomes[i], 3);
    const algorithms::Evaluation b = uncached->evaluate(genomes[i], 3);
    EXPECT_EQ(a.fitness, b.fitness) << "genome " << i;
    EXPECT_EQ(a.measures, b.measures) << "genome " << i;
  }
  const detail::GaitWalkCache::Counts counts = counted.walk_cache_counts();
  // The standard gait (T_SG) and 12 evaluations; the repeated standard gait resumes at the
  // end of its first cycle, and most children somewhere in it.
  EXPECT_EQ(counts.walks, 13u);
  EXPECT_GE(counts.resumed, 8u);
  EXPECT_GT(counts.skipped_steps, counts.steps / 50);
  EXPECT_EQ(dynamic_cast<const detail::GaitKondo17Problem&>(*uncached).walk_cache_counts().resumed,
            0u);
}

TEST(GaitWalkCache, KeepsAtMostItsCapacityAndFindsOnlyWhatItKept) {
  detail::GaitWalkCache cache(2);
  detail::GaitWalkCache::Checkpoint checkpoint;
  checkpoint.max_lateral = 1.0;
  cache.insert({1, 10}, checkpoint);
  checkpoint.max_lateral = 2.0;
  cache.insert({2, 20}, checkpoint);
  detail::GaitWalkCache::Checkpoint found;
  EXPECT_FALSE(cache.find({2, 21}, found));  // the second hash must match too
  ASSERT_TRUE(cache.find({1, 10}, found));  // now the most recently used
  EXPECT_EQ(found.max_lateral, 1.0);
  checkpoint.max_lateral = 3.0;
  cache.insert({3, 30}, checkpoint);  // drops {2, 20}, the least recently used
  EXPECT_EQ(cache.size(), 2u);
  EXPECT_FALSE(cache.find({2, 20}, found));
  ASSERT_TRUE(cache.find({3, 30}, found));
  EXPECT_EQ(found.max_lateral, 3.0);
  ASSERT_TRUE(cache.find({1, 10}, found));
  EXPECT_EQ(found.max_lateral, 1.0);
  detail::GaitWalkCache none(0);
  none.insert({1, 10}, checkpoint);
  EXPECT_EQ(none.size(), 0u);
  EXPECT_FALSE(none.find({1, 10}, found));
}

}  // namespace
}  // namespace evo::sim
