#pragma once
// The options of every evo command in one table, and the checks every value gets before a
// command does anything with it: numbers in their ranges, names in their alphabets, folders
// not empty, `--set` overrides well formed and bounded (algorithms/input_limits.hpp). A bad
// value is an InvalidInput naming the option and what it may be (exit 2).

#include <string>
#include <vector>

#include "cli/args.hpp"
#include "coordinator/job_file.hpp"

namespace evo::cli {

/// The commands `evo COMMAND` knows, in `evo --help` order.
const std::vector<std::string>& command_names();

/// Parses and checks the options of `evo COMMAND` in `argv[2..argc)` (argv[1] is the
/// command): unknown options, missing values, numbers outside their ranges or not numbers,
/// empty folders, invalid worker and job names, malformed or oversized --set. Nothing is
/// loaded or started. @throws InvalidInput naming the option.
Args parse_command_line(const std::string& command, int argc, char** argv);

/// Applies every `--set FIELD.PATH=VALUE` of `args` to the job (coordinator/job_override.hpp)
/// and validates it again. @throws InvalidInput "--set ...: field: message".
void apply_set_options(const Args& args, coordinator::LoadedJob& job);

}  // namespace evo::cli
