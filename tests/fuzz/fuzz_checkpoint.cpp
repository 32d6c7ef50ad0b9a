// Fuzz target: checkpoint files. Bytes -> decode_checkpoint (the header's checks) and, for
// the body that a hand-edited file could carry with a valid header, proto::Checkpoint ->
// validate_job(spec) -> IslandModel::restore, as `evo coordinator --resume` does with a
// checkpoint.pb from disk: a corrupt checkpoint must be refused with InvalidInput, never crash.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "algorithms/contracts.hpp"
#include "algorithms/island_model.hpp"
#include "coordinator/checkpoint_file.hpp"
#include "coordinator/job_file.hpp"
#include "proto/checkpoint.pb.h"
#include "sim/problems/builtin.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    (void)evo::coordinator::decode_checkpoint(bytes, "checkpoint.pb");
  } catch (const evo::InvalidInput&) {
  }
  // The body alone: what a header with valid checksums around these bytes would let through.
  evo::proto::Checkpoint checkpoint;
  if (!checkpoint.ParseFromArray(data, static_cast<int>(size))) return 0;
  try {
    const auto schema = evo::coordinator::validate_job(checkpoint.spec(), evo::sim::builtin_problems());
    auto model = evo::algorithms::IslandModel::restore(checkpoint.spec(), schema, checkpoint.model());
    (void)model.ask_one();
  } catch (const evo::InvalidInput&) {
  }
  return 0;
}
