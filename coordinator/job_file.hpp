#pragma once
// Job files: a JobSpec written as protobuf text format (.textproto) or JSON, parsed and
// validated with errors that name the file, the line and the field (docs/job-files.md).
//
// Every error is an InvalidInput whose message starts with the source name:
//   "jobs/a.textproto:12:9: Message type "evo.proto.DemeSpec" has no field named "sise"."
//   "jobs/a.textproto:7: demes.size: 3 is below 4 for steady_state"
// A semantic error names the line where its field is written, or, if the field was left to
// its default, the line of the nearest enclosing message that is written; JSON input has no
// line information, so its errors name the file only.

#include <cstdint>
#include <functional>
#include <string>

#include "algorithms/problem.hpp"
#include "proto/evo.pb.h"

namespace evo::coordinator {

/// A parsed and validated job, ready to run.
struct LoadedJob {
  proto::JobSpec spec;          // as written, defaults not filled in
  std::string source;           // the file name, or the name given to load_job_from_text
  std::string text;             // the job file's text, verbatim (for the run folder)
  proto::GenomeSchema schema;   // the problem's genome schema
};

/// Parses `text` as protobuf text format, or as JSON if its first non-space character is '{'.
/// @throws InvalidInput "SOURCE:LINE:COL: message" for each syntax error (one per line), or
/// "SOURCE: message" for JSON errors.
proto::JobSpec parse_job_text(const std::string& text, const std::string& source_name);

/// A change made to a parsed job before it is validated (e.g. `evo run --seed-from`).
using JobEdit = std::function<void(proto::JobSpec&)>;

/// Reads, parses and validates the job file at `path`; see load_job_from_text.
/// @throws InvalidInput naming the file (and line and field where known).
LoadedJob load_job(const std::string& path, const algorithms::ProblemRegistry& registry,
                   const JobEdit& edit = {});

/// Parses and validates a job given as text: name, problem and params, budget, checkpoint,
/// dispatch, then demes, engine and migration (by building the IslandModel once).
/// @throws InvalidInput "SOURCE:LINE: field.path: message".
LoadedJob load_job_from_text(const std::string& text, const std::string& source_name,
                             const algorithms::ProblemRegistry& registry,
                             const JobEdit& edit = {});

/// dispatch.reuse_identical needs a problem whose evaluations ignore the seed.
/// @throws InvalidInput "dispatch.reuse_identical: ..." otherwise.
void require_reuse_allowed(const proto::JobSpec& spec, const algorithms::Problem& problem);

/// Validates a JobSpec that has no file (e.g. one received over DDS) and returns its problem's
/// genome schema. @throws InvalidInput "field.path: message".
proto::GenomeSchema validate_job(const proto::JobSpec& spec,
                                 const algorithms::ProblemRegistry& registry);

/// Completes `spec.initial_population` from files and names: reads `genome_file`, or
/// `from_run`/best.textproto, into `genome` (unless `genome` is already set), and adds the
/// genes named in `randomise` (indices, "a-b" ranges, the problem's gene groups) to
/// `randomise_genes`. load_job_from_text calls it; call it again after changing those fields.
/// Paths are relative to the working directory (load_job also tries the job file's folder
/// for a path that does not exist there). @throws InvalidInput
/// "initial_population.FIELD: ..." naming the file or the entry.
void resolve_initial_population(proto::JobSpec& spec, const algorithms::ProblemRegistry& registry);

/// A job name (JobSpec.name, `evo worker --jobs`): 1 to 64 characters of [A-Za-z0-9_.-]; it
/// is also a DDS partition and a folder name.
bool is_valid_job_name(const std::string& name);
/// A worker name (`evo worker --name`): 1 to limits::kMaxWorkerNameLength characters of
/// [A-Za-z0-9_.-], the names a coordinator serves.
bool is_valid_worker_name(const std::string& name);

/// The most values a genome of `schema` may hold (algorithms/input_limits.hpp
/// kMaxGenomeValues): vector genes; LGP programs x max_length x 4; gait max_states x
/// (servos + 1); utility complete terms x (variables + 1). Saturates instead of overflowing.
std::uint64_t genome_values_bound(const proto::GenomeSchema& schema);

/// The job `evo run` uses without a job file: bench.rastrigin in 10 dimensions, 4 steady-state
/// demes of 50 in a ring, 40 000 evaluations. It validates against the built-in problems.
std::string default_job_text();

}  // namespace evo::coordinator
