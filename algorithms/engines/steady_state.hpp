#pragma once
// SteadyStateEngine: the steady-state tournament EA of Papers I-III.
//
// First the `size` initial members (random genomes) are asked and evaluated (ids 1..size).
// Then tournaments: 4 distinct members are drawn at random among those no in-flight tournament
// holds. FOUR_TOURNAMENT: the 2 better are the parents and the 2 worse are replaced.
// TWO_BINARY_TOURNAMENTS: the draws form 2 pairs; the pair winners mate and the pair losers are
// replaced. The parents' 2 children (crossover with crossover_probability, else copies; each
// mutated with mutation_probability) are asked, so they are evaluated before insertion (Paper
// III Algorithm 2.3); when both are told they replace the 2 losers. Up to `in_flight`
// tournaments run at once; their 4 members are locked (not drawn by another tournament and
// never replaced by immigrants) until they complete. Ties between equal fitnesses go to the
// member drawn first.
// With DemeSpec.heritage = gamma > 0, a child's fitness is its evaluation blended with its two
// parents' discounted estimates (algorithms/detail/heritage.hpp), computed when the tournament
// completes; members' heritage weights are saved in snapshots.

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "algorithms/engine.hpp"

namespace evo::algorithms {

/// The steady-state tournament engine; see the file comment.
class SteadyStateEngine final : public Engine {
 public:
  /// The registered name.
  static constexpr const char* kName = "steady_state";
  /// The smallest deme a 4-member tournament can run in.
  static constexpr std::uint32_t kMinimumSize = 4;

  /// Builds the engine and its initial random population.
  /// @throws InvalidInput naming the field ("demes.size: ...",
  /// "demes.engine.steady_state.crossover_probability: ...") if `spec` is malformed.
  SteadyStateEngine(const proto::DemeSpec& spec,
                    std::shared_ptr<const Representation> representation, std::uint64_t seed);

  std::string name() const override { return kName; }
  std::size_t pending() const override { return pending_; }
  std::uint64_t evaluations() const override { return evaluations_; }
  std::vector<const Individual*> population() const override;
  proto::EngineSnapshot snapshot() const override;
  void restore(const proto::EngineSnapshot& snapshot) override;

  /// True once every initial member is evaluated (tournaments can start).
  bool initialised() const { return init_told_ == members_.size(); }
  /// Tournaments started and not yet complete.
  std::size_t tournaments_in_flight() const { return tournaments_.size(); }
  /// True if member `position` is held by an in-flight tournament.
  bool locked(std::size_t position) const { return locked_[position] != 0; }
  /// All members, evaluated or not, in position order.
  const std::vector<Individual>& members() const { return members_; }

 protected:
  std::vector<Individual*> replaceable() override;

 private:
  struct Tournament {
    std::array<std::uint32_t, 4> members{};  // parents, parents, replaced, replaced
    std::array<proto::Genome, 2> children;
    std::array<std::uint64_t, 2> ids{};
    std::array<bool, 2> handed{};
    std::array<bool, 2> told{};
    std::array<double, 2> fitness{};
    bool without_crossover{false};  // child c is a copy of parent c (heritage)
  };

  std::vector<EvalRequest> do_ask(std::size_t n) override;
  bool do_tell(std::uint64_t id, double fitness) override;
  void start_tournament();
  std::uint32_t draw_unlocked();

  // Co-owned by every engine of the job; immutable.
  std::shared_ptr<const Representation> representation_;
  Rng rng_;
  proto::SteadyStateSpec::Variant variant_{proto::SteadyStateSpec::FOUR_TOURNAMENT};
  std::uint32_t in_flight_{1};
  double crossover_probability_{0.0};
  double mutation_probability_{0.0};
  double heritage_{0.0};  // DemeSpec.heritage: the discount gamma, 0 = off

  std::vector<Individual> members_;
  std::vector<std::uint8_t> evaluated_;  // (size) initial member told
  std::vector<std::uint8_t> locked_;     // (size) held by an in-flight tournament
  std::uint64_t init_asked_{0};
  std::uint64_t init_told_{0};
  std::vector<Tournament> tournaments_;  // in creation order
  std::uint64_t next_id_{0};
  std::uint64_t evaluations_{0};
  std::size_t pending_{0};
};

}  // namespace evo::algorithms
