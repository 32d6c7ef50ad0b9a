// Secure mode end to end: identities made by deploy/security/make-identities.sh, a secure
// coordinator and worker as real evo processes on loopback, and two attackers in this test
// process: a participant without any identity, and one with the monitor's identity that tries
// to publish results and requests. Neither gets anything in; the job finishes exactly.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <limits>
#include <memory>
#include <stdexcept>

#include "proto/evo.pb.h"
#include "tests/support/harness.hpp"
#include "transport/reader.hpp"
#include "transport/writer.hpp"

namespace evo::testing {
namespace {

using std::chrono::milliseconds;
using ::testing::HasSubstr;

constexpr std::uint64_t kBudget = 1500;

std::string secure_job(const std::string& name) {
  return "name: \"" + name + "\"\n"
         "problem { name: \"bench.cost\" bench_cost { millis: 4 } }\n"
         "demes { count: 1 size: 20 engine { steady_state { in_flight: 4 } } }\n"
         "budget { evaluations: " + std::to_string(kBudget) + " }\nseed: 9\n";
}

// Identities for coordinator, worker1 and monitor1 in dir/sec (openssl, a few hundred ms).
std::filesystem::path make_identities(const std::filesystem::path& dir) {
  const auto out = dir / "sec";
  const std::string command = "bash '" + (source_dir() / "deploy/security/make-identities.sh").string() +
                              "' '" + out.string() + "' --workers 1 --monitors 1 > '" +
                              (dir / "identities.log").string() + "' 2>&1";
  if (std::system(command.c_str()) != 0) {
    throw std::runtime_error("make-identities.sh failed: " + read_file(dir / "identities.log"));
  }
  return out;
}

// Makes the participants created in this scope authenticate as `identity` (or none at all).
class SecureScope {
 public:
  SecureScope(const std::filesystem::path& security, const std::string& identity) {
    ::setenv("EVO_DDS_SECURITY", security.c_str(), 1);
    ::setenv("EVO_DDS_IDENTITY", identity.c_str(), 1);
  }
  ~SecureScope() {
    ::unsetenv("EVO_DDS_SECURITY");
    ::unsetenv("EVO_DDS_IDENTITY");
  }
  SecureScope(const SecureScope&) = delete;
  SecureScope& operator=(const SecureScope&) = delete;
};



// Results and requests an attacker sends for `job`: a fake worker and NaN fitness for every id.
void attack(transport::Writer& requests, transport::Writer& results, const std::string& job) {
  proto::WorkRequest request;
  request.set_job(job);
  request.set_worker("intruder");
  request.set_window(8);
  proto::EvalResult result;
  result.set_job(job);
  result.set_worker("intruder");
  for (int round = 0; round < 3; ++round) {
    requests.write(job, 0, request);
    for (std::uint64_t id = 1; id <= kBudget; id += 7) {
      result.set_task_id(id);
      result.set_fitness(std::numeric_limits<double>::quiet_NaN());
      results.write(job, 0, result);
    }
    dds_sleepfor(DDS_MSECS(200));
  }
}

TEST(SecureMode, OutsidersAndAMonitorPublishingResultsGetNothingIn) {
  TestEnv env("secure");
  const auto security = make_identities(env.dir());
  const auto job = env.write_file("job.textproto", secure_job("sec-job"));
  const auto run_dir = env.dir() / "run";
  Process coordinator(env.dir(), "coordinator",
                      {"coordinator", job.string(), "--run-dir", run_dir.string(), "--security",
                       security.string(), "--identity", "coordinator"});
  Process worker(env.dir(), "worker",
                 {"worker", "--jobs", "sec-job", "--name", "w1", "--exit-when-done",
                  "--security", security.string(), "--identity", "worker1"});
  ASSERT_TRUE(eventually([&] { return recorded_evaluations(run_dir) >= 100; }, milliseconds(30000)))
      << coordinator.err() << worker.err();

  // 1. No identity at all: discovery with the secure processes never completes.
  std::uint64_t outsider_samples = 0;
  {
    transport::Participant outsider;
    transport::Reader jobs(outsider, transport::Topic::kJobs, {transport::global_partition()});
    transport::Reader tasks(outsider, transport::Topic::kTasks,
                            {transport::worker_partition("sec-job", "w1")});
    transport::Reader status(outsider, transport::Topic::kStatus, {transport::global_partition()});
    transport::Writer requests(outsider, transport::Topic::kRequests, transport::job_partition("sec-job"));
    transport::Writer results(outsider, transport::Topic::kResults, transport::job_partition("sec-job"));
    EXPECT_FALSE(results.wait_matched(1, DDS_MSECS(1500)));  // nobody secure matches it
    attack(requests, results, "sec-job");
    auto count = [&](const transport::Sample&) { ++outsider_samples; };
    jobs.take(count);
    tasks.take(count);
    status.take(count);
  }
  EXPECT_EQ(outsider_samples, 0u);

  // 2. The monitor's identity: it reads the job's status, but may not write results or requests.
  std::uint64_t monitor_status = 0;
  {
    SecureScope scope(security, "monitor1");
    transport::Participant monitor;
    transport::Reader status(monitor, transport::Topic::kStatus, {transport::global_partition()});
    EXPECT_TRUE(eventually([&] {
      status.take([&](const transport::Sample& s) {
        if (s.alive && s.job == "sec-job") ++monitor_status;
      });
      return monitor_status > 0;
    }, milliseconds(10000)));
    try {
      transport::Writer results(monitor, transport::Topic::kResults, transport::job_partition("sec-job"));
      transport::Writer requests(monitor, transport::Topic::kRequests, transport::job_partition("sec-job"));
      ADD_FAILURE() << "a monitor identity could create result and request writers";
      attack(requests, results, "sec-job");
    } catch (const std::runtime_error& refused) {
      EXPECT_THAT(refused.what(), HasSubstr("Not Allowed By Security"));
    }
  }
  EXPECT_GT(monitor_status, 0u);

  ASSERT_EQ(coordinator.wait(milliseconds(90000)), 0) << coordinator.err();
  ASSERT_EQ(worker.wait(milliseconds(20000)), 0) << worker.err();
  EXPECT_EQ(summary_value(run_dir, "evaluations"), kBudget);
  EXPECT_EQ(summary_value(run_dir, "invalid_fitness"), 0);  // no NaN got in
  EXPECT_EQ(summary_value(run_dir, "rejected_foreign"), 0);
  EXPECT_EQ(summary_value(run_dir, "rejected_garbage"), 0);
  EXPECT_EQ(summary_value(run_dir, "duplicates_dropped"), 0);
  EXPECT_EQ(summary_value(run_dir, "w1"), kBudget);  // applied_by_worker: only the real worker
  EXPECT_THAT(read_file(run_dir / "summary.json"), ::testing::Not(HasSubstr("intruder")));
  EXPECT_THAT(coordinator.err(), ::testing::Not(HasSubstr("intruder")));
}

TEST(SecureMode, AMissingIdentityIsAClearErrorNotAPlainParticipant) {
  TestEnv env("secure-missing");
  const auto security = make_identities(env.dir());
  Process worker(env.dir(), "worker",
                 {"worker", "--security", security.string(), "--identity", "worker7", "--idle-exit", "1"});
  ASSERT_EQ(worker.wait(milliseconds(20000)), 1) << worker.err();  // kExitFailed
  EXPECT_THAT(worker.err(), HasSubstr("worker7"));
  EXPECT_THAT(worker.err(), HasSubstr("does not exist"));
}

}  // namespace
}  // namespace evo::testing
