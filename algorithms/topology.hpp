#pragma once
// Topology: who sends migrants to whom among the demes of a job (pagmo's topology concept).
//
// Models: a directed graph over demes 0..deme_count-1 without self-loops.
// Required: name(), targets(from, rng) -> the demes `from` sends to at one migration, without
// repeats and never `from` itself.
// Thread-safety: targets() is const; a random topology draws from the Rng passed in (the
// island model's), so topologies themselves hold no mutable state and need no snapshot.
// Registered by name: "ring", "bidirectional_ring", "torus", "random_k", "fully_connected",
// "none" (proto::Topology RING ... NO_TOPOLOGY).

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "algorithms/rng.hpp"
#include "proto/evo.pb.h"

namespace evo::algorithms {

/// A migration graph over the demes of a job; see the file comment for the contract.
class Topology {
 public:
  // Not copyable: built once per job and owned by its island model.
  explicit Topology(std::uint32_t deme_count) : deme_count_(deme_count) {}
  Topology(const Topology&) = delete;
  Topology& operator=(const Topology&) = delete;
  virtual ~Topology() = default;

  /// The registered name, e.g. "ring".
  virtual std::string name() const = 0;
  /// The demes `from` sends to at one migration. @pre from < deme_count().
  virtual std::vector<std::uint32_t> targets(std::uint32_t from, Rng& rng) const = 0;
  std::uint32_t deme_count() const { return deme_count_; }

 private:
  std::uint32_t deme_count_{0};
};

/// Makes a topology for `deme_count` demes from the job's migration spec.
using TopologyFactory = std::function<std::unique_ptr<const Topology>(
    const proto::MigrationSpec& spec, std::uint32_t deme_count)>;

/// Name -> topology factory. Factories throw InvalidInput naming the field ("migration.x: ").
class TopologyRegistry {
 public:
  /// Registers `factory` under `name`. @pre the name is not registered yet.
  void add(const std::string& name, TopologyFactory factory);
  /// Builds topology `name`. @throws InvalidInput for an unknown name or a bad spec.
  std::unique_ptr<const Topology> make(const std::string& name, const proto::MigrationSpec& spec,
                                       std::uint32_t deme_count) const;
  bool contains(const std::string& name) const { return factories_.count(name) > 0; }

  /// The topologies built into evo (see the file comment).
  static const TopologyRegistry& builtin();

 private:
  std::map<std::string, TopologyFactory> factories_;
};

/// The registered name of a proto::Topology value. @throws InvalidInput for an unknown value.
std::string topology_name(proto::Topology topology);

/// Builds the topology `spec.topology()` names for `deme_count` demes.
/// @throws InvalidInput naming the field ("migration.torus_rows: ...") if the spec is malformed.
std::unique_ptr<const Topology> make_topology(const proto::MigrationSpec& spec,
                                              std::uint32_t deme_count);

}  // namespace evo::algorithms
