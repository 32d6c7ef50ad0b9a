#pragma once
// Helpers shared by the real-vector problems: genome checks and schemas. Genomes
// arrive from the network, so every check throws InvalidInput instead of demanding.

#include <cstddef>
#include <string>

#include "proto/evo.pb.h"

namespace evo::sim::detail {

/// Returns the genes of `genome` after checking that it is a real vector of exactly
/// `expected` finite genes. @throws InvalidInput naming `problem`, the kind or the length.
const google::protobuf::RepeatedField<double>& real_genes(const proto::Genome& genome,
                                                          std::size_t expected,
                                                          const std::string& problem);

/// A REAL_VECTOR schema of `genes` genes, each bounded by [lower, upper].
proto::GenomeSchema real_schema(std::size_t genes, double lower, double upper);

}  // namespace evo::sim::detail
