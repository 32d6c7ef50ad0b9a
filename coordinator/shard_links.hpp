#pragma once
// ShardLinks: what a shard of a sharded job (JobSpec.sharding) keeps about its siblings,
// without the DDS entities (the coordinator reads and writes evo/migrants and evo/status).
//
// Migrants travel in batches per (from_deme, to_deme) link, numbered 1, 2, ... by the
// sender. A received batch is checked, waits until its deme can take migrants (a member
// evaluated and not in flight) and is applied once, in sequence per link: a batch at or below
// the last applied number is a duplicate (a restarted sender, or the transient-local replay
// to a restarted receiver); a gap counts the skipped batches as lost. The last numbers sent
// and applied, and the batches sent per destination shard and received per source shard, are
// checkpointed; waiting batches are not (a restarted shard gets them again from the senders'
// transient-local history).
//
// Settling: a shard whose budget is spent waits until every sibling has finished too and
// all the batches each sibling says it sent here are applied (or the coordinator's
// shard_settle_seconds pass, for a dead sibling).

#include <cstdint>
#include <deque>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "algorithms/island_model.hpp"
#include "proto/checkpoint.pb.h"
#include "proto/evo.pb.h"

namespace evo::coordinator {

class ShardLinks {
 public:
  /// What take() did with a batch.
  enum class Taken {
    kWaiting,   // queued for apply_waiting()
    kIgnored,   // this shard's own batch, or one for another shard's deme
    kForeign,   // another job's
    kRejected,  // malformed, or from a deme that cannot have sent it (see `why`)
  };

  /// Shard `shard` of `shards` of the job named `job_name` (JobSpec.name).
  ShardLinks(std::string job_name, std::uint32_t shard, std::uint32_t shards);

  /// The batch carrying `outbound` to its deme's shard, numbered next on its link; counts it
  /// as sent.
  proto::MigrantBatch send(algorithms::OutboundMigrants outbound);
  /// The DDS instance key of the link a batch travels on.
  static std::uint64_t link_key(std::uint32_t from_deme, std::uint32_t to_deme) {
    return static_cast<std::uint64_t>(from_deme) << 32 | to_deme;
  }

  /// Checks a received `batch` (from a sample of DDS job `sample_job`) against `model` and
  /// queues it if it is for this shard. A kRejected batch is counted as rejected, and `why`
  /// says why.
  Taken take(proto::MigrantBatch batch, std::string_view sample_job,
             const algorithms::IslandModel& model, std::string* why);
  /// Counts a sample that is not a MigrantBatch at all as a rejected batch.
  void reject() { ++rejected_; }
  /// Applies waiting batches in arrival order; a batch whose deme cannot take migrants yet
  /// holds back the later batches of its link. A batch whose migrants do not fit the model
  /// is dropped, counted as rejected and its reason added to `rejections`.
  void apply_waiting(algorithms::IslandModel& model, std::vector<std::string>* rejections);

  /// Notes that this shard's budget is spent at `now`; false if it was noted before.
  bool finish(double now);
  bool finished() const { return finished_; }
  double finished_at() const { return finished_at_; }
  /// Keeps sibling `k`'s last JobStatus (ignored for this shard or k >= shards).
  void note_sibling(std::uint32_t k, proto::JobStatus status);
  /// The siblings this shard still waits for, e.g. "shard 1 (3 of 5 batches), shard 2 (still
  /// running)"; empty when every sibling is over and all its batches here are applied.
  std::string waiting_for() const;

  /// Writes the link numbers and batch counts into `checkpoint`.
  void save(proto::Checkpoint& checkpoint) const;
  /// Takes them from `checkpoint` (counts of shards beyond this job's are ignored).
  void restore(const proto::Checkpoint& checkpoint);

  /// Batches sent per destination shard (JobStatus.migrant_batches_sent).
  const std::vector<std::uint64_t>& sent_per_shard() const { return sent_; }
  std::uint64_t sent() const;      // over all shards
  std::uint64_t received() const;  // over all shards
  std::uint64_t duplicates() const { return duplicates_; }
  std::uint64_t lost() const { return lost_; }
  std::uint64_t rejected() const { return rejected_; }
  std::uint64_t migrants_in() const { return migrants_in_; }  // migrants accepted
  std::size_t waiting() const { return waiting_.size(); }

 private:
  struct Link {
    std::uint64_t sent{0};     // last batch sent on this (from, to) link
    std::uint64_t applied{0};  // last batch applied
  };

  std::string job_name_;
  std::uint32_t shard_;
  std::uint32_t shards_;
  std::map<std::uint64_t, Link> links_;  // by link_key(from, to)
  std::deque<proto::MigrantBatch> waiting_;
  std::vector<std::uint64_t> sent_;      // per destination shard
  std::vector<std::uint64_t> received_;  // per source shard
  std::uint64_t duplicates_{0};
  std::uint64_t lost_{0};
  std::uint64_t rejected_{0};
  std::uint64_t migrants_in_{0};
  std::map<std::uint32_t, proto::JobStatus> siblings_;
  bool finished_{false};
  double finished_at_{0.0};
};

}  // namespace evo::coordinator
