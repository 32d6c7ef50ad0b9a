#pragma once
// A job run in this process as `evo run` does it: the coordinator here, N local worker
// processes (this executable again), then the best genome replayed into the run folder.
// Shared by `evo run` and `evo experiment`.

#include <filesystem>

#include "cli/signals.hpp"
#include "coordinator/job_file.hpp"
#include "proto/evo.pb.h"

namespace evo::cli {

struct LocalRunOptions {
  long workers{2};    // local `evo worker` processes
  long window{8};     // tasks in flight per worker
  bool resume{false};
  bool overwrite{false};  // replace an earlier run in the run folder (coordinator/earlier_run.hpp)
  bool quiet{false};  // no progress log
};

/// Runs `job` into `run_dir`; SIGINT/SIGTERM (through `signals`) stop it after a checkpoint.
/// Sets CYCLONEDDS_URI to a loopback-only configuration if it is unset. When the job is
/// DONE, replays the best genome into `run_dir`/best_path.* (replay_run_best).
proto::JobStatus run_local(const coordinator::LoadedJob& job, const std::filesystem::path& run_dir,
                           const LocalRunOptions& local, SignalWatcher& signals);

}  // namespace evo::cli
