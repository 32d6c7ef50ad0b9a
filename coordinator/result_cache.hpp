#pragma once
// ResultCache: the fitness of recently evaluated genomes by content, for jobs with
// dispatch.reuse_identical on a problem whose evaluations ignore the seed
// (Problem::seed_independent). A mutated child that came out identical to its parent (Paper
// VII's creep mutation leaves about one gait in ten unchanged; LGP children without crossover
// or mutation; elites copied by generational engines) then costs no simulation. The
// coordinator keys a genome by its Problem::canonical form when the problem has one, so LGP
// children whose crossover or mutation changed only introns are answered too.
//
// Key: two independent 64-bit hashes of the genome's deterministic serialisation (a false
// match needs a 128-bit collision). Bounded: beyond `capacity` distinct genomes the oldest
// entry is dropped (FIFO), so a week-long job holds at most capacity x 24 bytes of keys.
// Checkpointed (save / restore, Checkpoint.reuse): a resumed coordinator holds what it held
// at the checkpoint. Thread-safety: none; the coordinator's loop owns it.

#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>
#include <unordered_map>

#include "proto/checkpoint.pb.h"
#include "proto/evo.pb.h"

namespace evo::coordinator {

/// dispatch.reuse_capacity when 0.
inline constexpr std::size_t kDefaultReuseCapacity = 65536;

/// Recent results by genome content; see the file comment.
class ResultCache {
 public:
  /// A genome's content key.
  struct Key {
    std::uint64_t a{0};
    std::uint64_t b{0};
    bool operator==(const Key&) const = default;
  };

  /// @pre capacity > 0.
  explicit ResultCache(std::size_t capacity);

  /// The key of `genome`'s content: equal for genomes with equal fields, however built.
  static Key key_of(const proto::Genome& genome);

  /// The fitness recorded under `key`, if it is still held.
  std::optional<double> find(const Key& key) const;
  /// Records `fitness` under `key` (replacing an earlier one); drops the oldest key beyond
  /// the capacity.
  void insert(const Key& key, double fitness);

  /// Writes every entry, oldest first, into `state` (replacing what it held).
  void save(proto::ReuseCacheState& state) const;
  /// Replaces the entries with `state`'s, oldest first; beyond the capacity the oldest go.
  /// @throws InvalidInput if the three lists differ in length or a fitness is NaN.
  void restore(const proto::ReuseCacheState& state);

  std::size_t size() const { return fitness_.size(); }
  std::size_t capacity() const { return capacity_; }

 private:
  struct KeyHash {
    std::size_t operator()(const Key& key) const { return static_cast<std::size_t>(key.a); }
  };
  std::size_t capacity_;
  std::unordered_map<Key, double, KeyHash> fitness_;
  std::deque<Key> order_;  // insertion order of the keys held, oldest first
};

}  // namespace evo::coordinator
