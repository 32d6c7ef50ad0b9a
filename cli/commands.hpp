#pragma once
// The evo subcommands; each returns the process exit code.

#include <cstdint>
#include <filesystem>
#include <string>

#include "cli/args.hpp"
#include "cli/command_line.hpp"
#include "coordinator/job_file.hpp"
#include "proto/evo.pb.h"

namespace evo::cli {

int run_command(int argc, char** argv);          // evo run [JOB] [--workers N]
int coordinator_command(int argc, char** argv);  // evo coordinator JOB [--resume]
int worker_command(int argc, char** argv);       // evo worker [--jobs a,b] [--procs N]
int monitor_command(int argc, char** argv);      // evo monitor [--jsonl] [--job J]
int status_command(int argc, char** argv);       // evo status [--job J]
int validate_command(int argc, char** argv);     // evo validate JOB...
int problems_command(int argc, char** argv);     // evo problems
int replay_command(int argc, char** argv);       // evo replay RUN_DIR | JOB GENOME [--out D]
int experiment_command(int argc, char** argv);   // evo experiment SET [--workers N] [--out D]

/// The evaluation seed of a replay unless --seed says otherwise.
inline constexpr std::uint64_t kReplaySeed = 0;

/// Builds the job's problem and writes `stem`.{csv,svg,json} of `genome` into `out_dir`
/// (Problem::write_replay); with `print`, first prints the fitness and measures to stdout.
/// False if the problem has nothing to replay. @throws InvalidInput for a bad genome.
bool replay_genome(const proto::JobSpec& spec, const proto::Genome& genome, std::uint64_t seed,
                   const std::filesystem::path& out_dir, const std::string& stem, bool print);
/// After a finished job: replays `run_dir`/best.textproto into `run_dir`/best_path.* if the
/// problem supports it, logging where the picture is; failures are logged, not thrown.
void replay_run_best(const proto::JobSpec& spec, const std::filesystem::path& run_dir);
/// `evo report RUN_DIR`: (re)writes the run folder's report.html.
int report_command(int argc, char** argv);

/// Exit codes: 0 success, 1 the job failed or was interrupted, 2 bad input (usage, job file).
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailed = 1;
inline constexpr int kExitBadInput = 2;

}  // namespace evo::cli
