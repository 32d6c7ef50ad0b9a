// Fuzz target: job files (text format or JSON) through load_job_from_text, the whole check a
// file gets before a run (problem, params, demes, engine, migration, budget), and `--set`
// overrides: a first line "PATH=VALUE" is applied to the embedded default job.
#include <cstddef>
#include <cstdint>
#include <string>

#include "algorithms/contracts.hpp"
#include "coordinator/job_file.hpp"
#include "coordinator/job_override.hpp"
#include "sim/problems/builtin.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    (void)evo::coordinator::load_job_from_text(text, "fuzz.textproto", evo::sim::builtin_problems());
  } catch (const evo::InvalidInput&) {
  }
  const auto newline = text.find('\n');
  const auto equals = text.find('=');
  if (equals != std::string::npos && equals < newline) {
    try {
      auto job = evo::coordinator::load_job_from_text(evo::coordinator::default_job_text(), "default",
                                                      evo::sim::builtin_problems());
      evo::coordinator::set_job_field(job.spec, text.substr(0, equals),
                                      text.substr(equals + 1, newline == std::string::npos
                                                                  ? std::string::npos
                                                                  : newline - equals - 1));
      (void)evo::coordinator::validate_job(job.spec, evo::sim::builtin_problems());
    } catch (const evo::InvalidInput&) {
    }
  }
  return 0;
}
