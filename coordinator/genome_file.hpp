#pragma once
// Genome files: a BestIndividual (a run folder's best.textproto) or a bare Genome in protobuf
// text format, as `evo replay` and JobSpec.initial_population read them; and a run folder's
// whole final population (its checkpoint.pb), for initial_population.whole_population.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "proto/evo.pb.h"

namespace evo::coordinator {

/// Reads the genome in `path`; `fitness` is set when the file is a BestIndividual.
/// @throws InvalidInput naming the file if it cannot be read or holds neither message.
proto::Genome read_genome_file(const std::filesystem::path& path, std::optional<double>& fitness);

/// The evaluated members of each deme in the checkpoint.pb of `run_dir`, best first (a
/// generational deme: its last complete generation, else the evaluated part of the first;
/// members with a non-finite fitness are left out), one SeedDeme per deme that has any.
/// @throws InvalidInput naming the file if there is no readable checkpoint, it is of another
/// problem than `problem`, or no deme has an evaluated member.
std::vector<proto::SeedDeme> read_run_population(const std::filesystem::path& run_dir,
                                                 const std::string& problem);

}  // namespace evo::coordinator
