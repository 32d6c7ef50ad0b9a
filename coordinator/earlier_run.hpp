#pragma once
// What a run folder already holds of an earlier run, so that a new run never writes its files
// beside another run's: a fresh run into such a folder is refused unless the earlier run is
// resumed (--resume) or replaced (--overwrite, which removes exactly the files evo writes).

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "proto/evo.pb.h"

namespace evo::coordinator {

/// The traces of an earlier run in one folder.
struct EarlierRun {
  std::filesystem::path folder;
  /// The files a run writes that are there (run_folder.hpp's layout, the replay's
  /// best_path*, a checkpoint's temporary) and the shard folders s<k> of a sharded run, in
  /// name order. Every other file is the user's and is never listed or removed.
  std::vector<std::filesystem::path> entries;
  /// The earlier run's job, from its job.textproto (or its checkpoint), if either parses.
  std::optional<proto::JobSpec> spec;
  /// Its job's name: the spec's, else summary.json's (a sharded run's folder has only that).
  std::string job;
  /// Its state from summary.json ("DONE", "FAILED", "INTERRUPTED"); empty without one.
  std::string state;
  /// The evaluations of its checkpoint, if it has one that parses.
  std::optional<std::uint64_t> checkpoint_evaluations;
  bool checkpoint_damaged{false};  // a checkpoint file is there and no generation passes its checks

  bool empty() const { return entries.empty(); }
  /// "a run of job ring (DONE, checkpoint at 40000 evaluations)", for messages.
  std::string describe() const;
};

/// Looks into `folder` (which need not exist). Never throws for what it finds: a job file or
/// checkpoint that does not parse leaves `spec` or `checkpoint_evaluations` unset.
EarlierRun find_earlier_run(const std::filesystem::path& folder);

/// The InvalidInput text for a fresh run refused because of `earlier`: it names the folder,
/// the earlier run, and the three ways on (--resume, --overwrite, another --run-dir).
std::string earlier_run_refusal(const EarlierRun& earlier);

/// Removes `earlier.entries` (shard folders with everything in them). @throws
/// std::runtime_error naming the entry that cannot be removed.
void remove_earlier_run(const EarlierRun& earlier);

}  // namespace evo::coordinator
