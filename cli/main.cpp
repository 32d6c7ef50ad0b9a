// evo: the command-line entry point. Dispatches to the subcommands in cli/commands.hpp.
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <spdlog/version.h>

#include <cstdio>
#include <cstdlib>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <string>
#include <utility>

#include "algorithms/contracts.hpp"
#include "cli/commands.hpp"
#include "cli/environment.hpp"
#include "transport/participant.hpp"

namespace {

// One block of the usage text per command, in the order `evo --help` lists them.
struct CommandHelp {
  const char* name;
  const char* text;
};
const CommandHelp kCommands[] = {
    {"run", R"(  run [JOB] [--workers N] [--run-dir DIR] [--resume | --overwrite] [--window W] [--quiet] [--json]
      [--seed-from RUN [--whole-population]] [--set FIELD.PATH=VALUE]...
        run a job with a coordinator and N local worker processes (default 2) over DDS
        (--workers 0: none, the job waits for `evo worker`s that attach);
        without JOB, the embedded default (bench.rastrigin, 4 demes in a ring);
        the run folder is DIR (default runs/NAME); one that holds an earlier run is refused
        unless --resume continues it or --overwrite replaces it;
        prints the result on stdout: "NAME: STATE, E of B evaluations, best F, T s, run
        folder DIR" (--json: one JSON object); logs go to stderr (--quiet: warnings only);
        --set changes one field of the job file for this run (docs/commands.md);
        --seed-from RUN seeds every deme from RUN's best genome (initial_population.from_run),
        with --whole-population from RUN's final population, deme by deme)"},
    {"coordinator", R"(  coordinator JOB [--run-dir DIR] [--resume | --restartable | --overwrite] [--shard K]
      [--quiet] [--json] [--seed-from RUN [--whole-population]] [--set FIELD.PATH=VALUE]...
        run only the coordinator of a job; workers attach from anywhere on the domain;
        the run folder and the result line are as for `evo run`;
        --restartable (supervisors) resumes if the run folder has a checkpoint, else starts,
        and exits 2 if the folder holds another job's run (the job file changed);
        --shard K runs shard K of a job with sharding.shards (run folder runs/NAME.sK);
        `evo run` runs every shard of a sharded job in one process (RUN_DIR/sK))"},
    {"worker", R"(  worker [--jobs A,B] [--name NAME] [--window W] [--procs N] [--exit-when-done]
         [--idle-exit SECONDS] [--lost-grace SECONDS] [--heartbeat SECONDS] [--lease SECONDS]
         [--operator [--gait-out FILE] [--t-sg SECONDS]]
        serve jobs: ask for work, evaluate, report (N processes with --procs); a job whose
        coordinator is unreachable is kept --lost-grace seconds (default 120); heartbeats
        every --heartbeat seconds (default 0.5; 2-5 at thousands of workers); --lease asks
        for a longer lease per task than the job's; with --operator a person evaluates each
        genome on the robot and types the outcome (one task at a time, lease 900 s))"},
    {"monitor", R"(  monitor [--job J] [--jsonl] [--duration SECONDS] [--until-done]
        live view of demes, workers and migrations (q quits); --jsonl prints every sample
        as a JSON line {"topic": ..., "message": {...}} instead)"},
    {"status", R"(  status [--job J] [--wait SECONDS]
        one JSON line per job seen on the domain within --wait seconds (default 1.5);
        exit 1, saying where it looked, if none)"},
    {"validate", R"(  validate JOB...
        check job files; errors name the file, line and field)"},
    {"problems", R"(  problems [NAME...] [--markdown]
        list the problems (built in and from plugins); with NAME, what its job file says
        (genome, every parameter's type, default, range, unit and meaning); --markdown
        prints the whole catalogue (docs/problems.md))"},
    {"replay", R"(  replay RUN_DIR [--out DIR] [--seed S] [--duration SECONDS] [--schedule EVENTS] [--switch-to GENOME]
  replay JOB_FILE|RUN_DIR GENOME_FILE [--out DIR] [--seed S] [...]
        re-simulate a run's best genome (or a BestIndividual/Genome text proto) with
        recording: prints fitness and measures, writes best_path.{svg,csv,json} to DIR
        (default RUN_DIR, or the genome file's folder); problems without a simulation
        have nothing to replay (exit 0); cpg.biped14: --schedule "10 bias=0.7; 20 stop;
        25 go; 30 time=1.3; 40 switch" modulates the gait (thesis §5.5.2), --switch-to names
        the genome `switch` changes to; writes best_path_speed.svg and best_path_joints.svg)"},
    {"report", R"(  report RUN_DIR
        (re)write RUN_DIR/report.html: summary, fitness per deme, migrations, worker
        utilisation, best individual (written at the end of every job; no network needed))"},
    {"experiment", R"(  experiment SET [--workers N] [--out DIR] [--window W] [--quiet] [--dry-run]
        run every method of an experiment set `runs` times (seeds 1..runs) as `evo run`
        does; writes DIR/table.md, DIR/table.csv (runs, mean and max best, 95% CI
        half-width) and DIR/best_vs_evaluations.svg (default DIR experiments/<SET name>).
        SET lines ('#' comments): "method LABEL JOB_FILE" (relative to the set file's
        folder if not found as given), "runs N" (default 1), "budget EVALUATIONS"
        (overrides budget.evaluations); "stage LABEL JOB_FILE" lines form one chain, each
        stage after the first seeded from the previous stage's run of the same seed (its
        job's initial_population.from_run replaced by DIR/PREVIOUS/seedN))"}};

const char* const kNotes = R"(Secure mode (any command that uses DDS): --security DIR --identity NAME, with DIR made by
deploy/security/make-identities.sh; NAME is coordinator, workerN or monitorN, and its grant
decides which topics the process may publish and read (`evo run` uses the identity
coordinator for itself and worker1, worker2, ... for its local workers).

Plugins (any command): --plugin PATH (repeatable) loads a problem plugin, a shared library
built against this evo (docs/plugins.md); EVO_PLUGIN_PATH (colon-separated files or folders
of *.so) loads more. --plugin paths are added to EVO_PLUGIN_PATH, so the workers `evo run`
starts load them too.

Environment: CYCLONEDDS_URI (DDS configuration, see deploy/; unset: loopback, this host only,
for every command), EVO_DDS_DOMAIN (domain id),
EVO_DDS_SECURITY / EVO_DDS_IDENTITY (secure mode, as the flags), EVO_PLUGIN_PATH (plugins),
EVO_DATA_DIR (arenas, models), EVO_LOG_LEVEL (trace, debug, info, warn, error, critical, off).

Exit codes: 0 done, 1 failed, 2 bad input (the message names the file, line or field).
)";

// The usage of every command (`evo --help`) or of one (`evo COMMAND --help`), to `out`.
void print_usage(std::FILE* out, const char* only = nullptr) {
  std::fputs("usage: evo COMMAND [options]   (evo COMMAND --help: one command; evo --version)\n\n", out);
  for (const CommandHelp& command : kCommands) {
    if (only != nullptr && std::strcmp(only, command.name) != 0) continue;
    std::fputs(command.text, out);
    std::fputs("\n", out);
  }
  std::fputs("\n", out);
  std::fputs(kNotes, out);
}

bool is_command(const std::string& name) {
  for (const CommandHelp& command : kCommands) {
    if (name == command.name) return true;
  }
  return false;
}


// Takes the global secure-mode flags (--security DIR, --identity NAME, also as --x=value) out
// of argv and puts them into the environment, where the transport (and child processes) find
// them. Returns false if a flag lacks its value.
bool take_security_flags(int& argc, char** argv) {
  int out = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    bool taken = false;
    for (const auto& [flag, variable] : {std::pair{"--security", "EVO_DDS_SECURITY"},
                                         std::pair{"--identity", "EVO_DDS_IDENTITY"}}) {
      const std::string name(flag);
      if (arg == name) {
        if (i + 1 >= argc) {
          spdlog::error("{} needs a value", name);
          return false;
        }
        ::setenv(variable, argv[++i], 1);
        taken = true;
      } else if (arg.rfind(name + "=", 0) == 0) {
        ::setenv(variable, arg.substr(name.size() + 1).c_str(), 1);
        taken = true;
      }
    }
    if (!taken) argv[out++] = argv[i];
  }
  argc = out;
  argv[argc] = nullptr;
  return true;
}

// Takes every --plugin PATH (also --plugin=PATH) out of argv and appends PATH, made absolute,
// to EVO_PLUGIN_PATH, where sim::process_problems() and child processes find it. Returns false
// if a flag lacks its value.
bool take_plugin_flags(int& argc, char** argv) {
  std::string plugin_path;
  if (const char* existing = std::getenv("EVO_PLUGIN_PATH")) plugin_path = existing;
  int out = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    std::string value;
    if (arg == "--plugin") {
      if (i + 1 >= argc) {
        spdlog::error("--plugin needs a value: the path of a plugin (a .so)");
        return false;
      }
      value = argv[++i];
    } else if (arg.rfind("--plugin=", 0) == 0) {
      value = arg.substr(9);
    } else {
      argv[out++] = argv[i];
      continue;
    }
    std::error_code error;
    const auto absolute = std::filesystem::absolute(value, error);
    plugin_path += (plugin_path.empty() ? "" : ":") + (error ? value : absolute.string());
  }
  argc = out;
  argv[argc] = nullptr;
  if (!plugin_path.empty()) ::setenv("EVO_PLUGIN_PATH", plugin_path.c_str(), 1);
  return true;
}

// `evo --version`: this build and the libraries it was built with.
void print_version() {
  std::printf("evo %s (commit %s, %s build)\n", EVO_VERSION, EVO_COMMIT, EVO_BUILD_TYPE);
  std::printf("protobuf %s, Cyclone DDS %s, ODE %s, spdlog %d.%d.%d\n", EVO_PROTOBUF_VERSION,
              EVO_CYCLONEDDS_VERSION, EVO_ODE_VERSION, SPDLOG_VER_MAJOR, SPDLOG_VER_MINOR, SPDLOG_VER_PATCH);
}

// EVO_LOG_LEVEL's level (check_environment has refused a name spdlog lacks).
void set_log_level() {
  const char* level = std::getenv("EVO_LOG_LEVEL");
  if (level == nullptr || *level == '\0') return;
  spdlog::set_level(spdlog::level::from_str(level));
}

}  // namespace

int main(int argc, char** argv) {
  // A file-size limit (ulimit -f) makes a write fail with EFBIG, which the run folder reports
  // naming the file, instead of killing the process with SIGXFSZ.
  std::signal(SIGXFSZ, SIG_IGN);
  // Logs go to stderr: stdout carries data (monitor --jsonl, status, validate).
  spdlog::set_default_logger(spdlog::stderr_color_mt("evo"));
  try {
    evo::cli::check_environment(false);
  } catch (const evo::InvalidInput& error) {
    std::fprintf(stderr, "%s\n", error.what());  // before the log level is known
    return evo::cli::kExitBadInput;
  }
  set_log_level();
  spdlog::set_pattern("%H:%M:%S.%e %^%l%$ [%P] %v");
  if (!take_security_flags(argc, argv) || !take_plugin_flags(argc, argv)) {
    return evo::cli::kExitBadInput;
  }
  if (argc < 2) {
    print_usage(stderr);
    return evo::cli::kExitBadInput;
  }
  const std::string command = argv[1];
  if (command == "--help" || command == "-h" || command == "help") {
    print_usage(stdout);
    return evo::cli::kExitOk;
  }
  if (command == "--version" || command == "version") {
    print_version();
    return evo::cli::kExitOk;
  }
  if (!is_command(command)) {
    std::fprintf(stderr, "evo: unknown command '%s'\n\n", command.c_str());
    print_usage(stderr);
    return evo::cli::kExitBadInput;
  }
  for (int i = 2; i < argc; ++i) {
    if (std::strcmp(argv[i], "--help") == 0 || std::strcmp(argv[i], "-h") == 0) {
      print_usage(stdout, command.c_str());
      return evo::cli::kExitOk;
    }
  }
  // Without CYCLONEDDS_URI, every command that uses DDS stays on this host's loopback, so a
  // job `evo run` starts is found by `evo monitor`, `evo status` and `evo worker` as they are.
  const bool uses_dds = command == "run" || command == "coordinator" || command == "worker" ||
                        command == "monitor" || command == "status" || command == "experiment";
  try {
    // The DDS variables, also those --security and --identity set, before any DDS entity.
    if (uses_dds) evo::cli::check_environment(true);
  } catch (const evo::InvalidInput& error) {
    spdlog::error("{}", error.what());
    return evo::cli::kExitBadInput;
  }
  bool quiet = false;  // --quiet: the command lowers the log to warnings; so does this note
  for (int i = 2; i < argc; ++i) quiet = quiet || std::strcmp(argv[i], "--quiet") == 0;
  if (uses_dds && evo::transport::default_to_loopback() &&
      (command == "coordinator" || command == "worker") && !quiet) {
    spdlog::info("CYCLONEDDS_URI is unset: DDS on loopback, this host only (set CYCLONEDDS_URI "
                 "to reach other hosts: docs/cluster.md)");
  }
  try {
    if (command == "run") return evo::cli::run_command(argc, argv);
    if (command == "coordinator") return evo::cli::coordinator_command(argc, argv);
    if (command == "worker") return evo::cli::worker_command(argc, argv);
    if (command == "monitor") return evo::cli::monitor_command(argc, argv);
    if (command == "status") return evo::cli::status_command(argc, argv);
    if (command == "validate") return evo::cli::validate_command(argc, argv);
    if (command == "problems") return evo::cli::problems_command(argc, argv);
    if (command == "replay") return evo::cli::replay_command(argc, argv);
    if (command == "experiment") return evo::cli::experiment_command(argc, argv);
    if (command == "report") return evo::cli::report_command(argc, argv);
  } catch (const evo::InvalidInput& error) {
    spdlog::error("{}", error.what());
    return evo::cli::kExitBadInput;
  } catch (const std::exception& error) {
    spdlog::error("{}", error.what());
    return evo::cli::kExitFailed;
  }
  return evo::cli::kExitBadInput;  // is_command and the dispatch above list the same commands
}
