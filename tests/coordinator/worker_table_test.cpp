// WorkerTable: request checks, dispatch.workers, keys, heartbeats, giving up silent workers
// and the applied counts.
#include "coordinator/worker_table.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "coordinator/dispatcher.hpp"
#include "transport/topics.hpp"

namespace evo::coordinator {
namespace {

using ::testing::ElementsAre;
using ::testing::IsEmpty;

proto::WorkerStatus heartbeat(const std::string& name, std::uint64_t done) {
  proto::WorkerStatus status;
  status.set_worker(name);
  status.set_tasks_done(done);
  return status;
}

TEST(WorkerTable, UsableRequestsHaveAPlainNameAndABoundedWindow) {
  EXPECT_TRUE(WorkerTable::usable("host-1.w_2", 8));
  EXPECT_TRUE(WorkerTable::usable(std::string(96, 'a'), kMaxWindow));
  EXPECT_FALSE(WorkerTable::usable("", 8));
  EXPECT_FALSE(WorkerTable::usable(std::string(97, 'a'), 8));
  EXPECT_FALSE(WorkerTable::usable("bad name", 8));
  EXPECT_FALSE(WorkerTable::usable("bad/name", 8));
  EXPECT_FALSE(WorkerTable::usable(std::string("a\0b", 3), 8));
  EXPECT_FALSE(WorkerTable::usable("w1", kMaxWindow + 1));
}

TEST(WorkerTable, DispatchWorkersAdmitsOnlyTheNamedWorkers) {
  WorkerTable open({});
  EXPECT_TRUE(open.admits("anyone"));
  WorkerTable pinned({"robot-1", "robot-2"});
  EXPECT_TRUE(pinned.admits("robot-1"));
  EXPECT_TRUE(pinned.admits("robot-2"));
  EXPECT_FALSE(pinned.admits("bystander"));
  EXPECT_FALSE(pinned.admits("bystander"));  // refused again (logged once)
  for (int i = 0; i < 50; ++i) EXPECT_FALSE(pinned.admits("w" + std::to_string(i)));
}

TEST(WorkerTable, KnowsAWorkerByItsDdsKey) {
  WorkerTable table({});
  EXPECT_EQ(table.name_of_key(transport::key_of("w1")), nullptr);
  table.on_request("w1", 0.0);
  ASSERT_NE(table.name_of_key(transport::key_of("w1")), nullptr);
  EXPECT_EQ(*table.name_of_key(transport::key_of("w1")), "w1");
  table.forget("w1");  // a lost instance may still be reported later
  ASSERT_NE(table.name_of_key(transport::key_of("w1")), nullptr);
  EXPECT_EQ(table.name_of_key(transport::key_of("w2")), nullptr);
}

TEST(WorkerTable, KeepsOnlyBoundedHeartbeatPeriods) {
  WorkerTable table({});
  table.on_request("w1", 10.0);
  EXPECT_EQ(table.heartbeat_period("w1"), 10.0);
  table.on_request("w1", 30.0);
  EXPECT_EQ(table.heartbeat_period("w1"), 30.0);
  for (const double bad :
       {0.0, 0.5, 30.5, -1.0, std::nan(""), std::numeric_limits<double>::infinity()}) {
    table.on_request("w1", 10.0);
    table.on_request("w1", bad);
    EXPECT_EQ(table.heartbeat_period("w1"), 0.0) << bad;
  }
}

TEST(WorkerTable, KeepsTheLastHeartbeatUntilTheWorkerIsForgotten) {
  WorkerTable table({});
  table.on_status(heartbeat("b", 1));
  table.on_status(heartbeat("a", 2));
  table.on_status(heartbeat("b", 3));
  ASSERT_EQ(table.statuses().size(), 2u);
  EXPECT_EQ(table.statuses().begin()->first, "a");  // by name
  EXPECT_EQ(table.statuses().at("b").tasks_done(), 3u);
  table.on_request("b", 10.0);
  table.forget("b");
  EXPECT_EQ(table.statuses().count("b"), 0u);
  EXPECT_EQ(table.heartbeat_period("b"), 0.0);
}

TEST(WorkerTable, GivesUpWorkersSilentForSevenSeconds) {
  ASSERT_EQ(kWorkerSilenceSeconds, 7.0);
  Dispatcher dispatcher(60.0, 5);
  WorkerTable table({});
  dispatcher.on_request("quiet", 1, 4, 0.0);
  dispatcher.on_request("chatty", 1, 4, 0.0);
  table.on_request("quiet", 0.0);
  table.on_request("chatty", 0.0);
  dispatcher.on_heartbeat("chatty", 5.0);
  EXPECT_THAT(table.to_give_up(dispatcher, 6.9), IsEmpty());
  EXPECT_THAT(table.to_give_up(dispatcher, 7.5), ElementsAre("quiet"));
  EXPECT_THAT(table.to_give_up(dispatcher, 12.5), ElementsAre("chatty", "quiet"));
}

TEST(WorkerTable, AWorkerWithASlowHeartbeatGetsThreePeriodsAndASecond) {
  Dispatcher dispatcher(60.0, 5);
  WorkerTable table({});
  dispatcher.on_request("slow", 1, 4, 0.0);
  table.on_request("slow", 10.0);  // evo worker --heartbeat 10
  EXPECT_THAT(table.to_give_up(dispatcher, 20.0), IsEmpty());
  EXPECT_THAT(table.to_give_up(dispatcher, 30.9), IsEmpty());
  EXPECT_THAT(table.to_give_up(dispatcher, 31.0), ElementsAre("slow"));
  table.on_request("slow", 0.0);  // back to the default period
  EXPECT_THAT(table.to_give_up(dispatcher, 8.0), ElementsAre("slow"));
}

TEST(WorkerTable, CountsAppliedResultsPerWorkerAcrossLeaving) {
  WorkerTable table({});
  EXPECT_EQ(table.applied("w1"), 0u);
  table.count_applied("w1");
  table.count_applied("w2");
  table.count_applied("w1");
  table.forget("w1");
  EXPECT_EQ(table.applied("w1"), 2u);
  EXPECT_EQ(table.applied("w2"), 1u);
  ASSERT_EQ(table.applied_by_worker().size(), 2u);
  EXPECT_EQ(table.applied_by_worker().begin()->first, "w1");
}

}  // namespace
}  // namespace evo::coordinator
