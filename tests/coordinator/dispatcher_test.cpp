#include "coordinator/dispatcher.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "algorithms/island_model.hpp"

namespace evo::coordinator {
namespace {

constexpr double kLease = 10.0;

algorithms::Task make_task(std::uint64_t id, std::uint32_t deme = 0) {
  algorithms::Task task;
  task.id = id;
  task.deme = deme;
  task.genome.mutable_real()->add_values(static_cast<double>(id));
  return task;
}

// The ids next_queued hands out until the queue is empty.
std::vector<std::uint64_t> drain(Dispatcher& dispatcher) {
  std::vector<std::uint64_t> ids;
  while (const std::optional<std::uint64_t> id = dispatcher.next_queued()) ids.push_back(*id);
  return ids;
}

const std::set<std::uint64_t>& leases_of(const Dispatcher& dispatcher, const std::string& worker) {
  return dispatcher.workers().at(worker).leased;
}

TEST(Dispatcher, WithCapacityFollowsEveryLeaseWindowAndRelease) {
  Dispatcher dispatcher(kLease, 3);
  using Names = std::set<std::string>;
  dispatcher.on_request("b", 1, 1, 0.0);
  dispatcher.on_request("a", 1, 2, 0.0);
  EXPECT_EQ(dispatcher.with_capacity(), (Names{"a", "b"}));
  for (std::uint64_t id = 1; id <= 4; ++id) dispatcher.add(make_task(id));
  dispatcher.lease(1, "b", 0.0);                    // b's window of 1 is full
  EXPECT_EQ(dispatcher.with_capacity(), (Names{"a"}));
  dispatcher.lease(2, "a", 0.0);
  dispatcher.lease(3, "a", 0.0);                    // a is full too
  EXPECT_TRUE(dispatcher.with_capacity().empty());
  dispatcher.complete(2, "a");                      // a result frees a slot
  EXPECT_EQ(dispatcher.with_capacity(), (Names{"a"}));
  dispatcher.on_request("b", 1, 3, 1.0);            // a wider window frees b
  EXPECT_EQ(dispatcher.with_capacity(), (Names{"a", "b"}));
  dispatcher.lease(4, "a", 1.0);
  EXPECT_EQ(dispatcher.with_capacity(), (Names{"b"}));
  std::size_t requeued = 0;
  dispatcher.expire(1.0 + 3 * kLease, &requeued);   // every lease expires: both have room
  EXPECT_EQ(requeued, 3u);
  EXPECT_EQ(dispatcher.with_capacity(), (Names{"a", "b"}));
  dispatcher.release_worker("a");
  EXPECT_EQ(dispatcher.with_capacity(), (Names{"b"}));
  for (const auto& name : dispatcher.with_capacity()) EXPECT_TRUE(dispatcher.has_capacity(name));
}

TEST(Dispatcher, QueuedTaskIsLeasedToOneWorkerOnly) {
  Dispatcher dispatcher(kLease, 3);
  dispatcher.on_request("a", 1, 2, 0.0);
  dispatcher.on_request("b", 1, 2, 0.0);
  dispatcher.enqueue(make_task(7, 2));

  const std::optional<std::uint64_t> id = dispatcher.next_queued();
  ASSERT_EQ(id, std::optional<std::uint64_t>(7));
  const Dispatcher::Entry& entry = dispatcher.lease(*id, "a", 1.5);
  EXPECT_EQ(entry.worker, "a");
  EXPECT_EQ(entry.task.id, 7u);
  EXPECT_EQ(entry.task.deme, 2u);
  EXPECT_DOUBLE_EQ(entry.deadline, 1.5 + kLease);
  EXPECT_EQ(entry.attempt, 0u);

  // Nothing is left to offer "b": the task is not queued a second time.
  EXPECT_EQ(dispatcher.next_queued(), std::nullopt);
  EXPECT_EQ(leases_of(dispatcher, "a"), std::set<std::uint64_t>({7}));
  EXPECT_TRUE(leases_of(dispatcher, "b").empty());
  EXPECT_EQ(dispatcher.outstanding(), 1u);
  EXPECT_EQ(dispatcher.queued(), 0u);
}

TEST(Dispatcher, CapacityIsTheWindow) {
  Dispatcher dispatcher(kLease, 3);
  EXPECT_FALSE(dispatcher.has_capacity("a"));  // unknown worker
  dispatcher.on_request("a", 1, 2, 0.0);
  for (std::uint64_t id = 1; id <= 3; ++id) dispatcher.add(make_task(id));

  EXPECT_TRUE(dispatcher.has_capacity("a"));
  dispatcher.lease(1, "a", 0.0);
  EXPECT_TRUE(dispatcher.has_capacity("a"));
  dispatcher.lease(2, "a", 0.0);
  EXPECT_FALSE(dispatcher.has_capacity("a"));

  ASSERT_TRUE(dispatcher.complete(1, "a").has_value());
  EXPECT_TRUE(dispatcher.has_capacity("a"));

  // A new request with a larger window (same incarnation) widens it and keeps the leases.
  dispatcher.lease(3, "a", 0.0);
  EXPECT_FALSE(dispatcher.has_capacity("a"));
  EXPECT_EQ(dispatcher.on_request("a", 1, 3, 1.0), 0u);
  EXPECT_TRUE(dispatcher.has_capacity("a"));
  EXPECT_EQ(leases_of(dispatcher, "a"), std::set<std::uint64_t>({2, 3}));
}

TEST(HoldingCap, IsTheRunningTaskPlusTheQueuedWorkAtTheMeanCost) {
  EXPECT_EQ(holding_cap(0.5, 0.05), 1u);     // a half-second walk: hold only the one it runs
  EXPECT_EQ(holding_cap(0.05, 0.05), 2u);
  EXPECT_EQ(holding_cap(0.016, 0.05), 4u);   // 1 + floor(3.1)
  EXPECT_EQ(holding_cap(0.00625, 0.05), 8u); // 1 + 7 or 1 + 8, as rounding goes: 8
  EXPECT_EQ(holding_cap(0.004, 0.05), 8u);   // 13, down to a power of two
  EXPECT_EQ(holding_cap(0.001, 0.05), 32u);  // 51, down to a power of two
  EXPECT_EQ(holding_cap(1e-9, 0.05), 4096u); // at most 4096, as the window
  EXPECT_EQ(holding_cap(0.5, 0.0), 1u);      // no queued work at all
  EXPECT_EQ(holding_cap(0.0, 0.05), 0u);     // unknown cost: no cap
  EXPECT_EQ(holding_cap(std::nan(""), 0.05), 0u);
  EXPECT_EQ(holding_cap(0.5, -1.0), 0u);     // switched off
}

TEST(Dispatcher, TheHoldingCapLimitsEachWorkerOnlyWhileTwoOrMoreAreKnown) {
  using Names = std::set<std::string>;
  Dispatcher dispatcher(kLease, 3);
  dispatcher.set_holding_cap(1);
  dispatcher.on_request("a", 1, 8, 0.0);
  for (std::uint64_t id = 1; id <= 10; ++id) dispatcher.add(make_task(id));
  // Alone, a worker holds its whole window: a one-worker run asks as it always did.
  for (std::uint64_t id = 1; id <= 3; ++id) dispatcher.lease(id, "a", 0.0);
  EXPECT_TRUE(dispatcher.has_capacity("a"));
  // A second worker: both are held to 1. a keeps the 3 it has but gets no more.
  dispatcher.on_request("b", 1, 8, 0.0);
  EXPECT_FALSE(dispatcher.has_capacity("a"));
  EXPECT_TRUE(dispatcher.has_capacity("b"));
  EXPECT_EQ(dispatcher.with_capacity(), (Names{"b"}));
  dispatcher.lease(4, "b", 0.0);
  EXPECT_TRUE(dispatcher.with_capacity().empty());
  ASSERT_TRUE(dispatcher.complete(1, "a").has_value());
  ASSERT_TRUE(dispatcher.complete(2, "a").has_value());
  EXPECT_FALSE(dispatcher.has_capacity("a"));  // still holds 1
  ASSERT_TRUE(dispatcher.complete(3, "a").has_value());
  EXPECT_EQ(dispatcher.with_capacity(), (Names{"a"}));
  // A wider cap frees both at once; the cap never raises a window.
  dispatcher.set_holding_cap(2);
  EXPECT_EQ(dispatcher.with_capacity(), (Names{"a", "b"}));
  dispatcher.on_request("c", 1, 1, 0.0);
  dispatcher.lease(5, "c", 0.0);
  EXPECT_FALSE(dispatcher.has_capacity("c"));
  // Back to one worker: the window again.
  dispatcher.set_holding_cap(1);
  dispatcher.release_worker("b");
  dispatcher.release_worker("c");
  for (std::uint64_t id = 6; id <= 10; ++id) dispatcher.lease(id, "a", 0.0);
  EXPECT_EQ(leases_of(dispatcher, "a").size(), 5u);
  EXPECT_TRUE(dispatcher.has_capacity("a"));
  // 0 lifts the cap.
  dispatcher.on_request("b", 1, 8, 0.0);
  EXPECT_FALSE(dispatcher.has_capacity("a"));
  dispatcher.set_holding_cap(0);
  EXPECT_TRUE(dispatcher.has_capacity("a"));
  for (const auto& name : dispatcher.with_capacity()) EXPECT_TRUE(dispatcher.has_capacity(name));
}

TEST(Dispatcher, CompleteReturnsTheEntryOnceAndThenReportsADuplicate) {
  Dispatcher dispatcher(kLease, 3);
  dispatcher.on_request("a", 1, 4, 0.0);
  dispatcher.add(make_task(5, 1));
  dispatcher.lease(5, "a", 2.0);

  const std::optional<Dispatcher::Entry> first = dispatcher.complete(5, "a");
  ASSERT_TRUE(first.has_value());
  EXPECT_EQ(first->task.id, 5u);
  EXPECT_EQ(first->task.deme, 1u);
  EXPECT_EQ(first->worker, "a");
  ASSERT_EQ(first->task.genome.real().values_size(), 1);
  EXPECT_EQ(first->task.genome.real().values(0), 5.0);
  EXPECT_EQ(dispatcher.workers().at("a").done, 1u);
  EXPECT_TRUE(leases_of(dispatcher, "a").empty());
  EXPECT_EQ(dispatcher.outstanding(), 0u);

  EXPECT_EQ(dispatcher.complete(5, "a"), std::nullopt);
  EXPECT_EQ(dispatcher.workers().at("a").done, 1u);       // a duplicate is not work done
  EXPECT_EQ(dispatcher.complete(99, "a"), std::nullopt);  // never known
}

TEST(Dispatcher, ReleasedWorkerLeasesAreRequeuedAtTheFrontInIdOrder) {
  Dispatcher dispatcher(kLease, 3);
  dispatcher.on_request("a", 1, 8, 0.0);
  for (std::uint64_t id = 1; id <= 3; ++id) dispatcher.add(make_task(id));
  dispatcher.enqueue(make_task(4));  // already waiting before the release
  dispatcher.lease(3, "a", 0.0);
  dispatcher.lease(1, "a", 0.0);
  dispatcher.lease(2, "a", 0.0);

  EXPECT_EQ(dispatcher.release_worker("a"), 3u);
  EXPECT_EQ(dispatcher.workers().count("a"), 0u);
  EXPECT_EQ(dispatcher.reissued(), 3u);
  EXPECT_EQ(dispatcher.queued(), 4u);
  EXPECT_EQ(dispatcher.release_worker("a"), 0u);  // already forgotten

  dispatcher.on_request("b", 1, 8, 1.0);
  const std::vector<std::uint64_t> order = drain(dispatcher);
  EXPECT_EQ(order, std::vector<std::uint64_t>({1, 2, 3, 4}));
  const Dispatcher::Entry& again = dispatcher.lease(1, "b", 1.0);
  EXPECT_EQ(again.attempt, 1u);
  EXPECT_EQ(again.worker, "b");
}

TEST(Dispatcher, NewIncarnationUnderTheSameNameRequeuesTheOldLeases) {
  Dispatcher dispatcher(kLease, 3);
  EXPECT_EQ(dispatcher.on_request("a", 1, 4, 0.0), 0u);
  dispatcher.add(make_task(1));
  dispatcher.add(make_task(2));
  dispatcher.lease(2, "a", 0.0);
  dispatcher.lease(1, "a", 0.0);

  EXPECT_EQ(dispatcher.on_request("a", 1, 4, 1.0), 0u);  // same process asking again
  EXPECT_EQ(leases_of(dispatcher, "a"), std::set<std::uint64_t>({1, 2}));

  EXPECT_EQ(dispatcher.on_request("a", 2, 4, 2.0), 2u);  // restarted process
  EXPECT_TRUE(leases_of(dispatcher, "a").empty());
  EXPECT_EQ(dispatcher.workers().at("a").incarnation, 2u);
  EXPECT_EQ(dispatcher.workers().at("a").window, 4u);
  EXPECT_TRUE(dispatcher.has_capacity("a"));
  EXPECT_EQ(drain(dispatcher), std::vector<std::uint64_t>({1, 2}));
}

TEST(Dispatcher, ReturnTasksOnlyReturnsTheWorkersOwnLeases) {
  Dispatcher dispatcher(kLease, 3);
  dispatcher.on_request("a", 1, 4, 0.0);
  dispatcher.on_request("b", 1, 4, 0.0);
  for (std::uint64_t id = 1; id <= 3; ++id) dispatcher.add(make_task(id));
  dispatcher.lease(1, "a", 0.0);
  dispatcher.lease(2, "a", 0.0);
  dispatcher.lease(3, "b", 0.0);

  // 3 is b's, 99 is unknown: only 2 goes back.
  EXPECT_EQ(dispatcher.return_tasks("a", {2, 3, 99}), 1u);
  EXPECT_EQ(leases_of(dispatcher, "a"), std::set<std::uint64_t>({1}));
  EXPECT_EQ(leases_of(dispatcher, "b"), std::set<std::uint64_t>({3}));
  EXPECT_EQ(dispatcher.return_tasks("nobody", {1}), 0u);
  EXPECT_EQ(drain(dispatcher), std::vector<std::uint64_t>({2}));
  EXPECT_EQ(dispatcher.outstanding(), 3u);
}

TEST(Dispatcher, ReturnedTasksKeepTheirOrderAtTheFront) {
  Dispatcher dispatcher(kLease, 3);
  dispatcher.on_request("a", 1, 4, 0.0);
  for (std::uint64_t id = 1; id <= 3; ++id) dispatcher.add(make_task(id));
  dispatcher.enqueue(make_task(4));
  for (std::uint64_t id = 1; id <= 3; ++id) dispatcher.lease(id, "a", 0.0);

  EXPECT_EQ(dispatcher.return_tasks("a", {3, 1}), 2u);
  EXPECT_EQ(drain(dispatcher), std::vector<std::uint64_t>({3, 1, 4}));
}

TEST(Dispatcher, ExpireRequeuesLeasesPastTheirDeadline) {
  Dispatcher dispatcher(kLease, 3);
  dispatcher.on_request("a", 1, 4, 0.0);
  dispatcher.add(make_task(1));
  dispatcher.add(make_task(2));
  dispatcher.lease(1, "a", 0.0);  // deadline 10
  dispatcher.lease(2, "a", 5.0);  // deadline 15

  std::size_t requeued = 99;
  EXPECT_TRUE(dispatcher.expire(10.0, &requeued).empty());  // exactly at the deadline: not late
  EXPECT_EQ(requeued, 0u);

  EXPECT_TRUE(dispatcher.expire(12.0, &requeued).empty());
  EXPECT_EQ(requeued, 1u);
  EXPECT_EQ(leases_of(dispatcher, "a"), std::set<std::uint64_t>({2}));
  EXPECT_EQ(dispatcher.workers().at("a").lost, 1u);
  EXPECT_EQ(dispatcher.reissued(), 1u);
  EXPECT_EQ(dispatcher.outstanding(), 2u);
  EXPECT_EQ(drain(dispatcher), std::vector<std::uint64_t>({1}));
  EXPECT_EQ(dispatcher.lease(1, "a", 12.0).attempt, 1u);

  EXPECT_TRUE(dispatcher.expire(12.0, nullptr).empty());  // a null count is allowed
}

TEST(Dispatcher, ExpireFailsATaskOnceItsAttemptsAreUsedUp) {
  Dispatcher dispatcher(kLease, 2);
  dispatcher.on_request("a", 1, 4, 0.0);
  dispatcher.add(make_task(1, 3));
  dispatcher.lease(1, "a", 0.0);

  std::size_t requeued = 0;
  EXPECT_TRUE(dispatcher.expire(11.0, &requeued).empty());  // attempt 0 -> re-issued
  EXPECT_EQ(requeued, 1u);
  ASSERT_EQ(dispatcher.next_queued(), std::optional<std::uint64_t>(1));
  dispatcher.lease(1, "a", 20.0);

  const std::vector<Dispatcher::Entry> failed = dispatcher.expire(31.0, &requeued);
  EXPECT_EQ(requeued, 0u);
  ASSERT_EQ(failed.size(), 1u);
  EXPECT_EQ(failed[0].task.id, 1u);
  EXPECT_EQ(failed[0].task.deme, 3u);
  EXPECT_EQ(failed[0].attempt, 1u);
  EXPECT_EQ(dispatcher.outstanding(), 0u);
  EXPECT_EQ(dispatcher.queued(), 0u);
  EXPECT_TRUE(leases_of(dispatcher, "a").empty());
  EXPECT_EQ(dispatcher.workers().at("a").lost, 2u);
  EXPECT_EQ(dispatcher.complete(1, "a"), std::nullopt);  // a result after failing is stale
}

TEST(Dispatcher, LateResultFromTheFirstWorkerCompletesAReissuedTask) {
  Dispatcher dispatcher(kLease, 3);
  dispatcher.on_request("a", 1, 4, 0.0);
  dispatcher.on_request("b", 1, 4, 0.0);
  dispatcher.add(make_task(1));
  dispatcher.lease(1, "a", 0.0);
  dispatcher.expire(11.0, nullptr);
  ASSERT_EQ(dispatcher.next_queued(), std::optional<std::uint64_t>(1));
  dispatcher.lease(1, "b", 11.0);

  const std::optional<Dispatcher::Entry> late = dispatcher.complete(1, "a");
  ASSERT_TRUE(late.has_value());
  EXPECT_EQ(late->task.id, 1u);
  EXPECT_EQ(late->worker, "b");  // the lease it answers is b's
  EXPECT_EQ(late->attempt, 1u);
  EXPECT_TRUE(leases_of(dispatcher, "b").empty());  // b's slot is freed
  EXPECT_TRUE(dispatcher.has_capacity("b"));
  EXPECT_EQ(dispatcher.workers().at("a").done, 1u);

  EXPECT_EQ(dispatcher.complete(1, "b"), std::nullopt);  // b's own result is the duplicate
  EXPECT_EQ(dispatcher.workers().at("b").done, 0u);
  EXPECT_EQ(dispatcher.outstanding(), 0u);
}

TEST(Dispatcher, NextQueuedSkipsTasksCompletedWhileQueued) {
  Dispatcher dispatcher(kLease, 3);
  dispatcher.on_request("a", 1, 4, 0.0);
  dispatcher.add(make_task(1));
  dispatcher.add(make_task(2));
  dispatcher.lease(1, "a", 0.0);
  dispatcher.lease(2, "a", 0.0);
  std::size_t requeued = 0;
  dispatcher.expire(21.0, &requeued);  // both past: 10 and 2 x 10
  ASSERT_EQ(requeued, 2u);
  EXPECT_EQ(dispatcher.queued(), 2u);

  ASSERT_TRUE(dispatcher.complete(1, "a").has_value());  // late, while 1 waits in the queue
  EXPECT_EQ(dispatcher.next_queued(), std::optional<std::uint64_t>(2));
  EXPECT_EQ(dispatcher.next_queued(), std::nullopt);
}

TEST(Dispatcher, TheSecondAnswerToAReissuedTaskIsLateNotADuplicate) {
  Dispatcher dispatcher(kLease, 3);
  dispatcher.on_request("a", 1, 4, 0.0);
  dispatcher.on_request("b", 1, 4, 0.0);
  dispatcher.add(make_task(1));
  dispatcher.add(make_task(2));
  dispatcher.lease(1, "a", 0.0);
  dispatcher.lease(2, "a", 0.0);
  // a leaves (for its own shard) while its result for task 1 is still on the wire.
  ASSERT_EQ(dispatcher.release_worker("a"), 2u);
  ASSERT_EQ(dispatcher.next_queued(), std::optional<std::uint64_t>(1));
  dispatcher.lease(1, "b", 1.0);
  ASSERT_TRUE(dispatcher.complete(1, "a").has_value());  // a's result arrives after all
  EXPECT_TRUE(dispatcher.answered_after_reissue(1));
  EXPECT_EQ(dispatcher.complete(1, "b"), std::nullopt);  // b's answer: late
  EXPECT_TRUE(dispatcher.answered_after_reissue(1));

  // A task answered on its first lease is not remembered: a second answer is a duplicate.
  dispatcher.add(make_task(3));
  dispatcher.lease(3, "b", 1.0);
  ASSERT_TRUE(dispatcher.complete(3, "b").has_value());
  EXPECT_FALSE(dispatcher.answered_after_reissue(3));
  EXPECT_EQ(dispatcher.complete(3, "b"), std::nullopt);
  EXPECT_FALSE(dispatcher.answered_after_reissue(3));
  EXPECT_FALSE(dispatcher.answered_after_reissue(99));  // never known
}

TEST(Dispatcher, AnsweredAfterReissueForgetsTheOldestBeyondItsMemory) {
  Dispatcher dispatcher(kLease, 3);
  dispatcher.on_request("a", 1, 1, 0.0);
  for (std::uint64_t id = 0; id < kAnsweredMemory + 2; ++id) {
    dispatcher.add(make_task(id));
    dispatcher.lease(id, "a", 0.0);
    std::size_t requeued = 0;
    dispatcher.expire(100.0, &requeued);  // late: re-queued once
    ASSERT_EQ(requeued, 1u);
    ASSERT_TRUE(dispatcher.complete(id, "a").has_value());
  }
  EXPECT_FALSE(dispatcher.answered_after_reissue(0));
  EXPECT_FALSE(dispatcher.answered_after_reissue(1));
  EXPECT_TRUE(dispatcher.answered_after_reissue(2));
  EXPECT_TRUE(dispatcher.answered_after_reissue(kAnsweredMemory + 1));
  EXPECT_EQ(dispatcher.queued(), kAnsweredMemory + 2);  // stale queue ids, skipped on issue
  EXPECT_EQ(dispatcher.next_queued(), std::nullopt);
}

TEST(Dispatcher, RetryOfAFailedEvaluationCountsTheAttempt) {
  Dispatcher dispatcher(kLease, 3);
  dispatcher.on_request("a", 1, 4, 0.0);
  dispatcher.add(make_task(1));
  dispatcher.add(make_task(2));
  ASSERT_EQ(dispatcher.next_queued(), std::nullopt);
  dispatcher.lease(2, "a", 0.0);
  dispatcher.lease(1, "a", 0.0);
  std::optional<Dispatcher::Entry> failed = dispatcher.complete(1, "a");
  ASSERT_TRUE(failed.has_value());
  EXPECT_EQ(failed->attempt, 0u);
  dispatcher.retry(std::move(*failed));
  EXPECT_EQ(dispatcher.outstanding(), 2u);
  EXPECT_EQ(dispatcher.reissued(), 1u);
  ASSERT_EQ(dispatcher.next_queued(), std::optional<std::uint64_t>(1));
  EXPECT_EQ(dispatcher.lease(1, "a", 1.0).attempt, 1u);
  failed = dispatcher.complete(1, "a");
  ASSERT_TRUE(failed.has_value());
  dispatcher.retry(std::move(*failed));
  ASSERT_EQ(dispatcher.next_queued(), std::optional<std::uint64_t>(1));
  EXPECT_EQ(dispatcher.lease(1, "a", 2.0).attempt, 2u);  // the caller stops at max_attempts
  EXPECT_EQ(dispatcher.complete(1, "a")->task.genome.real().values(0), 1.0);
}

TEST(Dispatcher, SilentWorkersAreThoseNotSeenWithinTheSilence) {
  Dispatcher dispatcher(kLease, 3);
  dispatcher.on_request("a", 1, 1, 0.0);
  dispatcher.on_request("b", 1, 1, 0.0);
  dispatcher.on_request("c", 1, 1, 4.0);
  dispatcher.on_heartbeat("b", 8.0);
  dispatcher.on_heartbeat("ghost", 9.0);  // unknown: not added

  EXPECT_EQ(dispatcher.silent_workers(10.0, 5.0), std::vector<std::string>({"a", "c"}));
  EXPECT_EQ(dispatcher.silent_workers(10.0, 6.0), std::vector<std::string>({"a"}));
  EXPECT_TRUE(dispatcher.silent_workers(10.0, 20.0).empty());
  EXPECT_EQ(dispatcher.workers().count("ghost"), 0u);
}

TEST(Dispatcher, AWorkerThatAsksForALongerLeaseGetsItOthersKeepTheJobs) {
  Dispatcher dispatcher(10.0, 3);
  dispatcher.on_request("robot", 1, 1, 0.0);
  dispatcher.on_request("sim", 1, 1, 0.0);
  dispatcher.set_worker_lease("robot", 900.0);
  for (std::uint64_t id = 1; id <= 4; ++id) dispatcher.add(make_task(id));
  EXPECT_DOUBLE_EQ(dispatcher.lease(1, "robot", 0.0).deadline, 900.0);
  EXPECT_DOUBLE_EQ(dispatcher.lease(2, "sim", 0.0).deadline, 10.0);
  std::size_t requeued = 0;
  dispatcher.expire(100.0, &requeued);  // the simulating worker's lease is gone, not the robot's
  EXPECT_EQ(requeued, 1u);
  EXPECT_EQ(leases_of(dispatcher, "robot"), std::set<std::uint64_t>{1});
  // NaN, negative or more than a day from the network count as not asked.
  for (const double asked : {std::nan(""), 2 * kMaxWorkerLeaseSeconds, -1.0}) {
    dispatcher.set_worker_lease("sim", 300.0);
    dispatcher.set_worker_lease("sim", asked);
    EXPECT_EQ(dispatcher.workers().at("sim").lease_seconds, 0.0) << asked;
  }
  dispatcher.set_worker_lease("sim", 5.0);  // shorter than the job's: the job's is used
  EXPECT_DOUBLE_EQ(dispatcher.lease(3, "sim", 200.0).deadline, 210.0);
  dispatcher.set_worker_lease("robot", 0.0);  // asked for the job's again
  dispatcher.complete(1, "robot");
  EXPECT_DOUBLE_EQ(dispatcher.lease(4, "robot", 200.0).deadline, 210.0);
}

}  // namespace
}  // namespace evo::coordinator

