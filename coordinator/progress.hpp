#pragma once
// What a running coordinator says about its progress: the evaluation rate and ETA, the lines
// of progress.jsonl (one per stats period, one per checkpoint: a resume reads the last to
// count the work redone), and the progress log line.

#include <google/protobuf/repeated_ptr_field.h>

#include <cstddef>
#include <cstdint>
#include <string>

#include "proto/evo.pb.h"

namespace evo::coordinator {

/// Evaluations per second, measured over at least half a second.
class RateMeter {
 public:
  /// Notes the model's `evaluations` at `now` (seconds since the coordinator started): the
  /// first call starts the measurement, and the rate changes when half a second or more has
  /// passed since the last change.
  void update(double now, std::uint64_t evaluations);
  double rate() const { return rate_; }
  /// Seconds until `budget` evaluations at the current rate; -1 if unknown (no budget, or
  /// no rate yet).
  double eta(std::uint64_t budget, std::uint64_t evaluations) const;

 private:
  std::uint64_t evaluations_{0};
  double time_{0.0};
  double rate_{0.0};
};

/// One stats period's figures.
struct Progress {
  double wall_seconds{0.0};  // the job's, over resumes
  std::uint64_t evaluations{0};
  double evals_per_second{0.0};
  double eta_seconds{-1.0};  // -1: unknown
  std::size_t workers{0};
  std::size_t outstanding{0};  // tasks leased or queued
  double best{0.0};            // in the job's sense; NaN before any evaluation (null)
};

/// The progress.jsonl line of `progress` (no newline).
std::string progress_json(const Progress& progress);
/// The progress.jsonl line written with a checkpoint at `evaluations` (no newline).
std::string checkpoint_progress_json(std::uint64_t evaluations);
/// The progress log line, e.g. "job: 120/1000 (12%) 40 ev/s ETA 22 s | workers 2 | d0
/// -1.5/-3.25 d1 ...": `budget` 0 leaves out the share, an unknown ETA is left out; each
/// deme's best and mean in the job's sense.
std::string progress_text(const std::string& job, const Progress& progress, std::uint64_t budget,
                          const google::protobuf::RepeatedPtrField<proto::DemeStats>& demes);

}  // namespace evo::coordinator
