// ResultReuse (dispatch.reuse_identical in the coordinator): answers, kept keys, canonical
// forms, failed results, and the checkpointed cache.
#include "coordinator/result_reuse.hpp"

#include <gtest/gtest.h>

#include <string>

#include "algorithms/contracts.hpp"

namespace evo::coordinator {
namespace {

// A problem whose canonical form drops every gene after the first; a genome with a negative
// first gene does not fit it.
class FirstGeneProblem : public algorithms::Problem {
 public:
  std::string name() const override { return "test.first_gene"; }
  proto::GenomeSchema schema() const override { return {}; }
  algorithms::Evaluation evaluate(const proto::Genome&, std::uint64_t) const override { return {}; }
  bool canonical(const proto::Genome& genome, proto::Genome& out) const override {
    if (genome.real().values(0) < 0) throw InvalidInput("negative first gene");
    out.mutable_real()->add_values(genome.real().values(0));
    return true;
  }
};

algorithms::Task task(std::uint64_t id, std::initializer_list<double> genes) {
  algorithms::Task t;
  t.id = id;
  for (const double g : genes) t.genome.mutable_real()->add_values(g);
  return t;
}

// Reuse on, with `capacity` recent genomes (0: unset, the default).
proto::DispatchSpec reuse_on(std::uint32_t capacity = 0) {
  proto::DispatchSpec dispatch;
  dispatch.set_reuse_identical(true);
  if (capacity > 0) dispatch.set_reuse_capacity(capacity);
  return dispatch;
}

TEST(ResultReuse, OffAnswersAndKeepsNothing) {
  const FirstGeneProblem problem;
  ResultReuse reuse(proto::DispatchSpec(), problem);
  EXPECT_FALSE(reuse.on());
  EXPECT_FALSE(reuse.answer(task(1, {1, 2})));
  reuse.track(task(2, {1, 2}));
  EXPECT_EQ(reuse.tracked(), 0u);
  reuse.on_result(1, 5.0, false);
  EXPECT_EQ(reuse.size(), 0u);
  proto::Checkpoint checkpoint;
  reuse.save(checkpoint);
  EXPECT_FALSE(checkpoint.has_reuse());
}

TEST(ResultReuse, AnswersAGenomeWhoseCanonicalFormWasEvaluated) {
  const FirstGeneProblem problem;
  ResultReuse reuse(reuse_on(), problem);
  ASSERT_TRUE(reuse.on());
  EXPECT_FALSE(reuse.answer(task(1, {1, 2})));  // unknown: its key is kept
  EXPECT_EQ(reuse.tracked(), 1u);
  reuse.on_result(1, -3.5, false);
  EXPECT_EQ(reuse.tracked(), 0u);
  EXPECT_EQ(reuse.size(), 1u);
  EXPECT_EQ(reuse.answer(task(2, {1, 9})), -3.5);  // the same first gene
  EXPECT_EQ(reuse.tracked(), 0u);                  // answered: nothing to keep
  EXPECT_FALSE(reuse.answer(task(3, {2, 2})));
}

TEST(ResultReuse, AFailedEvaluationIsNotRecorded) {
  const FirstGeneProblem problem;
  ResultReuse reuse(reuse_on(), problem);
  EXPECT_FALSE(reuse.answer(task(1, {1})));
  reuse.on_result(1, -1e300, true);
  EXPECT_EQ(reuse.size(), 0u);
  EXPECT_EQ(reuse.tracked(), 0u);
  EXPECT_FALSE(reuse.answer(task(2, {1})));
  reuse.forget(2);  // failed in every attempt
  EXPECT_EQ(reuse.tracked(), 0u);
  reuse.on_result(2, 4.0, false);  // nothing kept for it any more
  EXPECT_EQ(reuse.size(), 0u);
}

TEST(ResultReuse, AGenomeThatDoesNotFitIsKeyedAsItIs) {
  const FirstGeneProblem problem;
  ResultReuse reuse(reuse_on(), problem);
  EXPECT_EQ(reuse.key_of(task(1, {-1, 2}).genome), ResultCache::key_of(task(1, {-1, 2}).genome));
  EXPECT_EQ(reuse.key_of(task(1, {1, 2}).genome), ResultCache::key_of(task(1, {1}).genome));
}

TEST(ResultReuse, TracksReQueuedTasksByTheirGenomeAsItIs) {
  const FirstGeneProblem problem;
  ResultReuse reuse(reuse_on(), problem);
  reuse.track(task(7, {1, 2}));
  reuse.on_result(7, 2.0, false);
  EXPECT_FALSE(reuse.answer(task(8, {1, 3})));  // canonical key {1}: not what was recorded
  EXPECT_EQ(reuse.answer(task(9, {-1, 0})), std::nullopt);
  ResultReuse exact(reuse_on(), problem);
  exact.track(task(7, {1}));
  exact.on_result(7, 2.0, false);
  EXPECT_EQ(exact.answer(task(8, {1, 3})), 2.0);  // {1} is its own canonical form
}

TEST(ResultReuse, TheCacheGoesThroughACheckpoint) {
  const FirstGeneProblem problem;
  ResultReuse reuse(reuse_on(4), problem);
  for (std::uint64_t id = 1; id <= 3; ++id) {
    reuse.answer(task(id, {static_cast<double>(id)}));
    reuse.on_result(id, 10.0 * static_cast<double>(id), false);
  }
  proto::Checkpoint checkpoint;
  reuse.save(checkpoint);
  ResultReuse resumed(reuse_on(4), problem);
  resumed.restore(checkpoint);
  EXPECT_EQ(resumed.size(), 3u);
  EXPECT_EQ(resumed.answer(task(10, {2, 5})), 20.0);
  ResultReuse off(proto::DispatchSpec(), problem);
  off.restore(checkpoint);
  EXPECT_EQ(off.size(), 0u);
}

}  // namespace
}  // namespace evo::coordinator
