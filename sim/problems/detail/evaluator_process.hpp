#pragma once
// EvaluatorProcess: the user's evaluator program of the `external` problem, as a child
// process talking one line per message over its stdin/stdout (docs/external-evaluators.md).
//
// Contract:
//  - The child is started with posix_spawn (never a shell unless the argv says so), in its
//    working directory, with the worker's environment plus the configured entries. Its
//    stdin, stdout and stderr are pipes; stderr is forwarded to spdlog line by line at warn
//    level, prefixed with the problem's name and rate-limited (kMaxStderrLines per
//    kStderrWindowSeconds, then one note saying how many lines were suppressed).
//  - exchange() writes request lines and reads one reply line per request, in order, with
//    poll() and a deadline per request (measured from the write of that request's last
//    byte). Writing and reading interleave, so an evaluator that answers before it has read
//    every request never deadlocks against full pipes.
//  - On a timeout, an over-long line or EOF the child is killed (SIGKILL + waitpid) and the
//    exchange says why; the next exchange starts a new child, at most one spawn per
//    kRespawnSeconds (a program that dies at start does not make a busy loop).
//  - Nothing here throws on the child's behaviour: every failure is an error text naming the
//    command. The destructor kills the child.
//  - SIGPIPE: the first spawn sets the process's SIGPIPE disposition to ignored if it is the
//    default (a write to a dead child then fails with EPIPE); the child gets the default
//    disposition and an empty signal mask back.
// Not thread-safe: the owner serialises calls (the external problem holds a mutex).

#include <sys/types.h>

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace evo::sim::detail {

/// How to start an evaluator program.
struct EvaluatorCommand {
  std::string executable;              // the file to exec (absolute, or relative to cwd)
  std::vector<std::string> argv;       // argv[0] as written in the job
  std::string working_directory;       // empty: the worker's
  std::map<std::string, std::string> environment;  // added to / replacing the worker's
  std::string label;                   // the command as shown in errors, e.g. "python3 a.py"
  std::string log_prefix;              // stderr lines are logged as "<log_prefix>: <line>"
  std::size_t max_line_bytes{1u << 20};  // longest stdout line accepted (without '\n')
};

/// The outcome of one exchange: the replies read (in order, without '\n'), each one's wall
/// seconds (from its request's write or the previous reply, whichever came later), and, if
/// fewer replies than requests were read, why the next one did not come (the child has been
/// killed then).
struct Exchange {
  std::vector<std::string> replies;
  std::vector<double> seconds;
  std::string error;
};

/// A child process running an evaluator program. See the file comment for the contract.
class EvaluatorProcess {
 public:
  static constexpr int kMaxStderrLines = 20;
  static constexpr double kStderrWindowSeconds = 10.0;
  static constexpr double kRespawnSeconds = 0.1;

  explicit EvaluatorProcess(EvaluatorCommand command);
  ~EvaluatorProcess();
  EvaluatorProcess(const EvaluatorProcess&) = delete;
  EvaluatorProcess& operator=(const EvaluatorProcess&) = delete;

  /// Starts the child unless it runs; waits out the rest of kRespawnSeconds since the last
  /// spawn first. Returns "" or why it cannot be started (naming the command).
  std::string ensure_started();
  bool running() const { return pid_ > 0; }
  pid_t pid() const { return pid_; }

  /// Writes each of `requests` (one line each, '\n' included) and reads one reply line per
  /// request. `first_id` names the first request in error texts (the next ones count up).
  /// Starts the child if needed. Never throws on the child's behaviour.
  Exchange exchange(const std::vector<std::string>& requests, double timeout_seconds,
                    std::uint64_t first_id);

  /// Kills the child (SIGKILL + waitpid), forwarding what is left of its stderr. Returns how
  /// it ended, e.g. "exited with status 1", "was killed by signal 11" ("" if none ran).
  std::string kill();

  /// The command as shown in errors: "external evaluator 'python3 a.py'".
  std::string who() const { return "external evaluator '" + command_.label + "'"; }

 private:
  void close_pipes();
  void drain_stderr(bool final);
  void log_stderr_line(const std::string& line);
  std::string wait_exit(bool kill_first);

  EvaluatorCommand command_;
  pid_t pid_{-1};
  int stdin_fd_{-1};
  int stdout_fd_{-1};
  int stderr_fd_{-1};
  std::string stdout_buffer_;   // bytes read past the last full line
  std::string stderr_buffer_;
  std::chrono::steady_clock::time_point last_spawn_{};
  bool spawned_once_{false};
  // stderr rate limit
  std::chrono::steady_clock::time_point stderr_window_start_{};
  int stderr_lines_in_window_{0};
  std::uint64_t stderr_suppressed_{0};
};

/// Finds `name` on `path_list` (a PATH value) when it has no '/', else takes it relative to
/// `base` (if relative); returns the path of an executable regular file, or "" if none.
std::string find_executable(const std::string& name, const std::string& path_list,
                            const std::string& base);

}  // namespace evo::sim::detail
