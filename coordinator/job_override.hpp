#pragma once
// Field overrides of a JobSpec by dotted path (algorithms/field_path.hpp), for `evo run
// --set`, experiment sets and parameter grids. Setting initial_population.from_run or
// .genome_file clears initial_population.genome and .population, so
// resolve_initial_population (job_file.hpp) reads the new seed.

#include <string>

#include "proto/evo.pb.h"

namespace evo::coordinator {

/// Sets the field at `path` of `spec` to `value`, creating enclosing messages as needed.
/// @throws InvalidInput "PATH: ..." naming the unknown field, or a value that does not parse
/// for the field's type, or a path and value longer than limits::kMaxSetArgumentBytes
/// together (algorithms/input_limits.hpp). The spec is unchanged when it throws. The values
/// are bounded when the job is validated again (validate_job).
void set_job_field(proto::JobSpec& spec, const std::string& path, const std::string& value);

}  // namespace evo::coordinator
