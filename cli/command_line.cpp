#include "cli/command_line.hpp"

#include <map>

#include "algorithms/contracts.hpp"
#include "algorithms/input_limits.hpp"
#include "coordinator/dispatcher.hpp"
#include "coordinator/job_override.hpp"
#include "sim/plugins.hpp"

namespace evo::cli {
namespace {

// The options of one command; `ranges` bounds each numeric one (Args::integer / number).
struct CommandOptions {
  std::set<std::string> with_value;
  std::set<std::string> flags;
  std::map<std::string, Range> ranges;
};

constexpr double kMaxSeconds = 1e9;  // about 30 years: "never" for a duration flag

const std::map<std::string, CommandOptions>& table() {
  static const std::map<std::string, CommandOptions> commands = {
      {"run",
       {{"workers", "run-dir", "window", "set", "seed-from"},
        {"resume", "overwrite", "quiet", "json", "whole-population"},
        {{"workers", {Range::kInteger, 0, 512}}, {"window", {Range::kInteger, 1, 4096}}}}},
      {"coordinator",
       {{"run-dir", "set", "shard", "seed-from"},
        {"resume", "restartable", "overwrite", "quiet", "json", "whole-population"},
        {{"shard", {Range::kInteger, 0, limits::kMaxDemes - 1}}}}},
      {"worker",
       {{"jobs", "name", "window", "procs", "idle-exit", "lost-grace", "heartbeat", "lease",
         "gait-out", "t-sg"},
        {"exit-when-done", "operator"},
        {{"window", {Range::kInteger, 1, 4096}},
         {"procs", {Range::kInteger, 1, 256}},
         {"idle-exit", {Range::kReal, 0.0, kMaxSeconds}},
         {"lost-grace", {Range::kReal, 0.0, kMaxSeconds}},
         {"heartbeat", {Range::kReal, 0.1, 30.0}},
         {"lease", {Range::kReal, 1.0, coordinator::kMaxWorkerLeaseSeconds}},
         {"t-sg", {Range::kReal, 1e-3, 1e6}}}}},
      {"monitor",
       {{"job", "duration"}, {"jsonl", "until-done"},
        {{"duration", {Range::kReal, 0.0, kMaxSeconds}}}}},
      {"status", {{"job", "wait"}, {}, {{"wait", {Range::kReal, 0.1, 600.0}}}}},
      {"validate", {{}, {}, {}}},
      {"problems", {{}, {"markdown"}, {}}},
      {"replay",
       {{"out", "seed", "set", "duration", "schedule", "switch-to"}, {},
        {{"seed", {Range::kUnsigned, 0, 0}}, {"duration", {Range::kReal, 1e-3, 1e7}}}}},
      {"report", {{}, {}, {}}},
      {"experiment",
       {{"workers", "out", "window"}, {"quiet", "dry-run"},
        {{"workers", {Range::kInteger, 0, 512}}, {"window", {Range::kInteger, 1, 4096}}}}},
  };
  return commands;
}

// Options naming a folder or file: an empty value names nothing.
const std::set<std::string>& path_options() {
  static const std::set<std::string> paths = {"run-dir", "out", "seed-from", "gait-out",
                                              "switch-to"};
  return paths;
}

void check_names(const Args& args) {
  if (const auto name = args.value("name"); name && !coordinator::is_valid_worker_name(*name)) {
    throw InvalidInput("--name: '" + name->substr(0, 128) +
                       "' is not a worker name (1 to " +
                       std::to_string(limits::kMaxWorkerNameLength) +
                       " characters of A-Z a-z 0-9 _ . -)");
  }
  if (const auto jobs = args.value("jobs")) {
    const auto names = split_list(*jobs);
    if (names.size() > limits::kMaxListEntries) {
      throw InvalidInput("--jobs: " + std::to_string(names.size()) + " jobs, above the limit of " +
                         std::to_string(limits::kMaxListEntries));
    }
    for (const std::string& job : names) {
      if (!coordinator::is_valid_job_name(job)) {
        throw InvalidInput("--jobs: '" + job.substr(0, 128) +
                           "' is not a job name (1 to 64 characters of A-Z a-z 0-9 _ . -)");
      }
    }
  }
  if (const auto job = args.value("job"); job && !coordinator::is_valid_job_name(*job)) {
    throw InvalidInput("--job: '" + job->substr(0, 128) +
                       "' is not a job name (1 to 64 characters of A-Z a-z 0-9 _ . -)");
  }
}

}  // namespace

const std::vector<std::string>& command_names() {
  static const std::vector<std::string> names = {"run",    "coordinator", "worker", "monitor",
                                                 "status", "validate",    "problems", "replay",
                                                 "report", "experiment"};
  return names;
}

Args parse_command_line(const std::string& command, int argc, char** argv) {
  const auto it = table().find(command);
  if (it == table().end()) throw InvalidInput("unknown command '" + command.substr(0, 64) + "'");
  const CommandOptions& options = it->second;
  Args args(argc, argv, 2, options.with_value, options.flags, options.ranges);
  for (const auto& [name, range] : options.ranges) args.check_range(name);
  for (const std::string& name : path_options()) {
    if (const auto value = args.value(name); value && value->empty()) {
      throw InvalidInput("--" + name + ": empty; give a folder or file name" +
                         (name == "run-dir" ? " (unset: runs/NAME)" : ""));
    }
  }
  check_names(args);
  const auto sets = args.values("set");
  if (sets.size() > limits::kMaxSetArguments) {
    throw InvalidInput("--set: " + std::to_string(sets.size()) + " overrides, above the limit of " +
                       std::to_string(limits::kMaxSetArguments) +
                       " (write larger changes into the job file)");
  }
  for (const std::string& assignment : sets) {
    if (assignment.size() > limits::kMaxSetArgumentBytes) {
      throw InvalidInput("--set " + assignment.substr(0, 64) + "...: " +
                         std::to_string(assignment.size()) + " bytes, above the limit of " +
                         std::to_string(limits::kMaxSetArgumentBytes));
    }
    const auto eq = assignment.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == assignment.size()) {
      throw InvalidInput("--set " + assignment + ": expected FIELD.PATH=VALUE");
    }
  }
  return args;
}

void apply_set_options(const Args& args, coordinator::LoadedJob& job) {
  const auto sets = args.values("set");
  if (sets.empty()) return;
  for (const std::string& assignment : sets) {
    const auto eq = assignment.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == assignment.size()) {
      throw InvalidInput("--set " + assignment.substr(0, 256) + ": expected FIELD.PATH=VALUE");
    }
    try {
      coordinator::set_job_field(job.spec, assignment.substr(0, eq), assignment.substr(eq + 1));
    } catch (const InvalidInput& error) {
      throw InvalidInput("--set " + assignment.substr(0, 256) + ": " + error.what());
    }
  }
  try {
    coordinator::resolve_initial_population(job.spec, sim::process_problems());
    job.schema = coordinator::validate_job(job.spec, sim::process_problems());
  } catch (const InvalidInput& error) {
    throw InvalidInput("--set: " + std::string(error.what()));
  } catch (const std::exception& error) {
    // Not expected from validation, but an override must never take the process down.
    throw InvalidInput("--set: " + std::string(error.what()));
  }
}

}  // namespace evo::cli
