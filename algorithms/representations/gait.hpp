#pragma once
// GaitRepresentation: Paper VII's state-sequence gaits (docs/papers/gaits.md), GAIT genomes of the
// problem's schema.gait varied by a GaitVariationSpec (algorithms/gait/operators.hpp).
//
// random_genome: with a seed gait in the schema (Paper VII: the standard gait), a copy of
//   the seed mutated once by mutate() ("30 copies of the SG, each mutated once"), so an
//   engine's generation 0 is the paper's initial population; without a seed, initial_states
//   states with set values and ramps uniform within the bounds.
// crossover: none (Paper VII uses mutation only): the children are copies of the parents.
// mutate: parametric creep mutation of the free genes, then structural insertion.
// validate: 1..max_states states, each with `servos` set values in [angle_min, angle_max]
//   and a ramp in [0, ramp_max].
// Diversity: the mean over pairs of the share of genes that differ, states compared by
//   position; a state present in only one of the two counts as all its genes differing.

#include <string>
#include <utility>
#include <vector>

#include "algorithms/gait/operators.hpp"
#include "algorithms/representation.hpp"

namespace evo::algorithms {

/// GAIT genomes; see the file comment for the operators.
class GaitRepresentation final : public Representation {
 public:
  /// @throws InvalidInput naming the field ("schema.gait.servos: ...",
  /// "demes.variation.gait.angle_step: ...") if the schema or variation is malformed.
  GaitRepresentation(const proto::GenomeSchema& schema, const proto::GaitVariationSpec& variation);

  std::string name() const override { return "gait"; }
  proto::Genome random_genome(Rng& rng) const override;
  std::pair<proto::Genome, proto::Genome> crossover(const proto::Genome& first,
                                                    const proto::Genome& second,
                                                    Rng& rng) const override;
  void mutate(proto::Genome& genome, Rng& rng) const override;
  /// @throws InvalidInput naming the state and value
  /// ("genome.gait.states[2].angles[4]: 230 outside [0, 225]").
  void validate(const proto::Genome& genome) const override;
  double diversity(const std::vector<const proto::Genome*>& genomes) const override;

  const gait::GaitBounds& bounds() const { return bounds_; }
  const gait::GaitRates& rates() const { return rates_; }
  /// The seed gait (empty: none).
  const proto::GaitGenome& seed() const { return seed_; }

 private:
  gait::GaitBounds bounds_;
  gait::GaitRates rates_;
  proto::GaitGenome seed_;
  int initial_states_{6};
};

/// Validates a GAIT genome against `bounds` (GaitRepresentation::validate's checks) so that
/// problems can check genomes from the network without building a representation.
/// @throws InvalidInput as GaitRepresentation::validate.
void validate_gait(const proto::Genome& genome, const gait::GaitBounds& bounds);

/// The bounds a GaitSchema describes (zeros resolved to Paper VII's values).
/// @throws InvalidInput naming the field if the schema is malformed.
gait::GaitBounds gait_bounds(const proto::GaitSchema& schema);

}  // namespace evo::algorithms
