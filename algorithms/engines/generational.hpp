#pragma once
// GenerationalEngine: the generational GA of Papers IV-VI (docs/papers/uf.md).
//
// Generation 0 is `size` random genomes. Every later generation is the `elitism` best parents,
// copied with their fitness (not re-evaluated), plus `size - elitism` offspring. Offspring are
// bred lazily, a pair at a time when ask() needs one: two tournament selections from the
// parents (`tournament_size` distinct members; with probability p_best the tournament's best
// wins, otherwise a uniformly chosen other member), crossover with crossover_probability (else
// copies), each child mutated with mutation_probability; a pair's second child is dropped when
// only one slot is left. A generation completes when all its offspring are told; until then
// ask() returns nothing once every offspring is handed out. Immigrants go into the current
// parent population (in generation 0: into the members already told), so later offspring and
// the next elites can come from them. With DemeSpec.heritage = gamma > 0 a child's fitness is
// its evaluation blended with its parents' discounted estimates (algorithms/detail/heritage.hpp;
// a crossed child has both parents, a copied one its own); elites keep theirs.

#include <cstdint>
#include <memory>
#include <vector>

#include "algorithms/engine.hpp"

namespace evo::algorithms {

/// The generational tournament-selection engine; see the file comment.
class GenerationalEngine final : public Engine {
 public:
  /// The registered name.
  static constexpr const char* kName = "generational";
  /// The smallest deme a generation can be bred in.
  static constexpr std::uint32_t kMinimumSize = 2;
  /// The default tournament size (GenerationalSpec.tournament_size = 0).
  static constexpr std::uint32_t kDefaultTournamentSize = 2;

  /// @throws InvalidInput naming the field ("demes.size: ...",
  /// "demes.engine.generational.p_best: ...") if `spec` is malformed.
  GenerationalEngine(const proto::DemeSpec& spec,
                     std::shared_ptr<const Representation> representation, std::uint64_t seed);

  std::string name() const override { return kName; }
  std::size_t pending() const override { return handed_ - told_; }
  std::uint64_t evaluations() const override { return evaluations_; }
  std::vector<const Individual*> population() const override;
  proto::EngineSnapshot snapshot() const override;
  void restore(const proto::EngineSnapshot& snapshot) override;

  /// Completed generations (0 while generation 0 is being evaluated).
  std::uint64_t generation() const { return generation_; }
  /// The last complete generation (empty during generation 0).
  const std::vector<Individual>& parents() const { return parents_; }

 protected:
  std::vector<Individual*> replaceable() override;

 private:
  std::vector<EvalRequest> do_ask(std::size_t n) override;
  bool do_tell(std::uint64_t id, double fitness) override;
  std::size_t offspring_count() const;
  void breed();
  std::size_t select_parent();
  void complete_generation();

  // Co-owned by every engine of the job; immutable.
  std::shared_ptr<const Representation> representation_;
  Rng rng_;
  std::uint32_t size_{0};
  std::uint32_t tournament_size_{kDefaultTournamentSize};
  double p_best_{1.0};
  double crossover_probability_{0.0};
  double mutation_probability_{0.0};
  std::uint32_t elitism_{0};
  double heritage_{0.0};  // DemeSpec.heritage: the discount gamma, 0 = off

  std::vector<Individual> parents_;
  std::vector<Individual> offspring_;        // (offspring_count()) the generation being built
  std::vector<std::uint8_t> offspring_told_;  // (offspring_count())
  std::size_t created_{0};
  std::size_t handed_{0};
  std::size_t told_{0};
  std::uint64_t generation_{0};
  std::uint64_t base_id_{1};  // id of offspring slot 0 of this generation
  std::uint64_t evaluations_{0};
};

}  // namespace evo::algorithms
