#include "coordinator/job_override.hpp"

#include "algorithms/contracts.hpp"
#include "algorithms/field_path.hpp"
#include "algorithms/input_limits.hpp"

namespace evo::coordinator {

void set_job_field(proto::JobSpec& spec, const std::string& path, const std::string& value) {
  // The value is parsed as text format: bounded as a job file's text is, before parsing.
  if (path.size() + value.size() > limits::kMaxSetArgumentBytes) {
    throw InvalidInput(path.substr(0, 64) + ": " + std::to_string(path.size() + value.size()) +
                       " bytes of path and value, above the limit of " +
                       std::to_string(limits::kMaxSetArgumentBytes) +
                       " (write a larger change into the job file)");
  }
  algorithms::set_field(spec, path, value);  // unchanged when it throws
  // A new seed source replaces the seed the loader read from the old one.
  if (path == "initial_population.from_run" || path == "initial_population.genome_file") {
    spec.mutable_initial_population()->clear_genome();
    spec.mutable_initial_population()->clear_population();
  }
}

}  // namespace evo::coordinator
