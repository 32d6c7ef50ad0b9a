#pragma once
// The checkpoint file format: a header that proves the body, then the body (proto Checkpoint).
//
//   offset  size  field
//        0     8  magic "EVOCKPT\n"
//        8     4  format version (kCheckpointFormatVersion), little-endian
//       12     4  CRC32C of the body
//       16     8  body length in bytes
//       24     8  job hash: checkpoint_job_hash(spec) of the spec in the body
//       32     4  CRC32C of bytes 0..31
//       36     -  body: the serialised proto Checkpoint
//
// A file is accepted only when every field checks out: a flipped byte anywhere fails one of
// the two checksums, a cut file fails the length, a file of another format fails the magic
// or the version, and a body whose spec is not the one the header names fails the job hash.
// Run folders keep two generations (checkpoint.pb and checkpoint.previous.pb, see
// RunFolder) so that a resume can fall back to the older one when the newer fails.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "algorithms/contracts.hpp"
#include "proto/checkpoint.pb.h"

namespace evo::coordinator {

inline constexpr std::uint32_t kCheckpointFormatVersion = 1;
inline constexpr std::size_t kCheckpointHeaderBytes = 36;

/// The newest checkpoint of a run folder, and the one before it.
inline constexpr const char* kCheckpointFile = "checkpoint.pb";
inline constexpr const char* kPreviousCheckpointFile = "checkpoint.previous.pb";
/// Where a resume that fell back moves the newest checkpoint, which failed its checks (kept
/// for a look; the next checkpoint written does not rotate it into the previous generation).
inline constexpr const char* kRefusedCheckpointFile = "checkpoint.refused.pb";

/// A checkpoint file that fails one of its checks; what() names the file and the check.
class CorruptCheckpoint : public InvalidInput {
 public:
  using InvalidInput::InvalidInput;
};

/// CRC32C (Castagnoli) of `bytes`.
std::uint32_t crc32c(std::string_view bytes);

/// FNV-1a of the deterministic serialisation of `spec` with budget.evaluations cleared, so
/// that a job whose budget was raised (a finished run extended) keeps its hash.
std::uint64_t checkpoint_job_hash(const proto::JobSpec& spec);

/// The bytes of a checkpoint file holding `checkpoint`.
std::string encode_checkpoint(const proto::Checkpoint& checkpoint);

/// The checkpoint in `bytes` read from `file` (named in errors).
/// @throws CorruptCheckpoint naming the check that failed.
proto::Checkpoint decode_checkpoint(std::string_view bytes, const std::string& file);

/// Reads and decodes `file`; nullopt if it does not exist.
/// @throws CorruptCheckpoint if it fails a check, InvalidInput if it cannot be read.
std::optional<proto::Checkpoint> read_checkpoint_file(const std::filesystem::path& file);

/// A run folder's checkpoint that a resume can start from: the newest generation that
/// passes its checks.
struct GoodCheckpoint {
  proto::Checkpoint checkpoint;
  std::filesystem::path file;  // the file it was read from
  std::string newer_refused;   // why the newest generation was refused; empty if it was used
};

/// The newest good checkpoint of `run_dir`: checkpoint.pb, or checkpoint.previous.pb when
/// checkpoint.pb is missing or fails its checks; nullopt when the folder has neither file.
/// @throws CorruptCheckpoint naming both files' failures when none is good.
std::optional<GoodCheckpoint> read_good_checkpoint(const std::filesystem::path& run_dir);

/// True if `run_dir` has a checkpoint file of either generation (good or not).
bool has_checkpoint(const std::filesystem::path& run_dir);

}  // namespace evo::coordinator
