#include "coordinator/worker_table.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <utility>

#include "coordinator/job_file.hpp"

namespace evo::coordinator {

WorkerTable::WorkerTable(std::vector<std::string> pinned) : pinned_(std::move(pinned)) {}

bool WorkerTable::usable(const std::string& name, std::uint32_t window) {
  return is_valid_worker_name(name) && window <= kMaxWindow;
}

bool WorkerTable::admits(const std::string& name) {
  if (pinned_.empty() || std::find(pinned_.begin(), pinned_.end(), name) != pinned_.end()) {
    return true;
  }
  if (unpinned_seen_.insert(name).second && unpinned_seen_.size() <= kLoggedUnpinnedWorkers) {
    spdlog::info("worker {} is not in dispatch.workers: it gets no tasks of this job", name);
  }
  return false;
}

void WorkerTable::on_request(const std::string& name, double heartbeat_seconds) {
  name_by_key_[transport::key_of(name)] = name;
  if (heartbeat_seconds > 0.5 && heartbeat_seconds <= 30.0) {
    heartbeat_period_[name] = heartbeat_seconds;
  } else {
    heartbeat_period_.erase(name);
  }
}

const std::string* WorkerTable::name_of_key(std::uint64_t key) const {
  const auto it = name_by_key_.find(key);
  return it == name_by_key_.end() ? nullptr : &it->second;
}

void WorkerTable::on_status(const proto::WorkerStatus& status) {
  status_[status.worker()] = status;
}

void WorkerTable::forget(const std::string& name) {
  status_.erase(name);
  heartbeat_period_.erase(name);
}

std::vector<std::string> WorkerTable::to_give_up(const Dispatcher& dispatcher, double now) const {
  std::vector<std::string> lost;
  for (auto& name : dispatcher.silent_workers(now, kWorkerSilenceSeconds)) {
    const auto period = heartbeat_period_.find(name);
    const auto seen = dispatcher.last_seen(name);
    if (period != heartbeat_period_.end() && seen && now - *seen < 3.0 * period->second + 1.0) {
      continue;
    }
    lost.push_back(std::move(name));
  }
  return lost;
}

std::uint64_t WorkerTable::applied(const std::string& name) const {
  const auto it = applied_.find(name);
  return it == applied_.end() ? 0 : it->second;
}

double WorkerTable::heartbeat_period(const std::string& name) const {
  const auto it = heartbeat_period_.find(name);
  return it == heartbeat_period_.end() ? 0.0 : it->second;
}

}  // namespace evo::coordinator
