#pragma once
// What the end-to-end benchmarks share: child processes (an `evo` binary started with its
// output in a file, and reaped with a grace period), settings from the environment and
// numbers read from a JSON line or file (summary.json, progress.jsonl).

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace evo::bench {

/// $name, or `fallback` when it is unset or empty.
inline std::string env_or(const char* name, const std::string& fallback) {
  const char* value = std::getenv(name);
  return value != nullptr && *value != '\0' ? value : fallback;
}

/// Starts `args` (args[0] a path) with stdin from /dev/null and stdout in `out`; stderr in
/// `err`, or in `out` too when `err` is empty. @throws std::runtime_error naming the program.
inline pid_t spawn(const std::vector<std::string>& args, const std::filesystem::path& out,
                   const std::filesystem::path& err = {}) {
  std::vector<std::string> all = args;
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (err.empty()) {
    posix_spawn_file_actions_adddup2(&actions, 1, 2);
  } else {
    posix_spawn_file_actions_addopen(&actions, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  }
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, all[0].c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) throw std::runtime_error("cannot start " + all[0] + ": " + std::strerror(rc));
  return pid;
}

/// Waits for `children` to exit (and empties it): SIGTERM after `grace`, SIGKILL 3 s later.
inline void reap(std::vector<pid_t>& children, std::chrono::milliseconds grace) {
  using Clock = std::chrono::steady_clock;
  const auto deadline = Clock::now() + grace;
  bool termed = false;
  while (!children.empty()) {
    for (auto it = children.begin(); it != children.end();) {
      int status = 0;
      const pid_t r = ::waitpid(*it, &status, WNOHANG);
      it = (r == *it || (r < 0 && errno == ECHILD)) ? children.erase(it) : it + 1;
    }
    if (children.empty()) break;
    const auto now = Clock::now();
    if (now > deadline + std::chrono::seconds(3)) {
      for (const pid_t pid : children) ::kill(pid, SIGKILL);
    } else if (now > deadline && !termed) {
      for (const pid_t pid : children) ::kill(pid, SIGTERM);
      termed = true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

/// The number after "key": in `json` (white space allowed around the colon); nullopt when
/// the key or the number is missing. For the flat objects evo writes, not a JSON parser.
inline std::optional<double> json_number(const std::string& json, const std::string& key) {
  const auto at = json.find("\"" + key + "\"");
  if (at == std::string::npos) return std::nullopt;
  std::size_t i = json.find_first_not_of(" \t\n", at + key.size() + 2);
  if (i == std::string::npos || json[i] != ':') return std::nullopt;
  const char* start = json.c_str() + i + 1;
  char* end = nullptr;
  const double value = std::strtod(start, &end);
  if (end == start) return std::nullopt;
  return value;
}

}  // namespace evo::bench
