#pragma once
// The evo subcommands; each returns the process exit code.

namespace evo::cli {

int run_command(int argc, char** argv);          // evo run [JOB] [--workers N]
int coordinator_command(int argc, char** argv);  // evo coordinator JOB [--resume]
int worker_command(int argc, char** argv);       // evo worker [--jobs a,b] [--procs N]
int monitor_command(int argc, char** argv);      // evo monitor [--jsonl] [--job J]
int status_command(int argc, char** argv);       // evo status [--job J]
int validate_command(int argc, char** argv);     // evo validate JOB...
int problems_command(int argc, char** argv);     // evo problems

/// Exit codes: 0 success, 1 the job failed or was interrupted, 2 bad input (usage, job file).
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailed = 1;
inline constexpr int kExitBadInput = 2;

}  // namespace evo::cli
