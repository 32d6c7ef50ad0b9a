#pragma once
// Representation: what a genome is and how it varies (random genomes, crossover, mutation).
//
// Models: the genome operators of one genome kind, configured once per job from the
// problem's proto::GenomeSchema and the job's proto::VariationSpec.
// Required: name(), random_genome(), crossover() (two parents -> two children), mutate(),
// validate() (throws InvalidInput with a message naming the gene and value), diversity().
// Thread-safety: every member is const; all randomness comes from the Rng passed in, so one
// Representation may be shared by all engines of a job.
// Determinism: same genome(s) and Rng state => same result.
//
// A virtual interface (not a pagmo value wrapper): representations are built once per job and
// shared read-only by the engines, never copied.

#include <cstddef>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "algorithms/rng.hpp"
#include "proto/evo.pb.h"

namespace evo::algorithms {

/// The genome operators of one genome kind; see the file comment for the contract.
class Representation {
 public:
  // Not copyable: shared read-only by every engine of a job.
  Representation() = default;
  Representation(const Representation&) = delete;
  Representation& operator=(const Representation&) = delete;
  virtual ~Representation() = default;

  /// A short name of the representation, e.g. "real_vector".
  virtual std::string name() const = 0;
  /// A genome drawn uniformly from the search space.
  virtual proto::Genome random_genome(Rng& rng) const = 0;
  /// Member `member` (0, 1, ...) of a deme's initial population; the engines build their
  /// first members with this. Default: random_genome(). A seeded representation hands out
  /// its seed population here (algorithms/representations/seeded.hpp).
  virtual proto::Genome initial_genome(std::size_t member, Rng& rng) const {
    static_cast<void>(member);
    return random_genome(rng);
  }
  /// Two children of `first` and `second` by the configured crossover.
  virtual std::pair<proto::Genome, proto::Genome> crossover(const proto::Genome& first,
                                                            const proto::Genome& second,
                                                            Rng& rng) const = 0;
  /// Mutates `genome` in place by the configured mutation.
  virtual void mutate(proto::Genome& genome, Rng& rng) const = 0;
  /// @throws InvalidInput ("genome: ...") if `genome` does not fit the schema.
  virtual void validate(const proto::Genome& genome) const = 0;
  /// Representation-defined spread of a population in [0, 1] (0 for fewer than 2 genomes).
  virtual double diversity(const std::vector<const proto::Genome*>& genomes) const = 0;
};

/// Builds the representation for `schema` varied by `variation`, dispatching on the schema's
/// kind: REAL_VECTOR and INT_VECTOR take a vector variation (unset: the Paper I default,
/// DIFFERENCE crossover and CREEP mutation), UTILITY a utility variation (unset: SUF), LGP an
/// lgp variation (unset: all crossovers non-homologous, one instruction per mutation).
/// @throws InvalidInput naming the field ("demes.variation.vector.gene_fraction: ...",
/// "schema: ...", "demes.variation: ..." for a variation of the other kind) if either is
/// malformed or they do not fit together.
std::shared_ptr<const Representation> make_representation(const proto::GenomeSchema& schema,
                                                          const proto::VariationSpec& variation);

}  // namespace evo::algorithms
