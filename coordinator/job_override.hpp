#pragma once
// Field overrides of a JobSpec by dotted path, for experiment sets and parameter grids:
//   demes.size = 20
//   demes.engine.generational.crossover_probability = 0.8
//   demes.variation.utility.method = M5          (enum values by name)
//   problem.params.p = 3                         (map entries by key)
//   problem.options.arena = arenas/guard.arena   (strings need no quotes)
// The value is written in protobuf text format for the field's type, so whatever a job file
// accepts for that field is accepted here. A repeated field is replaced, e.g. "[1, 2]".
// Setting initial_population.from_run or .genome_file clears initial_population.genome and
// .population, so resolve_initial_population (job_file.hpp) reads the new seed.

#include <string>

#include "proto/evo.pb.h"

namespace evo::coordinator {

/// Sets the field at `path` of `spec` to `value`, creating enclosing messages as needed.
/// @throws InvalidInput "PATH: ..." naming the unknown field, or a value that does not parse
/// for the field's type. The spec is unchanged when it throws.
void set_job_field(proto::JobSpec& spec, const std::string& path, const std::string& value);

}  // namespace evo::coordinator
