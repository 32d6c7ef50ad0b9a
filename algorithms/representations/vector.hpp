#pragma once
// VectorRepresentation: fixed-length real or integer vectors with per-gene bounds.
//
// Crossovers (proto::VectorVariationSpec::Crossover):
//   DIFFERENCE (Paper I): child_k[i] = parent_k[i] + alpha_ki (p1[i] - p2[i]), alpha_ki = +-1
//     drawn per child and gene; ONE_POINT, TWO_POINT (swap the segment [a, b)), UNIFORM (swap
//     each gene with probability 1/2), NO_CROSSOVER (copies).
// Mutations (proto::VectorVariationSpec::Mutation):
//   CREEP (Paper I): round(gene_fraction * n) genes (at least one), chosen at random with
//     repeats, each get c +- m with m uniform in [0, creep_range * range); with a
//     creep_range_pattern gene i's largest step is pattern[i mod pattern length] * range
//     instead (Paper I: 6% for delay genes, 33% for speed and servo genes);
//   GAUSSIAN: each gene with probability gene_probability gets N(0, gaussian_sigma * range);
//   UNIFORM_RESET: each gene with probability gene_probability is redrawn in its bounds.
// Every result is clamped to the bounds; integer genes are rounded first, and their bounds are
// [ceil(lower), floor(upper)].

#include <string>
#include <utility>
#include <vector>

#include "algorithms/representation.hpp"

namespace evo::algorithms {

/// Paper I: the fraction of genes CREEP mutation changes in a child (repeats allowed).
inline constexpr double kPaper1GeneFraction = 0.2;
/// Paper I: CREEP's largest step as a fraction of the gene's range (servo and speed genes).
inline constexpr double kPaper1CreepRange = 0.33;
/// GAUSSIAN's default sigma as a fraction of the gene's range.
inline constexpr double kDefaultGaussianSigma = 0.1;

/// Real or integer vector genomes with bounds; see the file comment for the operators.
class VectorRepresentation final : public Representation {
 public:
  /// @throws InvalidInput naming the field if the schema or the variation is malformed.
  VectorRepresentation(const proto::GenomeSchema& schema,
                       const proto::VectorVariationSpec& variation);

  std::string name() const override;
  proto::Genome random_genome(Rng& rng) const override;
  std::pair<proto::Genome, proto::Genome> crossover(const proto::Genome& first,
                                                    const proto::Genome& second,
                                                    Rng& rng) const override;
  void mutate(proto::Genome& genome, Rng& rng) const override;
  void validate(const proto::Genome& genome) const override;
  /// The mean over genes of (population std of the gene) / (the gene's range).
  double diversity(const std::vector<const proto::Genome*>& genomes) const override;

  /// Number of genes.
  std::size_t length() const { return lower_.size(); }
  bool is_integer() const { return integer_; }
  /// The effective CREEP gene fraction, creep range, Gaussian sigma and per-gene probability.
  double gene_fraction() const { return gene_fraction_; }
  double creep_range() const { return creep_range_; }
  /// CREEP's largest step of `gene` as a fraction of its range.
  double creep_range(std::size_t gene) const {
    return creep_ranges_.empty() ? creep_range_ : creep_ranges_[gene];
  }
  double gaussian_sigma() const { return gaussian_sigma_; }
  double gene_probability() const { return gene_probability_; }

  /// The genome's genes as doubles. @pre the genome has this representation's kind.
  std::vector<double> values(const proto::Genome& genome) const;
  /// A genome of this kind holding `values`, rounded (integer) and clamped to the bounds.
  proto::Genome make_genome(const std::vector<double>& values) const;

 private:
  double clamp_gene(std::size_t gene, double value) const;

  bool integer_{false};
  std::vector<double> lower_;  // (length) effective lower bounds
  std::vector<double> upper_;  // (length) effective upper bounds
  proto::VectorVariationSpec::Crossover crossover_{proto::VectorVariationSpec::DIFFERENCE};
  proto::VectorVariationSpec::Mutation mutation_{proto::VectorVariationSpec::CREEP};
  double gene_fraction_{kPaper1GeneFraction};
  double creep_range_{kPaper1CreepRange};
  std::vector<double> creep_ranges_;  // (length) from creep_range_pattern, or empty
  double gaussian_sigma_{kDefaultGaussianSigma};
  double gene_probability_{0.0};
};

}  // namespace evo::algorithms
