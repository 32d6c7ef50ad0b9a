#pragma once
// UtilityRepresentation: the utility-function (UF) genomes of Papers IV and V, one
// polynomial per behaviour, varied by Paper V's SUF method or one of its modified methods
// M1-M6 (proto::UtilityVariationSpec::Method; docs/papers/uf.md).
//
// Random genomes: SUF: complete polynomials, every exponent vector of total degree <= d once,
//   in the graded order of algorithms/uf/terms.hpp. M1, M3, M5: the same complete set in a
//   random order ("N = N_t random polynomial terms", complete and unique). M2, M4, M6: N
//   uniform in [1, N_t] terms per polynomial, each with exponents drawn uniformly from the
//   complete set (duplicates allowed). Coefficients are uniform in [-range, range)
//   (coefficient_range of the schema; the papers give none, 0 means kDefaultCoefficientRange).
// Crossover: SUF: one-point crossover on the sequence of polynomials (a cut in [1, P - 1];
//   the polynomials after it are swapped whole; with P = 1 the children are copies). M1-M6:
//   per polynomial, a two-point crossover on the term sequences. ALIGNED cuts (the default):
//   two cut points c1 <= c2 in [0, min(n_a, n_b)], and the terms [c1, c2) are exchanged, so
//   each child keeps its first parent's term counts. INDEPENDENT cuts: a segment [a1, a2) of
//   the first parent's terms and [b1, b2) of the second's (points drawn independently, so
//   the lengths may differ and change) are exchanged; a draw that would empty a child's
//   polynomial is redrawn. M3 and M4 then fuse duplicate terms (c = c1 + c2).
// Mutation: each coefficient with probability scale / N gets a Gaussian step of sigma *
//   range. SUF: N = N_t, the terms of a complete genome, scale 3 (Paper V: 3 / N_t). M1-M6:
//   N = n_c, the current total terms of the genome (Paper V §V: "the (variable) total number
//   of terms in the utility functions of a given individual"), scale 1. M5 and M6 then give
//   each term with probability 1 / (5 n_c) a new coefficient (uniform in the range) and new
//   exponents (uniform among the other exponent vectors of degree <= d); with redraw
//   ONE_TERM_RARELY (the other reading of Paper V) a child instead has, with probability
//   1 / (5 n_c), one of its terms redrawn so, chosen uniformly. Coefficients are
//   not clamped: fused coefficients may leave the range anyway, and the arbitration only
//   compares utilities.
// Diversity: the polynomials as functions: at each of the N_t complete exponent positions,
//   a genome's effective coefficient is the sum of its coefficients on that exponent vector
//   (0 if absent); the result is the mean over positions of the population std divided by
//   2 * range (VectorRepresentation's std / (upper - lower)), at most 1.

#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "algorithms/representation.hpp"
#include "algorithms/uf/terms.hpp"

namespace evo::algorithms {

/// Initial coefficients are uniform in [-1, 1] unless the schema says otherwise (our
/// choice: Papers IV and V say only "random values within a given range").
inline constexpr double kDefaultCoefficientRange = 1.0;
/// SUF mutation rate 3 / N_t (Paper V §V, after Paper IV's Table 1).
inline constexpr double kSufMutationScale = 3.0;
/// M1-M6 mutation rate 1 / n_c (Paper V §V).
inline constexpr double kModifiedMutationScale = 1.0;
/// The exponent (term redraw) mutation of M5 and M6 runs at 1 / (5 n_c) (Paper V §V).
inline constexpr double kRedrawRateDivisor = 5.0;
/// The Gaussian coefficient step as a fraction of the range. The papers do not give the
/// step; 0.3 brings our Table I closest to Paper V's (docs/papers/uf.md): at 0.1,
/// 4 of SUF's 10 runs stalled on a 10-40 point strategy; at 1.0 SUF matched the paper but
/// M2 no longer trailed M1 (the strong step makes up for M2's fixed, short term lists).
inline constexpr double kDefaultCoefficientSigma = 0.3;
/// The largest mutation_scale and coefficient_sigma a job may set (a rate scale / N above 1
/// mutates every coefficient; a step of 100 ranges is noise).
inline constexpr double kMaxMutationScale = 1e6;
inline constexpr double kMaxCoefficientSigma = 100.0;
/// The widest coefficient range a schema may give.
inline constexpr double kMaxCoefficientRange = 1e12;
/// Bounds that keep a schema from the network within memory.
inline constexpr std::uint32_t kMaxUtilityVariables = 1024;
inline constexpr std::uint64_t kMaxCompleteTerms = 1'000'000;

/// UF polynomial genomes; see the file comment for the operators.
class UtilityRepresentation final : public Representation {
 public:
  using Method = proto::UtilityVariationSpec::Method;

