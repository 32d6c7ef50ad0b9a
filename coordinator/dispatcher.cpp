#include "coordinator/dispatcher.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "algorithms/contracts.hpp"

namespace evo::coordinator {

Dispatcher::Dispatcher(double lease_seconds, std::uint32_t max_attempts)
    : lease_seconds_(lease_seconds), max_attempts_(max_attempts) {
  EVO_DEMAND(lease_seconds > 0.0);
}

std::uint32_t holding_cap(double mean_eval_seconds, double hold_seconds) {
  if (!(mean_eval_seconds > 0.0) || !std::isfinite(mean_eval_seconds) || hold_seconds < 0.0) {
    return 0;
  }
  const double held = 1.0 + std::floor(hold_seconds / mean_eval_seconds);
  if (held <= 8.0) return static_cast<std::uint32_t>(held);
  // Above 8, the power of two below: a cap that followed every wobble of the mean would
  // re-sort all workers' capacity at each result.
  std::uint32_t cap = 8;
  while (cap < 4096 && static_cast<double>(2 * cap) <= held) cap *= 2;
  return cap;
}

std::size_t Dispatcher::limit(const WorkerState& state) const {
  if (holding_cap_ == 0 || workers_.size() < 2) return state.window;
  return std::min(state.window, holding_cap_);
}

void Dispatcher::set_holding_cap(std::uint32_t cap) {
  if (cap == holding_cap_) return;
  holding_cap_ = cap;
  note_capacity_of_all();
}

void Dispatcher::note_capacity_of_all() {
  with_capacity_.clear();
  for (const auto& [name, state] : workers_) {
    if (state.leased.size() < limit(state)) with_capacity_.insert(name);
  }
}

void Dispatcher::note_capacity(const std::string& worker) {
  const auto it = workers_.find(worker);
  if (it != workers_.end() && it->second.leased.size() < limit(it->second)) {
    with_capacity_.insert(worker);
  } else {
    with_capacity_.erase(worker);
  }
}

std::size_t Dispatcher::on_request(const std::string& worker, std::uint64_t incarnation,
                                   std::uint32_t window, double now) {
  std::size_t requeued = 0;
  auto it = workers_.find(worker);
  if (it != workers_.end() && it->second.incarnation != incarnation) {
    requeued = release_worker(worker);
    it = workers_.end();
  }
  const bool joined = it == workers_.end();
  if (joined) it = workers_.emplace(worker, WorkerState{}).first;
  it->second.window = window;
  it->second.incarnation = incarnation;
  it->second.last_seen = now;
  // A second worker puts the holding cap into force for the first one too.
  if (joined && holding_cap_ != 0 && workers_.size() == 2) {
    note_capacity_of_all();
  } else {
    note_capacity(worker);
  }
  return requeued;
}

bool Dispatcher::may_speak_for(const std::string& worker, std::uint64_t incarnation,
                               std::string_view participant) const {
  const auto it = workers_.find(worker);
  if (it == workers_.end() || it->second.incarnation != incarnation) return true;
  return participant.empty() || it->second.participant.empty() || it->second.participant == participant;
}

void Dispatcher::bind(const std::string& worker, std::string_view participant) {
  const auto it = workers_.find(worker);
  if (it != workers_.end() && !participant.empty()) it->second.participant = participant;
}

Dispatcher::Answer Dispatcher::answer_of(std::uint64_t id, const std::string& worker,
                                         std::string_view participant) const {
  const auto it = entries_.find(id);
  if (it == entries_.end()) return Answer::kNotOutstanding;
  const Entry& entry = it->second;
  const bool former = std::find(entry.former.begin(), entry.former.end(), worker) != entry.former.end();
  if (entry.worker != worker) return former ? Answer::kFormerLessee : Answer::kNotLessee;
  const auto w = workers_.find(worker);
  if (w != workers_.end() && !participant.empty() && !w->second.participant.empty() &&
      w->second.participant != participant) {
    // The name holds the lease, but the sample comes from elsewhere: the worker's earlier
    // process (restarted under the same name), or someone using its name.
    return former ? Answer::kFormerLessee : Answer::kNotLessee;
  }
  return Answer::kLessee;
}

void Dispatcher::on_heartbeat(const std::string& worker, double now) {
  const auto it = workers_.find(worker);
  if (it != workers_.end()) it->second.last_seen = now;
}

std::size_t Dispatcher::release_worker(const std::string& worker) {
  const auto it = workers_.find(worker);
  if (it == workers_.end()) return 0;
  const std::set<std::uint64_t> leased = std::move(it->second.leased);
  workers_.erase(it);
  with_capacity_.erase(worker);
  if (holding_cap_ != 0 && workers_.size() == 1) note_capacity_of_all();  // back to the window
  // Front of the queue, in id order: the oldest work goes out first.
  for (auto rit = leased.rbegin(); rit != leased.rend(); ++rit) requeue(*rit, true);
  return leased.size();
}

std::size_t Dispatcher::return_tasks(const std::string& worker,
                                     const std::vector<std::uint64_t>& ids) {
  const auto it = workers_.find(worker);
  if (it == workers_.end()) return 0;
  std::size_t count = 0;
  for (auto rit = ids.rbegin(); rit != ids.rend(); ++rit) {
    if (it->second.leased.erase(*rit) == 0) continue;  // not (or no longer) this worker's
    requeue(*rit, true);
    ++count;
  }
  note_capacity(worker);
  return count;
}

std::vector<std::string> Dispatcher::silent_workers(double now, double silence) const {
  std::vector<std::string> out;
  for (const auto& [name, state] : workers_) {
    if (state.last_seen < now - silence) out.push_back(name);
  }
  return out;
}

std::optional<double> Dispatcher::last_seen(const std::string& worker) const {
  const auto it = workers_.find(worker);
  if (it == workers_.end()) return std::nullopt;
  return it->second.last_seen;
}

bool Dispatcher::has_capacity(const std::string& worker) const {
  const auto it = workers_.find(worker);
  return it != workers_.end() && it->second.leased.size() < limit(it->second);
}

void Dispatcher::add(algorithms::Task task) {
  const std::uint64_t id = task.id;
  const bool inserted = entries_.emplace(id, Entry{std::move(task), "", 0.0, 0, {}}).second;
  EVO_DEMAND(inserted);
}

void Dispatcher::enqueue(algorithms::Task task) {
  const std::uint64_t id = task.id;
  add(std::move(task));
  queue_.push_back(id);
}

void Dispatcher::retry(Entry entry) {
  const std::uint64_t id = entry.task.id;
  const std::uint32_t attempt = entry.attempt;
  add(std::move(entry.task));
  entries_.at(id).attempt = attempt;
  requeue(id, true);
}

void Dispatcher::set_worker_lease(const std::string& worker, double seconds) {
  const auto it = workers_.find(worker);
  if (it == workers_.end()) return;
  const bool valid = std::isfinite(seconds) && seconds > 0.0 && seconds <= kMaxWorkerLeaseSeconds;
  it->second.lease_seconds = valid ? seconds : 0.0;
}

std::optional<std::uint64_t> Dispatcher::next_queued() {
  while (!queue_.empty()) {
    const std::uint64_t id = queue_.front();
    queue_.pop_front();
    const auto it = entries_.find(id);
    // Skip ids completed while queued (a late result from the first worker won the race).
    if (it != entries_.end() && it->second.worker.empty()) return id;
  }
  return std::nullopt;
}

const Dispatcher::Entry& Dispatcher::lease(std::uint64_t id, const std::string& worker,
                                           double now) {
  const auto it = entries_.find(id);
  EVO_DEMAND(it != entries_.end() && it->second.worker.empty());
  const auto wit = workers_.find(worker);
  EVO_DEMAND(wit != workers_.end());
  it->second.worker = worker;
  // A worker evaluates its tasks one after another: the k-th task it holds starts only after
  // the k-1 before it, so its lease is k times as long (a full window of long simulations
  // must not expire while it queues).
  const double queued_ahead = static_cast<double>(wit->second.leased.size());
  const double base = std::max(lease_seconds_, wit->second.lease_seconds);
  it->second.deadline = now + base * (1.0 + queued_ahead);
  wit->second.leased.insert(id);
  note_capacity(worker);
  return it->second;
}

std::optional<Dispatcher::Entry> Dispatcher::complete(std::uint64_t id,
                                                      const std::string& worker) {
  const auto it = entries_.find(id);
  if (it == entries_.end()) return std::nullopt;
  Entry entry = std::move(it->second);
  entries_.erase(it);
  if (!entry.worker.empty()) {
    const auto wit = workers_.find(entry.worker);
    if (wit != workers_.end()) wit->second.leased.erase(id);
    note_capacity(entry.worker);
  }
  const auto done = workers_.find(worker);
  if (done != workers_.end()) ++done->second.done;
  if (entry.attempt > 0 && answered_reissued_.insert(id).second) {
    answered_order_.push_back(id);
    if (answered_order_.size() > kAnsweredMemory) {
      answered_reissued_.erase(answered_order_.front());
      answered_order_.pop_front();
    }
  }
  return entry;
}

std::vector<Dispatcher::Entry> Dispatcher::expire(double now, std::size_t* requeued) {
  std::vector<Entry> failed;
  std::vector<std::uint64_t> late;
  for (const auto& [id, entry] : entries_) {
    if (!entry.worker.empty() && entry.deadline < now) late.push_back(id);
  }
  std::size_t count = 0;
  for (const std::uint64_t id : late) {
    auto it = entries_.find(id);
    const auto wit = workers_.find(it->second.worker);
    if (wit != workers_.end()) {
      wit->second.leased.erase(id);
      ++wit->second.lost;
      note_capacity(wit->first);
    }
    if (it->second.attempt + 1 >= max_attempts_) {
      failed.push_back(std::move(it->second));
      entries_.erase(it);
      continue;
    }
    requeue(id, true);
    ++count;
  }
  if (requeued != nullptr) *requeued = count;
  return failed;
}

void Dispatcher::requeue(std::uint64_t id, bool front) {
  const auto it = entries_.find(id);
  if (it == entries_.end()) return;
  auto& former = it->second.former;
  if (!it->second.worker.empty()) {
    if (former.size() == 8) former.erase(former.begin());
    former.push_back(std::move(it->second.worker));
  }
  it->second.worker.clear();
  ++it->second.attempt;
  ++reissued_;
  if (front) {
    queue_.push_front(id);
  } else {
    queue_.push_back(id);
  }
}

}  // namespace evo::coordinator
