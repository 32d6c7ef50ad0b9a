#pragma once
// Worker: the stateless evaluator. It finds jobs on evo/jobs, asks for work with credits,
// evaluates each task it is given on one thread, publishes the result and heartbeats.
//
// Execution model: one evaluating thread per process. ODE's QuickStep draws from a global
// random state and its built-in threading is shared per process (TOOLCHAIN.md), so parallel
// evaluations in one process would not be reproducible; a host runs several worker processes
// instead (`evo worker --procs N`, or `evo run --workers N`).

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "algorithms/problem.hpp"

namespace evo::worker {

/// How a worker runs.
struct WorkerOptions {
  std::string name;                       // unique on the domain; default "<host>-<pid>"
  std::vector<std::string> jobs;          // serve only these jobs (empty: any job)
  std::uint32_t window{8};                // tasks held at once (credits)
  bool exit_when_done{false};             // exit once the first job served has ended
  double idle_exit_seconds{0.0};          // exit after this long without a job (0: never)
  // How long a job whose coordinator is unreachable (its announcement lost its writer, not
  // disposed: a partition or a crashed coordinator about to be resumed) is still served.
  // Queued tasks are evaluated meanwhile; after this the worker leaves the job.
  double lost_job_grace_seconds{120.0};
  // Heartbeat period. At thousands of workers a slower one (2-5 s) saves the coordinator
  // most of its per-worker cost; the coordinator gives a worker 3 periods (at least 7 s)
  // before it takes it for silent. Request keepalives follow at max(2 s, this).
  double heartbeat_seconds{0.5};
  // The lease this worker asks for per task (WorkRequest.lease_seconds): the coordinator
  // uses the larger of it and the job's. 0 = the job's; `evo worker --operator`: 900 s.
  double lease_seconds{0.0};
  // With no job announced for this long after the start, the worker warns once that it may
  // be on another domain or DDS configuration than the coordinators (a local `evo run`
  // announces on loopback only). 0 = never.
  double no_job_warning_seconds{10.0};
  const algorithms::ProblemRegistry* registry{nullptr};
};

/// What a worker did, for its exit log and tests.
struct WorkerReport {
  std::uint64_t tasks_done{0};
  std::uint64_t tasks_failed{0};
  std::uint64_t rejected_samples{0};
  std::uint64_t tasks_returned{0};
  std::uint32_t jobs_served{0};
  bool saw_job{false};       // some job's announcement arrived (served or not)
  bool warned_no_job{false};  // the no-job warning was logged (no_job_warning_seconds)
  // Seconds from the worker's start (participant creation) to discovering its first job and
  // to its first task; -1 if it never got that far. The discovery cost seen by one worker.
  double first_job_seconds{-1.0};
  double first_task_seconds{-1.0};
};

/// The worker loop; see the file comment.
class Worker {
 public:
  // Not copyable or movable: owns DDS entities and is stopped from a signal thread.
  explicit Worker(WorkerOptions options);
  Worker(const Worker&) = delete;
  Worker& operator=(const Worker&) = delete;
  ~Worker();

  /// Serves jobs until stop(), or as exit_when_done / idle_exit_seconds say.
  WorkerReport run();
  /// Hands unevaluated tasks back to the coordinator and makes run() return. Thread-safe.
  void stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The shard of a sharded job a worker serves first: the number its name ends with
/// (worker1, evo-worker-7) modulo `shards`, else a hash of the name. Workers go on to the
/// other shards when theirs ends or is not announced.
std::uint32_t preferred_shard(const std::string& worker, std::uint32_t shards);

/// "<hostname>-<pid>", the default worker name.
std::string default_worker_name();

}  // namespace evo::worker
