#pragma once
// IslandModel: all demes of one job, their migration policy and the evaluation budget, as one
// ask/tell state machine. The coordinator drives it; it has no clock, no I/O and no threads.
//
// Models: the (a)synchronous island model of thesis §3.4 (SPEC §0). Each deme is an Engine
// (steady-state or generational); after every `migration.interval` evaluations of a deme it
// sends `migration.count` emigrants (chosen by `migration.selection`) to each topology
// neighbour, where they replace members chosen by `migration.replacement`. Asynchronous mode
// (default): a deme migrates as soon as it reaches its own migration point and immigrants are
// merged at once. Synchronous mode: a deme that reaches its migration point stops handing out
// tasks (each refused ask is counted as a barrier wait) until every deme has reached it; then
// all demes migrate together.
// Budget: ask_one() hands out at most `budget.evaluations` distinct tasks over the job.
// Determinism: the same JobSpec, schema and sequence of ask_one()/tell() calls give the same
// tasks, stats and snapshots, bit for bit.
// Fitness: maximised; NaN and +inf results are stored as -inf and counted as invalid.

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "algorithms/engine.hpp"
#include "proto/algorithms.pb.h"
#include "proto/evo.pb.h"

namespace evo::algorithms {

/// One evaluation to hand to a worker. `id` is unique within the job, forever.
struct Task {
  std::uint64_t id{0};
  std::uint32_t deme{0};
  proto::Genome genome;
};

/// The outcome of IslandModel::tell().
enum class TellOutcome {
  kApplied,     // folded into its deme
  kUnknownId,   // never asked, or already told (a duplicate): nothing changed
};

/// One migration between two demes, as it happened.
struct MigrationRecord {
  std::uint32_t from_deme{0};
  std::uint32_t to_deme{0};
  std::uint32_t count{0};
  double best_fitness{0.0};        // best of the migrants
  std::uint64_t evaluations{0};    // job evaluations when it happened
};

/// All demes of a job and their migration; see the file comment.
class IslandModel {
 public:
  // Move-only: owns its engines.
  IslandModel(const IslandModel&) = delete;
  IslandModel& operator=(const IslandModel&) = delete;
  IslandModel(IslandModel&&) noexcept;
  IslandModel& operator=(IslandModel&&) noexcept;
  ~IslandModel();

  /// Builds the demes from `spec.demes`, `spec.migration`, `spec.budget` and `spec.seed`.
  /// @throws InvalidInput naming the field (e.g. "demes.size: 1 is below 4 for steady_state").
  IslandModel(const proto::JobSpec& spec, const proto::GenomeSchema& schema);

  /// Restores a model from snapshot(); the spec and schema must be the job's own.
  /// @throws InvalidInput if the snapshot does not fit the spec.
  static IslandModel restore(const proto::JobSpec& spec, const proto::GenomeSchema& schema,
                             const proto::IslandModelSnapshot& snapshot);

  /// The next task, taken from the demes in a fixed round-robin order (the cursor moves only
  /// when a task is produced), or nullopt if no deme can produce one now (budget spent,
  /// waiting for results, or at a synchronous barrier).
  std::optional<Task> ask_one();

  /// Folds in the fitness of task `id`. Non-finite fitness is stored as -inf and counted.
  TellOutcome tell(std::uint64_t id, double fitness);

  /// Migrations that happened since the last call (in order); clears the list.
  std::vector<MigrationRecord> take_migrations();

  /// Tasks handed out and not yet told, in id order (to re-issue after a restore).
  std::vector<Task> pending() const;

  std::uint64_t evaluations() const;   // results applied
  std::uint64_t asked() const;         // distinct tasks handed out
  std::uint64_t invalid() const;       // non-finite fitnesses seen
  /// True once the budget is handed out and every handed-out task is told.
  bool finished() const;
  /// True when ask_one() can never produce another task (budget handed out).
  bool budget_spent() const;
  /// Stops handing out tasks (wall time or target reached); pending tasks may still be told.
  void stop();

  std::uint32_t deme_count() const;
  /// Per-deme statistics (evaluations, best, mean, std, diversity, barrier waits, migrations).
  std::vector<proto::DemeStats> stats() const;
  /// The best evaluated individual of the whole model and its deme; nullopt before any tell.
  std::optional<std::pair<std::uint32_t, Individual>> best() const;

  /// Every bit of state, including every engine's and RNG's.
  proto::IslandModelSnapshot snapshot() const;

 private:
  struct Impl;
  explicit IslandModel(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace evo::algorithms
