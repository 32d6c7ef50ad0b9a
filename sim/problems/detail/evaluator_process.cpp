#include "sim/problems/detail/evaluator_process.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <spdlog/spdlog.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <sstream>
#include <thread>

extern char** environ;

namespace evo::sim::detail {
namespace {

using Clock = std::chrono::steady_clock;
constexpr std::size_t kReadChunk = 64 * 1024;
constexpr std::size_t kMaxStderrLineBytes = 4096;  // longer stderr lines are cut for the log
constexpr double kExitGraceSeconds = 0.2;          // after EOF, before SIGKILL

double seconds_between(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

// A write to a pipe whose reader is gone raises SIGPIPE, which would end the worker: ignore
// it once, process-wide, unless somebody installed a handler of their own.
void ignore_sigpipe_once() {
  static std::once_flag once;
  std::call_once(once, [] {
    struct sigaction current {};
    if (::sigaction(SIGPIPE, nullptr, &current) == 0 && current.sa_handler == SIG_DFL) {
      struct sigaction ignore {};
      ignore.sa_handler = SIG_IGN;
      sigemptyset(&ignore.sa_mask);
      ::sigaction(SIGPIPE, &ignore, nullptr);
    }
  });
}

void set_nonblocking(int fd) {
  const int flags = ::fcntl(fd, F_GETFL);
  if (flags >= 0) ::fcntl(fd, F_SETFL, flags | O_NONBLOCK);
}

void close_fd(int& fd) {
  if (fd >= 0) ::close(fd);
  fd = -1;
}

std::string describe_status(int status) {
  if (WIFEXITED(status)) return "exited with status " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    const char* name = ::sigabbrev_np(sig);
    return "was killed by signal " + std::to_string(sig) +
           (name != nullptr ? " (SIG" + std::string(name) + ")" : std::string());
  }
  return "ended (status " + std::to_string(status) + ")";
}

std::string format_seconds(double s) {
  std::ostringstream out;
  out << s;
  return out.str();
}

}  // namespace

std::string find_executable(const std::string& name, const std::string& path_list,
                            const std::string& base) {
  namespace fs = std::filesystem;
  if (name.empty()) return {};
  const auto usable = [](const fs::path& p) {
    struct stat st {};
    return ::stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(p.c_str(), X_OK) == 0;
  };
  std::error_code ec;
  if (name.find('/') != std::string::npos) {
    fs::path p(name);
    if (p.is_relative() && !base.empty()) p = fs::path(base) / p;
    return usable(p) ? fs::absolute(p, ec).string() : std::string();
  }
  std::size_t start = 0;
  while (start <= path_list.size()) {
    std::size_t end = path_list.find(':', start);
    if (end == std::string::npos) end = path_list.size();
    const std::string dir = path_list.substr(start, end - start);
    const fs::path p = fs::path(dir.empty() ? "." : dir) / name;
    if (usable(p)) return fs::absolute(p, ec).string();
    start = end + 1;
  }
  return {};
}

EvaluatorProcess::EvaluatorProcess(EvaluatorCommand command) : command_(std::move(command)) {}

EvaluatorProcess::~EvaluatorProcess() {
  kill();
  if (stderr_suppressed_ > 0) {
    spdlog::warn("{}: {} lines of evaluator stderr suppressed", command_.log_prefix,
                 stderr_suppressed_);
  }
}

std::string EvaluatorProcess::ensure_started() {
  if (pid_ > 0) return {};
  ignore_sigpipe_once();
  // A program that dies at start must not be respawned in a busy loop.
  if (spawned_once_) {
    const double since = seconds_between(last_spawn_, Clock::now());
    if (since < kRespawnSeconds) {
      std::this_thread::sleep_for(std::chrono::duration<double>(kRespawnSeconds - since));
    }
  }
  spawned_once_ = true;
  last_spawn_ = Clock::now();

  int in[2] = {-1, -1};
  int out[2] = {-1, -1};
  int err[2] = {-1, -1};
  if (::pipe2(in, O_CLOEXEC) != 0 || ::pipe2(out, O_CLOEXEC) != 0 ||
      ::pipe2(err, O_CLOEXEC) != 0) {
    const std::string why = std::strerror(errno);
    for (int* p : {in, out, err}) {
      close_fd(p[0]);
      close_fd(p[1]);
    }
    return who() + " cannot be started: pipe: " + why;
  }

  // The environment: the worker's, with the configured entries added or replaced.
  std::vector<std::string> env_strings;
  for (char** e = environ; e != nullptr && *e != nullptr; ++e) {
    const std::string entry(*e);
    const std::string key = entry.substr(0, entry.find('='));
    if (command_.environment.count(key) == 0) env_strings.push_back(entry);
  }
  for (const auto& [key, value] : command_.environment) env_strings.push_back(key + "=" + value);
  std::vector<char*> envp;
  for (auto& s : env_strings) envp.push_back(s.data());
  envp.push_back(nullptr);
  std::vector<std::string> argv_strings = command_.argv;
  std::vector<char*> argv;
  for (auto& s : argv_strings) argv.push_back(s.data());
  argv.push_back(nullptr);

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, in[0], 0);
  posix_spawn_file_actions_adddup2(&actions, out[1], 1);
  posix_spawn_file_actions_adddup2(&actions, err[1], 2);
  posix_spawn_file_actions_addclosefrom_np(&actions, 3);  // no DDS socket leaks to the child
  if (!command_.working_directory.empty()) {
    posix_spawn_file_actions_addchdir_np(&actions, command_.working_directory.c_str());
  }
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t none;
  sigemptyset(&none);
  posix_spawnattr_setsigmask(&attr, &none);  // the CLI blocks SIGINT/SIGTERM; not for the child
  sigset_t defaults;
  sigemptyset(&defaults);
  for (const int sig : {SIGPIPE, SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGCHLD}) sigaddset(&defaults, sig);
  posix_spawnattr_setsigdefault(&attr, &defaults);
  posix_spawnattr_setpgroup(&attr, 0);  // its own group: a kill reaches what it started too
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF |
                                      POSIX_SPAWN_SETPGROUP);
  pid_t pid = -1;
  const int rc = ::posix_spawn(&pid, command_.executable.c_str(), &actions, &attr, argv.data(),
                               envp.data());
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attr);
  close_fd(in[0]);
  close_fd(out[1]);
  close_fd(err[1]);
  if (rc != 0) {
    close_fd(in[1]);
    close_fd(out[0]);
    close_fd(err[0]);
    std::string where;
    if (!command_.working_directory.empty()) where = " in " + command_.working_directory;
    return who() + " cannot be started" + where + ": " + std::strerror(rc);
  }
  pid_ = pid;
  stdin_fd_ = in[1];
  stdout_fd_ = out[0];
  stderr_fd_ = err[0];
  for (const int fd : {stdin_fd_, stdout_fd_, stderr_fd_}) set_nonblocking(fd);
  stdout_buffer_.clear();
  stderr_buffer_.clear();
  spdlog::debug("{}: started {} (pid {})", command_.log_prefix, who(), pid_);
  return {};
}

