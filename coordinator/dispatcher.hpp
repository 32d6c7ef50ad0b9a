#pragma once
// Dispatcher: the coordinator's book of workers and task leases. Pure logic, no DDS, no clock
// of its own (time is passed in), so every rule of invariant 1 is unit-tested directly:
// a task is leased to at most one worker at a time, every lease is answered or re-issued, and
// completing a task twice is reported as a duplicate.

#include <cstddef>
#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <unordered_set>
#include <vector>

#include "algorithms/island_model.hpp"

namespace evo::coordinator {

/// The longest lease a worker may ask for: one day (an operator's evaluation takes minutes).
inline constexpr double kMaxWorkerLeaseSeconds = 86400.0;
/// How many re-issued, completed tasks the dispatcher remembers to tell late answers from
/// duplicates (8 bytes each, twice).
inline constexpr std::size_t kAnsweredMemory = 65536;

/// How many tasks a worker should hold when an evaluation costs `mean_eval_seconds`: the one
/// it runs plus `hold_seconds` of queued work, at least 1. 0 (no cap) if the cost is unknown
/// (not positive or not finite) or `hold_seconds` is negative.
std::uint32_t holding_cap(double mean_eval_seconds, double hold_seconds);

/// Leases of tasks to workers, with expiry, re-issue and duplicate detection.
class Dispatcher {
 public:
  /// A task the dispatcher knows: leased to `worker` until `deadline`, or queued (worker "").
  struct Entry {
    algorithms::Task task;
    std::string worker;
    double deadline{0.0};
    std::uint32_t attempt{0};
    std::vector<std::string> former;  // workers whose lease of it was re-issued (the last 8)
  };

  /// Who a result for a task comes from, as the leases tell (answer_of).
  enum class Answer {
    kLessee,          // the worker holding the lease, from the participant it joined from
    kNotOutstanding,  // no such task outstanding (answered already, or never issued)
    kFormerLessee,    // a worker that held the lease before it was re-issued: late
    kNotLessee,       // anyone else: another worker's task, or a participant not the lessee's
  };

  /// What one worker may hold and holds.
  struct WorkerState {
    std::uint32_t window{0};
    std::uint64_t incarnation{0};
    std::set<std::uint64_t> leased;
    double last_seen{0.0};
    std::uint64_t done{0};
    std::uint64_t lost{0};   // leases re-issued because of this worker
    double lease_seconds{0.0};  // the lease it asked for (WorkRequest.lease_seconds); 0 = job's
    std::string participant;    // the DDS participant it joined from; empty if unknown
  };

  Dispatcher(double lease_seconds, std::uint32_t max_attempts);

  /// A worker's credit: it may hold `window` tasks. A new incarnation under a known name means
  /// the process restarted: its old leases are re-queued. Returns how many were re-queued.
  std::size_t on_request(const std::string& worker, std::uint64_t incarnation,
                         std::uint32_t window, double now);
  /// False if `participant` may not speak for `worker` at `incarnation`: the worker is known
  /// at that incarnation from another participant (a new incarnation is a restart, allowed).
  /// An empty participant (unknown) is not checked.
  bool may_speak_for(const std::string& worker, std::uint64_t incarnation,
                     std::string_view participant) const;
  /// Notes the participant a known `worker` speaks from (after on_request); empty: unknown.
  void bind(const std::string& worker, std::string_view participant);
  /// Who a result of task `id` from `worker`, published by `participant`, comes from.
  Answer answer_of(std::uint64_t id, const std::string& worker, std::string_view participant) const;
  /// Sets the lease `worker` asked for (0 = the job's); the larger of it and the job's lease is
  /// used for its next leases. Values outside [0, kMaxWorkerLeaseSeconds] or NaN count as 0.
  void set_worker_lease(const std::string& worker, double seconds);
  /// Notes that `worker` is alive now (a heartbeat).
  void on_heartbeat(const std::string& worker, double now);
  /// Forgets `worker` and re-queues all its leases at the front. Returns how many.
  std::size_t release_worker(const std::string& worker);
  /// Re-queues the given leases of `worker` (handed back unevaluated). Returns how many.
  std::size_t return_tasks(const std::string& worker, const std::vector<std::uint64_t>& ids);
  /// Workers whose last sign of life is older than `now - silence`.
  std::vector<std::string> silent_workers(double now, double silence) const;
  /// When `worker` last gave a sign of life; nullopt if unknown.
  std::optional<double> last_seen(const std::string& worker) const;

  /// True if `worker` is known and holds fewer leases than its limit: its window, or the
  /// holding cap if that is lower and two or more workers are known.
  bool has_capacity(const std::string& worker) const;
  /// Caps the leases each worker holds below its window while two or more workers are known
  /// (with one the window alone applies, so the asks of a one-worker run, and with them the
  /// run, stay as they are). 0 = no cap. Leases already held are kept.
  void set_holding_cap(std::uint32_t cap);
  std::uint32_t holding_cap() const { return holding_cap_; }
  /// Registers a fresh task (not leased yet, not queued).
  void add(algorithms::Task task);
  /// Queues a task for (re-)issue, e.g. one pending in a restored checkpoint.
  void enqueue(algorithms::Task task);
  /// Queues `entry`, completed by a failed evaluation, for another attempt at the front: its
  /// attempt count goes up by one, so a genome that always fails uses up max_attempts.
  void retry(Entry entry);
  /// The id of the next queued task, skipping none; nullopt if the queue is empty.
  std::optional<std::uint64_t> next_queued();
  /// Leases task `id` to `worker` until now + lease x (1 + tasks the worker already holds),
  /// lease the larger of the job's and the one the worker asked for.
  /// @pre id is known and unleased.
  const Entry& lease(std::uint64_t id, const std::string& worker, double now);
  /// Removes task `id` and returns it, or nullopt if unknown (a duplicate or stale result).
  std::optional<Entry> complete(std::uint64_t id, const std::string& worker);
  /// True if task `id` was re-issued and then completed: a result for it now is the expected
  /// late answer of its other lessee, not a worker answering twice. Remembers the last
  /// kAnsweredMemory such tasks.
  bool answered_after_reissue(std::uint64_t id) const { return answered_reissued_.count(id) > 0; }
  /// Re-queues every lease whose deadline has passed. Tasks that used up their attempts are
  /// removed and returned (the caller fails them).
  std::vector<Entry> expire(double now, std::size_t* requeued);

  std::size_t outstanding() const { return entries_.size(); }
  std::size_t queued() const { return queue_.size(); }
  const std::map<std::string, WorkerState>& workers() const { return workers_; }
  /// Names of the known workers holding fewer leases than their window, in name order (the
  /// order workers() has), kept up to date by every call that changes a lease or a window.
  const std::set<std::string>& with_capacity() const { return with_capacity_; }
  std::uint64_t reissued() const { return reissued_; }

 private:
  void requeue(std::uint64_t id, bool front);
  void note_capacity(const std::string& worker);
  void note_capacity_of_all();
  std::size_t limit(const WorkerState& state) const;

  double lease_seconds_;
  std::uint32_t max_attempts_;
  std::map<std::uint64_t, Entry> entries_;
  std::deque<std::uint64_t> queue_;
  std::map<std::string, WorkerState> workers_;
  std::set<std::string> with_capacity_;
  std::uint64_t reissued_{0};
  std::uint32_t holding_cap_{0};
  std::unordered_set<std::uint64_t> answered_reissued_;
  std::deque<std::uint64_t> answered_order_;  // FIFO bound of answered_reissued_
};

}  // namespace evo::coordinator
