#pragma once
// WorkerTable: the workers a coordinator has seen, as far as the coordinator's event loop
// decides about them (the Dispatcher holds their windows and leases). It checks a request's
// worker name and window, applies dispatch.workers, maps DDS instance keys back to names (DDS
// reports a lost worker by its key), keeps each worker's last heartbeat and announced
// heartbeat period, says which silent workers to give up, and counts the results applied per
// worker. Pure logic, no DDS, no clock of its own.

#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "coordinator/dispatcher.hpp"
#include "proto/evo.pb.h"
#include "transport/topics.hpp"

namespace evo::coordinator {

/// The largest window a worker may announce.
inline constexpr std::uint32_t kMaxWindow = 4096;
/// A worker silent for this long is given up even if DDS has not reported it lost yet.
inline constexpr double kWorkerSilenceSeconds = 3.0 * transport::kWorkerLivelinessSeconds + 1.0;
/// How many names dispatch.workers refuses are logged (each once).
inline constexpr std::size_t kLoggedUnpinnedWorkers = 20;

class WorkerTable {
 public:
  /// `pinned`: dispatch.workers (empty: every worker may take tasks).
  explicit WorkerTable(std::vector<std::string> pinned);

  /// True if a request's worker name ([A-Za-z0-9_.-], 1 to 96 characters) and window (at
  /// most kMaxWindow) are usable.
  static bool usable(const std::string& name, std::uint32_t window);
  /// True if dispatch.workers lets worker `name` take tasks. Logs the first
  /// kLoggedUnpinnedWorkers names it refuses, each once.
  bool admits(const std::string& name);

  /// Notes a request of worker `name`: its DDS key, and the heartbeat period it announced
  /// (kept if in (0.5, 30] s, the flag's bounds; anything else, NaN too, means the default).
  void on_request(const std::string& name, double heartbeat_seconds);
  /// The worker whose instances have DDS key `key`, or nullptr if none asked for work.
  const std::string* name_of_key(std::uint64_t key) const;
  /// Keeps `status` as its worker's last heartbeat.
  void on_status(const proto::WorkerStatus& status);
  /// Forgets a worker that left or was lost: its last heartbeat and heartbeat period (its
  /// applied count and its key stay).
  void forget(const std::string& name);
  /// The workers to give up now: those `dispatcher` has not heard from for
  /// kWorkerSilenceSeconds, except a worker that announced a slower heartbeat, which is given
  /// three of its periods and a second.
  std::vector<std::string> to_give_up(const Dispatcher& dispatcher, double now) const;

  /// Counts a result of worker `name` applied to the demes.
  void count_applied(const std::string& name) { ++applied_[name]; }
  /// Results of worker `name` applied since this coordinator started.
  std::uint64_t applied(const std::string& name) const;
  /// Results applied per worker name since this coordinator started, by name.
  const std::map<std::string, std::uint64_t>& applied_by_worker() const { return applied_; }
  /// The last heartbeat of each worker that has not left, by name.
  const std::map<std::string, proto::WorkerStatus>& statuses() const { return status_; }
  /// The heartbeat period `name` announced; 0 if it announced none (the default).
  double heartbeat_period(const std::string& name) const;

 private:
  std::vector<std::string> pinned_;
  std::set<std::string> unpinned_seen_;
  std::map<std::uint64_t, std::string> name_by_key_;
  std::map<std::string, proto::WorkerStatus> status_;
  std::map<std::string, double> heartbeat_period_;
  std::map<std::string, std::uint64_t> applied_;
};

}  // namespace evo::coordinator