Exchange EvaluatorProcess::exchange(const std::vector<std::string>& requests,
                                    double timeout_seconds, std::uint64_t first_id) {
  Exchange result;
  if (requests.empty()) return result;
  if (std::string error = ensure_started(); !error.empty()) {
    result.error = std::move(error);
    return result;
  }
  std::string pending;
  std::vector<std::size_t> ends;  // offset just past each request in `pending`
  for (const auto& r : requests) {
    pending += r;
    ends.push_back(pending.size());
  }
  const std::size_t n = requests.size();
  const auto start = Clock::now();
  std::vector<Clock::time_point> written_at(n, start);
  std::size_t written = 0;
  std::size_t stamped = 0;  // requests written completely
  bool stdin_open = true;
  Clock::time_point last_reply_at = start;
  const auto timeout = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(timeout_seconds));
  const auto fail = [&](const std::string& why) {
    result.error = why;
    kill();
  };
  const auto request_id = [&](std::size_t i) { return std::to_string(first_id + i); };

  while (result.replies.size() < n) {
    // Complete lines first.
    while (result.replies.size() < n) {
      const std::size_t nl = stdout_buffer_.find('\n');
      if (nl == std::string::npos) break;
      std::string line = stdout_buffer_.substr(0, nl);
      stdout_buffer_.erase(0, nl + 1);
      if (!line.empty() && line.back() == '\r') line.pop_back();
      const std::size_t i = result.replies.size();
      if (line.size() > command_.max_line_bytes) {
        fail(who() + " wrote a line of " + std::to_string(line.size()) +
             " bytes (max_line_bytes " + std::to_string(command_.max_line_bytes) +
             ") in reply to request " + request_id(i) + "; killed");
        return result;
      }
      // Its own cost: since its write or the previous reply, whichever came later (the
      // program answers in order, so the seconds of a batch add up to its wall time).
      const auto now = Clock::now();
      result.replies.push_back(std::move(line));
      result.seconds.push_back(seconds_between(std::max(written_at[i], last_reply_at), now));
      last_reply_at = now;
    }
    if (result.replies.size() >= n) break;
    const std::size_t i = result.replies.size();
    if (stdout_buffer_.size() > command_.max_line_bytes) {
      fail(who() + " wrote a line longer than max_line_bytes (" +
           std::to_string(command_.max_line_bytes) + ") in reply to request " + request_id(i) +
           "; killed");
      return result;
    }
    const auto now = Clock::now();
    const auto deadline = (i < stamped ? written_at[i] : start) + timeout;
    if (now >= deadline) {
      fail(who() + " did not answer request " + request_id(i) + " within " +
           format_seconds(timeout_seconds) + " s (timeout_seconds); killed");
      return result;
    }
    pollfd fds[3];
    nfds_t count = 0;
    fds[count++] = {stdout_fd_, POLLIN, 0};
    const int err_index = stderr_fd_ >= 0 ? static_cast<int>(count) : -1;
    if (stderr_fd_ >= 0) fds[count++] = {stderr_fd_, POLLIN, 0};
    const bool want_write = stdin_open && written < pending.size();
    const int in_index = want_write ? static_cast<int>(count) : -1;
    if (want_write) fds[count++] = {stdin_fd_, POLLOUT, 0};
    const double left = seconds_between(now, deadline);
    const int wait_ms = static_cast<int>(std::min(1000.0, std::ceil(left * 1000.0)));
    const int ready = ::poll(fds, count, std::max(1, wait_ms));
    if (ready < 0) {
      if (errno == EINTR) continue;
      fail(who() + ": poll failed: " + std::strerror(errno));
      return result;
    }
    if (in_index >= 0 && fds[in_index].revents != 0) {
      const ssize_t w = ::write(stdin_fd_, pending.data() + written, pending.size() - written);
      if (w > 0) {
        written += static_cast<std::size_t>(w);
        const auto t = Clock::now();
        while (stamped < n && ends[stamped] <= written) written_at[stamped++] = t;
      } else if (w < 0 && errno != EAGAIN && errno != EINTR) {
        // EPIPE: it closed its stdin or died; what it wrote is still read below.
        stdin_open = false;
        close_fd(stdin_fd_);
      }
    }
    if (err_index >= 0 && fds[err_index].revents != 0) drain_stderr(false);
    if (fds[0].revents != 0) {
      char chunk[kReadChunk];
      const ssize_t r = ::read(stdout_fd_, chunk, sizeof chunk);
      if (r > 0) {
        stdout_buffer_.append(chunk, static_cast<std::size_t>(r));
      } else if (r == 0) {
        // EOF: the program ended (or closed its stdout). Any full lines are taken first.
        if (stdout_buffer_.find('\n') != std::string::npos) continue;
        const std::string how = wait_exit(false);
        result.error = who() + " " + how + " before answering request " + request_id(i);
        return result;
      } else if (errno != EAGAIN && errno != EINTR) {
        fail(who() + ": reading its stdout failed: " + std::strerror(errno));
        return result;
      }
    }
  }
  drain_stderr(false);
  return result;
}

