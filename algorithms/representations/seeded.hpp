#pragma once
// SeededRepresentation: another representation whose "random" genomes are copies of one seed
// genome with chosen genes redrawn (JobSpec.initial_population; Paper VI Methods 2 and 3,
// phase 2: clone phase 1's best, randomise the genes of the newly unlocked joints).
//
// random_genome(): the seed with the genes in `randomise` taken from a genome the wrapped
// representation draws (uniform within the bounds), so the engines' initial populations are
// the clone plus re-randomised genes only where asked. With `evolve_only_randomised`,
// crossover() and mutate() reset every other gene to the seed's value afterwards: only the
// randomised genes evolve. validate() and diversity() are the wrapped representation's.
// Gene masks apply to REAL_VECTOR and INT_VECTOR genomes; other kinds can only be cloned.
// With `whole_population` (a run's final population, resolved into `population`), each deme
// gets its own instance: initial_genome(i) is member i mod n of that deme's seed members.
// Thread-safety and determinism: as the wrapped representation (all members const).

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "algorithms/representation.hpp"
#include "proto/evo.pb.h"

namespace evo::algorithms {

/// A representation seeded from one genome; see the file comment.
class SeededRepresentation final : public Representation {
 public:
  /// @throws InvalidInput naming the field ("initial_population.genome: ...",
  /// "initial_population.randomise_genes: ...") if the seed does not fit `inner` or an index
  /// is outside the genome.
  /// `deme` picks the seed population's deme (deme mod its size) when `spec` has one.
  /// @throws InvalidInput also for a whole_population without resolved members, with
  /// `randomise`, or with a member that does not fit `inner`.
  SeededRepresentation(std::shared_ptr<const Representation> inner,
                       const proto::InitialPopulationSpec& spec, std::uint32_t deme = 0);

  std::string name() const override { return "seeded " + inner_->name(); }
  proto::Genome random_genome(Rng& rng) const override;
  proto::Genome initial_genome(std::size_t member, Rng& rng) const override;
  std::pair<proto::Genome, proto::Genome> crossover(const proto::Genome& first,
                                                    const proto::Genome& second,
                                                    Rng& rng) const override;
  void mutate(proto::Genome& genome, Rng& rng) const override;
  void validate(const proto::Genome& genome) const override { inner_->validate(genome); }
  double diversity(const std::vector<const proto::Genome*>& genomes) const override {
    return inner_->diversity(genomes);
  }

  const proto::Genome& seed() const { return seed_; }
  /// The genes redrawn per member, sorted, without repeats.
  const std::vector<int>& randomised() const { return randomise_; }

 private:
  // Copies the genes marked in `from_seed` (1) from the seed into `genome`.
  void copy_from_seed(proto::Genome& genome, const std::vector<char>& from_seed) const;

  std::shared_ptr<const Representation> inner_;
  proto::Genome seed_;
  std::vector<int> randomise_;
  std::vector<char> fixed_;  // (genes) 1: not randomised, taken from the seed
  std::vector<proto::Genome> members_;  // whole_population: this deme's seeds, best first
  bool evolve_only_randomised_{false};
};

/// Wraps `inner` when `spec` has an initial population (for deme `deme`); returns `inner`
/// otherwise.
/// @throws InvalidInput as SeededRepresentation's constructor.
std::shared_ptr<const Representation> seed_representation(
    std::shared_ptr<const Representation> inner, const proto::JobSpec& spec,
    std::uint32_t deme = 0);

/// Whether the demes of `spec` need one seed_representation() each (a seed population).
bool seeds_per_deme(const proto::JobSpec& spec);

}  // namespace evo::algorithms
