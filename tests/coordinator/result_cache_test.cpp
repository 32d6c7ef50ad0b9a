// ResultCache (dispatch.reuse_identical): content keys, lookups and the FIFO bound.
#include "coordinator/result_cache.hpp"

#include <gmock/gmock.h>
#include <google/protobuf/text_format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>
#include <utility>

#include "algorithms/contracts.hpp"
#include "algorithms/rng.hpp"

namespace evo::coordinator {
namespace {

proto::Genome real_genome(std::initializer_list<double> genes) {
  proto::Genome genome;
  for (const double g : genes) genome.mutable_real()->add_values(g);
  return genome;
}

TEST(ResultCache, GenomesWithEqualFieldsHaveOneKeyHoweverTheyWereBuilt) {
  const proto::Genome built = real_genome({1.5, -2.0, 0.25});
  proto::Genome parsed;
  ASSERT_TRUE(google::protobuf::TextFormat::ParseFromString(
      "real { values: 1.5 values: -2 values: 0.25 }", &parsed));
  proto::Genome copied;
  copied = built;
  EXPECT_EQ(ResultCache::key_of(built), ResultCache::key_of(parsed));
  EXPECT_EQ(ResultCache::key_of(built), ResultCache::key_of(copied));
}

TEST(ResultCache, AnyChangedGeneGivesAnotherKey) {
  algorithms::Rng rng(3);
  std::set<std::pair<std::uint64_t, std::uint64_t>> a_and_b;
  std::set<std::uint64_t> a_only;
  std::set<std::uint64_t> b_only;
  const int n = 20000;
  proto::Genome genome = real_genome({0.0, 0.0, 0.0, 0.0});
  for (int i = 0; i < n; ++i) {
    // Neighbours differ in one gene by a small step, as a creep mutation makes them.
    genome.mutable_real()->set_values(i % 4,
                                      genome.real().values(i % 4) + 0.125 * (1 + rng.below(3)));
    const ResultCache::Key key = ResultCache::key_of(genome);
    a_and_b.insert({key.a, key.b});
    a_only.insert(key.a);
    b_only.insert(key.b);
  }
  EXPECT_EQ(a_and_b.size(), static_cast<std::size_t>(n));
  // Each half is a good hash on its own: no collisions among 20 000 neighbours either.
  EXPECT_EQ(a_only.size(), static_cast<std::size_t>(n));
  EXPECT_EQ(b_only.size(), static_cast<std::size_t>(n));
  // A gait genome and a real genome with the same numbers are different genomes.
  proto::Genome gait;
  gait.mutable_gait()->add_states()->add_angles(1);
  proto::Genome real = real_genome({1.0});
  EXPECT_FALSE(ResultCache::key_of(gait) == ResultCache::key_of(real));
}

TEST(ResultCache, FindsWhatWasInsertedAndForgetsTheOldestBeyondItsCapacity) {
  ResultCache cache(3);
  const auto key = [](double g) { return ResultCache::key_of(real_genome({g})); };
  EXPECT_FALSE(cache.find(key(1)).has_value());
  cache.insert(key(1), 10.0);
  cache.insert(key(2), 20.0);
  cache.insert(key(3), 30.0);
  ASSERT_TRUE(cache.find(key(1)).has_value());
  EXPECT_EQ(*cache.find(key(1)), 10.0);
  EXPECT_EQ(cache.size(), 3u);
  cache.insert(key(4), 40.0);  // drops key 1, the oldest
  EXPECT_EQ(cache.size(), 3u);
  EXPECT_FALSE(cache.find(key(1)).has_value());
  EXPECT_EQ(*cache.find(key(2)), 20.0);
  EXPECT_EQ(*cache.find(key(4)), 40.0);
}

TEST(ResultCache, InsertingAKeyAgainReplacesItsFitnessAndKeepsItsPlace) {
  ResultCache cache(2);
  const auto key = [](double g) { return ResultCache::key_of(real_genome({g})); };
  cache.insert(key(1), 1.0);
  cache.insert(key(2), 2.0);
  cache.insert(key(1), -1.0);
  EXPECT_EQ(cache.size(), 2u);
  EXPECT_EQ(*cache.find(key(1)), -1.0);
  cache.insert(key(3), 3.0);  // key 1 is still the oldest
  EXPECT_FALSE(cache.find(key(1)).has_value());
  EXPECT_EQ(*cache.find(key(2)), 2.0);
}

TEST(ResultCache, ARestoredCacheHoldsTheSameResultsAndForgetsInTheSameOrder) {
  ResultCache cache(3);
  const auto key = [](double g) { return ResultCache::key_of(real_genome({g})); };
  cache.insert(key(1), 10.0);
  cache.insert(key(2), 20.0);
  cache.insert(key(3), 30.0);
  cache.insert(key(1), 11.0);  // replaced, still the oldest
  proto::ReuseCacheState state;
  cache.save(state);
  ASSERT_EQ(state.fitness_size(), 3);
  EXPECT_EQ(state.fitness(0), 11.0);
  EXPECT_EQ(state.key_a(2), key(3).a);
  EXPECT_EQ(state.key_b(2), key(3).b);

  ResultCache restored(3);
  restored.insert(key(9), 90.0);  // replaced by the restore
  restored.restore(state);
  EXPECT_EQ(restored.size(), 3u);
  EXPECT_FALSE(restored.find(key(9)).has_value());
  EXPECT_EQ(*restored.find(key(1)), 11.0);
  EXPECT_EQ(*restored.find(key(3)), 30.0);
  restored.insert(key(4), 40.0);  // key 1 goes first, as it would have in `cache`
  EXPECT_FALSE(restored.find(key(1)).has_value());
  EXPECT_EQ(*restored.find(key(2)), 20.0);

  // A smaller capacity keeps the newest entries.
  ResultCache small(2);
  small.restore(state);
  EXPECT_EQ(small.size(), 2u);
  EXPECT_FALSE(small.find(key(1)).has_value());
  EXPECT_EQ(*small.find(key(2)), 20.0);
}

TEST(ResultCache, AMalformedSavedCacheIsRejectedNamingTheField) {
  ResultCache cache(4);
  proto::ReuseCacheState uneven;
  uneven.add_key_a(1);
  uneven.add_key_b(2);
  try {
    cache.restore(uneven);
    ADD_FAILURE() << "lists of different lengths were accepted";
  } catch (const InvalidInput& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("fitness entries"));
  }
  uneven.add_fitness(std::nan(""));
  try {
    cache.restore(uneven);
    ADD_FAILURE() << "a NaN fitness was accepted";
  } catch (const InvalidInput& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("reuse.fitness[0]: not a number"));
  }
  EXPECT_EQ(cache.size(), 0u);
  // An invalid result is recorded as -inf, and restored as such.
  uneven.set_fitness(0, -std::numeric_limits<double>::infinity());
  cache.restore(uneven);
  EXPECT_EQ(cache.size(), 1u);
}

TEST(ResultCacheDeathTest, ZeroCapacityIsAProgrammerError) {
  EXPECT_DEATH(ResultCache(0), "capacity > 0");
}

}  // namespace
}  // namespace evo::coordinator
