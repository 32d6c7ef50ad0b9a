// evo: the command-line entry point. Dispatches to the subcommands in cli/commands.hpp.
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "algorithms/contracts.hpp"
#include "cli/commands.hpp"

namespace {

const char* const kUsage = R"(usage: evo COMMAND [options]

  run [JOB] [--workers N] [--run-dir DIR] [--resume] [--window W] [--quiet]
        run a job with a coordinator and N local worker processes (default 2) over DDS;
        without JOB, the embedded default (bench.rastrigin, 4 demes in a ring)
  coordinator JOB [--run-dir DIR] [--resume] [--quiet]
        run only the coordinator of a job; workers attach from anywhere on the domain
  worker [--jobs A,B] [--name NAME] [--window W] [--procs N] [--exit-when-done]
         [--idle-exit SECONDS] [--operator [--gait-out FILE] [--t-sg SECONDS]]
        serve jobs: ask for work, evaluate, report (N processes with --procs); with
        --operator a person evaluates each genome on the robot and types the outcome
  monitor [--job J] [--jsonl] [--duration SECONDS] [--until-done]
        live view of demes, workers and migrations
  status [--job J] [--wait SECONDS]
        one-shot status of the jobs on the domain
  validate JOB...
        check job files; errors name the file, line and field
  problems
        list the built-in problems
  replay RUN_DIR [--out DIR] [--seed S]
  replay JOB_FILE GENOME_FILE [--out DIR] [--seed S]
        re-simulate a run's best genome (or a BestIndividual/Genome text proto) with
        recording: prints fitness and measures, writes best_path.{svg,csv,json} to DIR
        (default RUN_DIR, or the genome file's folder); problems without a simulation
        have nothing to replay (exit 0)
  experiment SET [--workers N] [--out DIR] [--window W] [--quiet]
        run every method of an experiment set `runs` times (seeds 1..runs) as `evo run`
        does; writes DIR/table.md, DIR/table.csv (runs, mean and max best, 95% CI
        half-width) and DIR/best_vs_evaluations.svg (default DIR experiments/<SET name>).
        SET lines ('#' comments): "method LABEL JOB_FILE" (relative to the set file's
        folder if not found as given), "runs N" (default 1), "budget EVALUATIONS"
        (overrides budget.evaluations)

Environment: CYCLONEDDS_URI (DDS configuration; see deploy/), EVO_DDS_DOMAIN (domain id),
EVO_LOG_LEVEL (trace, debug, info, warn, error).
)";

}  // namespace

int main(int argc, char** argv) {
  // Logs go to stderr: stdout carries data (monitor --jsonl, status, validate).
  spdlog::set_default_logger(spdlog::stderr_color_mt("evo"));
  if (const char* level = std::getenv("EVO_LOG_LEVEL")) {
    spdlog::set_level(spdlog::level::from_str(level));
  }
  spdlog::set_pattern("%H:%M:%S.%e %^%l%$ [%P] %v");
  if (argc < 2 || std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "help") == 0) {
    std::fputs(kUsage, argc < 2 ? stderr : stdout);
    return argc < 2 ? evo::cli::kExitBadInput : evo::cli::kExitOk;
  }
  const std::string command = argv[1];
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
  } catch (const evo::InvalidInput& error) {
    spdlog::error("{}", error.what());
    return evo::cli::kExitBadInput;
  } catch (const std::exception& error) {
    spdlog::error("{}", error.what());
    return evo::cli::kExitFailed;
  }
  spdlog::error("unknown command '{}'\n{}", command, kUsage);
  return evo::cli::kExitBadInput;
}