std::string EvaluatorProcess::kill() { return wait_exit(true); }

std::string EvaluatorProcess::wait_exit(bool kill_first) {
  if (pid_ <= 0) {
    close_pipes();
    return {};
  }
  int status = 0;
  bool reaped = false;
  if (!kill_first) {
    // It closed its stdout: most likely it is exiting; give it a moment to say how.
    const auto until = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                          std::chrono::duration<double>(kExitGraceSeconds));
    while (Clock::now() < until) {
      const pid_t r = ::waitpid(pid_, &status, WNOHANG);
      if (r == pid_) {
        reaped = true;
        break;
      }
      if (r < 0 && errno != EINTR) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  }
  ::kill(-pid_, SIGKILL);  // the group: a shell's children too
  if (!reaped) {
    ::kill(pid_, SIGKILL);
    while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
  }
  drain_stderr(true);
  close_pipes();
  pid_ = -1;
  const std::string how = describe_status(status);
  spdlog::debug("{}: {} {}", command_.log_prefix, who(), how);
  return how;
}

void EvaluatorProcess::close_pipes() {
  close_fd(stdin_fd_);
  close_fd(stdout_fd_);
  close_fd(stderr_fd_);
  stdout_buffer_.clear();
}

void EvaluatorProcess::drain_stderr(bool final) {
  if (stderr_fd_ < 0) return;
  char chunk[kReadChunk];
  // Bounded: a program spewing stderr cannot keep the worker here.
  for (int rounds = 0; rounds < 64; ++rounds) {
    const ssize_t r = ::read(stderr_fd_, chunk, sizeof chunk);
    if (r > 0) {
      stderr_buffer_.append(chunk, static_cast<std::size_t>(r));
      std::size_t nl;
      while ((nl = stderr_buffer_.find('\n')) != std::string::npos) {
        log_stderr_line(stderr_buffer_.substr(0, nl));
        stderr_buffer_.erase(0, nl + 1);
      }
      if (stderr_buffer_.size() > kMaxStderrLineBytes) {
        log_stderr_line(stderr_buffer_);
        stderr_buffer_.clear();
      }
      continue;
    }
    if (r == 0) close_fd(stderr_fd_);  // EOF
    break;
  }
  if (final && !stderr_buffer_.empty()) {
    log_stderr_line(stderr_buffer_);
    stderr_buffer_.clear();
  }
}

void EvaluatorProcess::log_stderr_line(const std::string& line) {
  const auto now = Clock::now();
  if (stderr_lines_in_window_ == 0 && stderr_suppressed_ == 0) {
    stderr_window_start_ = now;
  } else if (seconds_between(stderr_window_start_, now) >= kStderrWindowSeconds) {
    if (stderr_suppressed_ > 0) {
      spdlog::warn("{}: {} lines of evaluator stderr suppressed", command_.log_prefix,
                   stderr_suppressed_);
    }
    stderr_suppressed_ = 0;
    stderr_lines_in_window_ = 0;
    stderr_window_start_ = now;
  }
  if (stderr_lines_in_window_ < kMaxStderrLines) {
    ++stderr_lines_in_window_;
    std::string shown = line.size() > kMaxStderrLineBytes ? line.substr(0, kMaxStderrLineBytes) + "..." : line;
    if (!shown.empty() && shown.back() == '\r') shown.pop_back();
    spdlog::warn("{}: {}", command_.log_prefix, shown);
  } else {
    ++stderr_suppressed_;
  }
}

}  // namespace evo::sim::detail
