#include "coordinator/job_override.hpp"

#include "algorithms/field_path.hpp"

namespace evo::coordinator {

void set_job_field(proto::JobSpec& spec, const std::string& path, const std::string& value) {
  algorithms::set_field(spec, path, value);  // unchanged when it throws
  // A new seed source replaces the seed the loader read from the old one.
  if (path == "initial_population.from_run" || path == "initial_population.genome_file") {
    spec.mutable_initial_population()->clear_genome();
    spec.mutable_initial_population()->clear_population();
  }
}

}  // namespace evo::coordinator
