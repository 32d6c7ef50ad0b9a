#include "coordinator/job_override.hpp"

#include "algorithms/field_path.hpp"

namespace evo::coordinator {

void set_job_field(proto::JobSpec& spec, const std::string& path, const std::string& value) {
  proto::JobSpec copy = spec;
  algorithms::set_field(copy, path, value);
  // A new seed source replaces the seed the loader read from the old one.
  if (path == "initial_population.from_run" || path == "initial_population.genome_file") {
    copy.mutable_initial_population()->clear_genome();
    copy.mutable_initial_population()->clear_population();
  }
  spec = std::move(copy);
}

}  // namespace evo::coordinator