  /// @throws InvalidInput naming the field ("schema.utility.degree: ...",
  /// "demes.variation.utility.mutation_scale: ...") if the schema or variation is malformed.
  UtilityRepresentation(const proto::GenomeSchema& schema,
                        const proto::UtilityVariationSpec& variation);

  std::string name() const override { return "utility"; }
  proto::Genome random_genome(Rng& rng) const override;
  std::pair<proto::Genome, proto::Genome> crossover(const proto::Genome& first,
                                                    const proto::Genome& second,
                                                    Rng& rng) const override;
  void mutate(proto::Genome& genome, Rng& rng) const override;
  /// @throws InvalidInput naming the polynomial, term and field
  /// ("genome.utility.polynomials[1].terms[4].exponents: ...").
  void validate(const proto::Genome& genome) const override;
  double diversity(const std::vector<const proto::Genome*>& genomes) const override;

  Method method() const { return method_; }
  /// Per polynomial variable counts (what uf::UtilitySet takes).
  const std::vector<std::uint32_t>& variables() const { return variables_; }
  std::size_t polynomial_count() const { return variables_.size(); }
  std::uint32_t degree() const { return degree_; }
  double coefficient_range() const { return range_; }
  /// The effective mutation scale and coefficient sigma (defaults applied).
  double mutation_scale() const { return scale_; }
  double coefficient_sigma() const { return sigma_; }
  /// Where M1-M6's two-point crossover cuts the term sequences.
  proto::UtilityVariationSpec::Cuts crossover_cuts() const { return cuts_; }
  /// How M5 and M6 apply their redraw rate (per term, or once per child).
  proto::UtilityVariationSpec::Redraw redraw_mode() const { return redraw_mode_; }
  /// N_t: the terms of a complete genome (Paper V eq. (8): 214 for its three utilities).
  std::uint64_t complete_terms() const { return complete_terms_; }
  /// The complete exponent set of polynomial j, in the order of uf::complete_exponents.
  const std::vector<uf::Exponents>& complete_exponents(std::size_t polynomial) const {
    return complete_[polynomial];
  }
  /// True for the methods whose initial polynomials are complete (SUF, M1, M3, M5).
  bool starts_complete() const;
  /// True for M3 and M4 (fuse duplicates after crossover).
  bool fuses() const;
  /// True for M5 and M6 (term redraw mutation).
  bool redraws() const;
  /// The per-coefficient mutation probability for `genome` (scale / N_t or scale / n_c).
  double coefficient_rate(const proto::Genome& genome) const;
  /// The redraw probability of M5 and M6 for `genome` (0 for the others): per term
  /// (PER_TERM) or per child (ONE_TERM_RARELY).
  double redraw_rate(const proto::Genome& genome) const;

 private:
  // Position of `term`'s exponents in complete_[polynomial], or -1 if it has none there.
  std::int64_t complete_index(std::size_t polynomial, const proto::PolynomialTerm& term) const;
  std::uint64_t term_count(const proto::Genome& genome) const;
  // Gives `term` of polynomial j a new coefficient and other exponents of the complete set.
  void redraw_term(std::size_t polynomial, proto::PolynomialTerm& term, Rng& rng) const;

  Method method_{proto::UtilityVariationSpec::SUF};
  std::vector<std::uint32_t> variables_;         // (polynomials)
  std::uint32_t degree_{0};
  double range_{kDefaultCoefficientRange};
  double scale_{kSufMutationScale};
  double sigma_{kDefaultCoefficientSigma};
  proto::UtilityVariationSpec::Cuts cuts_{proto::UtilityVariationSpec::ALIGNED};
  proto::UtilityVariationSpec::Redraw redraw_mode_{proto::UtilityVariationSpec::PER_TERM};
  std::uint64_t complete_terms_{0};
  std::vector<std::vector<uf::Exponents>> complete_;            // (polynomials) x (N_t,j)
  std::vector<std::map<uf::Exponents, std::size_t>> position_;  // (polynomials) inverse
};

}  // namespace evo::algorithms
