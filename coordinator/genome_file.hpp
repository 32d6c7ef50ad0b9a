#pragma once
// Genome files: a BestIndividual (a run folder's best.textproto) or a bare Genome in protobuf
// text format, as `evo replay` and JobSpec.initial_population read them.

#include <filesystem>
#include <optional>

#include "proto/evo.pb.h"

namespace evo::coordinator {

/// Reads the genome in `path`; `fitness` is set when the file is a BestIndividual.
/// @throws InvalidInput naming the file if it cannot be read or holds neither message.
proto::Genome read_genome_file(const std::filesystem::path& path, std::optional<double>& fitness);

}  // namespace evo::coordinator