namespace evo::coordinator {
namespace {

TEST(Dispatcher, LeaseGrowsWithTheTasksQueuedAheadOnTheWorker) {
  Dispatcher dispatcher(10.0, 3);
  dispatcher.on_request("slow", 1, 3, 0.0);
  for (std::uint64_t id = 1; id <= 3; ++id) {
    algorithms::Task task;
    task.id = id;
    dispatcher.add(std::move(task));
  }
  EXPECT_DOUBLE_EQ(dispatcher.lease(1, "slow", 0.0).deadline, 10.0);
  EXPECT_DOUBLE_EQ(dispatcher.lease(2, "slow", 0.0).deadline, 20.0);
  EXPECT_DOUBLE_EQ(dispatcher.lease(3, "slow", 0.0).deadline, 30.0);
  std::size_t requeued = 0;
  dispatcher.expire(25.0, &requeued);  // the third is still waiting its turn
  EXPECT_EQ(requeued, 2u);
}

TEST(Dispatcher, OnlyTheLesseeFromItsOwnParticipantAnswersATask) {
  Dispatcher dispatcher(kLease, 3);
  dispatcher.on_request("a", 1, 2, 0.0);
  dispatcher.bind("a", "participant-a");
  dispatcher.on_request("b", 1, 2, 0.0);
  dispatcher.bind("b", "participant-b");
  dispatcher.add(make_task(1));
  dispatcher.lease(1, "a", 0.0);
  using Answer = Dispatcher::Answer;
  EXPECT_EQ(dispatcher.answer_of(1, "a", "participant-a"), Answer::kLessee);
  EXPECT_EQ(dispatcher.answer_of(1, "a", ""), Answer::kLessee);  // writer unknown: the name decides
  EXPECT_EQ(dispatcher.answer_of(1, "b", "participant-b"), Answer::kNotLessee);
  EXPECT_EQ(dispatcher.answer_of(1, "intruder", "participant-x"), Answer::kNotLessee);
  EXPECT_EQ(dispatcher.answer_of(1, "a", "participant-x"), Answer::kNotLessee);  // a's name, not a
  EXPECT_EQ(dispatcher.answer_of(2, "a", "participant-a"), Answer::kNotOutstanding);
  // Another participant may not speak for a at its incarnation; a new incarnation is a restart.
  EXPECT_FALSE(dispatcher.may_speak_for("a", 1, "participant-x"));
  EXPECT_TRUE(dispatcher.may_speak_for("a", 1, "participant-a"));
  EXPECT_TRUE(dispatcher.may_speak_for("a", 2, "participant-x"));
  EXPECT_TRUE(dispatcher.may_speak_for("c", 1, "participant-x"));

  // Re-issued to b after a's lease ran out: a's answer is late, b's is the lessee's.
  std::size_t requeued = 0;
  dispatcher.expire(kLease * 10, &requeued);
  ASSERT_EQ(requeued, 1u);
  EXPECT_EQ(dispatcher.answer_of(1, "a", "participant-a"), Answer::kFormerLessee);  // queued again
  dispatcher.lease(1, "b", kLease * 10);
  EXPECT_EQ(dispatcher.answer_of(1, "a", "participant-a"), Answer::kFormerLessee);
  EXPECT_EQ(dispatcher.answer_of(1, "b", "participant-b"), Answer::kLessee);
}

}  // namespace
}  // namespace evo::coordinator
