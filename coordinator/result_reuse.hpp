#pragma once
// ResultReuse: dispatch.reuse_identical as the coordinator applies it. A task whose genome
// (its Problem::canonical form when the problem has one) was evaluated recently is answered
// from the ResultCache without a worker; any other task's key is kept until its result comes
// back, which is then recorded under it. Off unless the job asks for it: then it answers
// nothing and keeps nothing.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <unordered_map>

#include "algorithms/island_model.hpp"
#include "algorithms/problem.hpp"
#include "coordinator/result_cache.hpp"
#include "proto/checkpoint.pb.h"
#include "proto/evo.pb.h"

namespace evo::coordinator {

class ResultReuse {
 public:
  /// On if `dispatch.reuse_identical`, holding dispatch.reuse_capacity results (0:
  /// kDefaultReuseCapacity). `problem` gives the canonical forms and must outlive this.
  ResultReuse(const proto::DispatchSpec& dispatch, const algorithms::Problem& problem);

  bool on() const { return cache_.has_value(); }
  /// The fitness recorded for `task`'s genome; nullopt if none (then the task's key is kept
  /// until its result comes back) or if reuse is off.
  std::optional<double> answer(const algorithms::Task& task);
  /// Keeps the key of a task re-queued from a checkpoint (of its genome as it is), so that
  /// its result goes into the restored cache like any task's.
  void track(const algorithms::Task& task);
  /// The result of task `task_id` was told: recorded under its key unless the evaluation
  /// failed; the key goes.
  void on_result(std::uint64_t task_id, double fitness, bool failed);
  /// Forgets task `task_id` (it failed in every attempt).
  void forget(std::uint64_t task_id) { keys_.erase(task_id); }

  /// Writes the cache into `checkpoint` (nothing when off).
  void save(proto::Checkpoint& checkpoint) const;
  /// Replaces the cache with `checkpoint`'s (nothing when off). @throws InvalidInput if the
  /// checkpoint's cache is malformed.
  void restore(const proto::Checkpoint& checkpoint);
  /// Results held (0 when off).
  std::size_t size() const { return cache_ ? cache_->size() : 0; }
  /// Tasks out whose keys are kept.
  std::size_t tracked() const { return keys_.size(); }

  /// `genome`'s key: of its canonical form when the problem has one (LGP: the effective
  /// programs, so a child that differs from an evaluated genome only in introns is answered
  /// too), else of the genome itself.
  ResultCache::Key key_of(const proto::Genome& genome) const;

 private:
  const algorithms::Problem& problem_;
  std::optional<ResultCache> cache_;
  std::unordered_map<std::uint64_t, ResultCache::Key> keys_;  // by task id
};

}  // namespace evo::coordinator
