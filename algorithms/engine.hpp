#pragma once
// Engine: one deme's evolutionary algorithm as an ask/tell state machine (docs/design.md).
//
// Models: a population that asks for evaluations and folds the results in. It has no clock,
// no I/O and no threads.
// Required (virtual hooks): name(), do_ask(), do_tell(), pending(), evaluations(),
// population() (the evaluated members), replaceable() (evaluated members that no in-flight
// work depends on), snapshot(), restore().
// Provided: ask()/tell() (checks, fitness sanitising), emigrants()/immigrate() (built from
// population()/replaceable() and the policies in algorithms/migration.hpp).
// Ids: engine-local, 1, 2, 3, ... in ask order; tell() of an id that was never handed out or
// was already told changes nothing and returns false.
// Fitness: maximised. NaN and +inf are stored as -inf (the island model counts them).
// Determinism: construction from (DemeSpec, Representation, seed) plus the same calls give the
// same requests, bit for bit; restore(snapshot()) on a fresh engine continues identically.
// Thread-safety: none; one owner drives an engine.
//
// A virtual interface held by unique_ptr (not a pagmo value wrapper): engines are owned by one
// island model and never copied.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "algorithms/migration.hpp"
#include "algorithms/representation.hpp"
#include "algorithms/rng.hpp"
#include "proto/algorithms.pb.h"
#include "proto/evo.pb.h"

namespace evo::algorithms {

/// One member of a deme: its genome and (maximised) fitness.
struct Individual {
  proto::Genome genome;
  double fitness{-std::numeric_limits<double>::infinity()};
  // Heritage fitness (algorithms/detail/heritage.hpp): once evaluated, the weight W of the
  // fitness estimate (0 counts as 1); before, the parents' discounted weight and estimate.
  double heritage_weight{0.0};
  double heritage_prior{0.0};
};

/// One evaluation an engine asks for; `id` is engine-local.
struct EvalRequest {
  std::uint64_t id{0};
  proto::Genome genome;
};

/// One deme's ask/tell evolutionary algorithm; see the file comment for the contract.
class Engine {
 public:
  // Not copyable: owned by one island model through unique_ptr.
  Engine() = default;
  Engine(const Engine&) = delete;
  Engine& operator=(const Engine&) = delete;
  virtual ~Engine() = default;

  /// The registered name ("steady_state", "generational").
  virtual std::string name() const = 0;

  /// Up to `n` new evaluation requests; none while the engine waits for results.
  std::vector<EvalRequest> ask(std::size_t n);
  /// Folds in the fitness of request `id`; false (and no change) for an unknown or told id.
  bool tell(std::uint64_t id, double fitness);

  /// Requests handed out and not yet told.
  virtual std::size_t pending() const = 0;
  /// Results folded in so far.
  virtual std::uint64_t evaluations() const = 0;
  /// The evaluated members, in position order. Valid until the next non-const call.
  virtual std::vector<const Individual*> population() const = 0;

  /// Copies of min(k, population size) evaluated members chosen by `policy`.
  std::vector<Individual> emigrants(std::size_t k, const SelectionPolicy& policy, Rng& rng) const;
  /// Puts `immigrants` (which carry their fitness) in place of members chosen by `policy`
  /// among the replaceable ones (never one locked by in-flight work); returns how many went in.
  std::size_t immigrate(const std::vector<Individual>& immigrants, const ReplacementPolicy& policy,
                        Rng& rng);

  /// Every bit of the engine's state.
  virtual proto::EngineSnapshot snapshot() const = 0;
  /// Replaces the state with `snapshot`'s. @pre the engine was built from the same spec.
  /// @throws InvalidInput ("snapshot: ...") if the snapshot does not fit this engine.
  virtual void restore(const proto::EngineSnapshot& snapshot) = 0;

 protected:
  /// Members immigrants may replace: evaluated and not used by in-flight work.
  virtual std::vector<Individual*> replaceable() = 0;

 private:
  virtual std::vector<EvalRequest> do_ask(std::size_t n) = 0;
  virtual bool do_tell(std::uint64_t id, double fitness) = 0;
};

/// Makes one deme's engine from its spec, the job's representation and a seed.
using EngineFactory = std::function<std::unique_ptr<Engine>(
    const proto::DemeSpec& spec, std::shared_ptr<const Representation> representation,
    std::uint64_t seed)>;

/// Name -> engine factory. Factories validate the spec and throw InvalidInput naming the field.
class EngineRegistry {
 public:
  /// Registers `factory` under `name`. @pre the name is not registered yet.
  void add(const std::string& name, EngineFactory factory);
  /// Builds engine `name`. @throws InvalidInput for an unknown name or a bad spec.
  std::unique_ptr<Engine> make(const std::string& name, const proto::DemeSpec& spec,
                               std::shared_ptr<const Representation> representation,
                               std::uint64_t seed) const;
  bool contains(const std::string& name) const { return factories_.count(name) > 0; }

  /// The engines built into evo: "steady_state" and "generational".
  static const EngineRegistry& builtin();

 private:
  std::map<std::string, EngineFactory> factories_;
};

/// The registered name of the engine `spec` selects; an unset spec means "steady_state".
std::string engine_name(const proto::EngineSpec& spec);

/// Builds the engine `spec.engine()` selects from the built-in registry.
/// @throws InvalidInput naming the field if the spec is malformed.
std::unique_ptr<Engine> make_engine(const proto::DemeSpec& spec,
                                    std::shared_ptr<const Representation> representation,
                                    std::uint64_t seed);

}  // namespace evo::algorithms
