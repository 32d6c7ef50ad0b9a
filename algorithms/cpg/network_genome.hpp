#pragma once
// The pilot study's network genome (thesis §5.4.1): a fixed-length real vector of
// `max_units` chromosomes, one per unit, each
//   [active, output, sign, bias, time_scale, initial, (present_j, weight_j [, b_j]) j=0..N-1]
// where active, output, sign and present_j are real genes in [0, 1] read as true when ≥ 0.5
// (binary presence as a thresholded real gene, so the vector operators apply unchanged):
// active = the unit exists, output = it is an output unit (else internal), sign = +1 (else
// −1), present_j = the connection from unit j (self included) exists. weight_j is w_ij
// (a_ij for the oscillator, which also has b_ij). bias is the unit's u0 / θ / E / tonic
// drive (models.hpp); time_scale g in [−2, 2] multiplies its time constants by 2^g; initial
// is the first state variable's start value. Inactive units and connections from or to them
// are dropped, so structural evolution varies the network between 0 and max_units units.
//
// The thesis names the chromosome's contents but not the per-neuron constants or ranges;
// bias, time_scale and initial genes and all ranges below are ours (a unit whose time
// constants cannot change could not match a target signal's period).

#include <cstddef>
#include <vector>

#include "algorithms/cpg/models.hpp"

namespace evo::algorithms::cpg {

/// Pilot study: "a genome consisting of five chromosomes" (thesis §5.4.1).
inline constexpr int kPilotMaxUnits = 5;

/// Gene ranges of one model's chromosomes (ours; see the file comment).
struct GeneRanges {
  double bias_lower, bias_upper;
  double weight_lower, weight_upper;
};
/// Ekeberg bias [0, 1], weights [0, 2] (a strength; the presynaptic sign decides excitatory or
/// inhibitory); CTRNN [−5, 5] and [−5, 5]; Matsuoka [0, 2] and [−3, 3]; oscillator E in
/// [0.05, 1] and a, b in [−1, 1].
GeneRanges default_ranges(Model model);

/// Where each gene of a network genome is. All positions count from 0.
class NetworkLayout {
 public:
  static constexpr int kActive = 0, kOutput = 1, kSign = 2, kBias = 3, kTimeScale = 4,
                       kInitial = 5, kFixedGenes = 6;
  static constexpr double kTimeScaleExponent = 2.0;  // g in [-2, 2]
  static constexpr double kInitialRange = 0.5;        // initial in [-0.5, 0.5]

  /// @pre max_units >= 1.
  NetworkLayout(Model model, int max_units);
  NetworkLayout(Model model, int max_units, GeneRanges ranges);

  Model model() const { return model_; }
  int max_units() const { return max_units_; }
  /// Genes per connection: 3 for the oscillator (present, a, b), 2 otherwise.
  int genes_per_connection() const { return model_ == Model::kOscillator ? 3 : 2; }
  int genes_per_unit() const { return kFixedGenes + max_units_ * genes_per_connection(); }
  std::size_t size() const {
    return static_cast<std::size_t>(genes_per_unit()) * static_cast<std::size_t>(max_units_);
  }
  /// Index of gene `gene` (kActive ...) of unit `unit`.
  std::size_t gene(int unit, int gene) const {
    return static_cast<std::size_t>(unit * genes_per_unit() + gene);
  }
  /// Index of field `field` (0 present, 1 weight, 2 b) of the connection from `from` to `unit`.
  std::size_t connection(int unit, int from, int field) const {
    return gene(unit, kFixedGenes + from * genes_per_connection() + field);
  }
  /// Per-gene bounds, size() each.
  std::vector<double> lower() const;
  std::vector<double> upper() const;

  /// The network the genes describe (active units only, in gene order).
  /// @pre genes.size() == size() and every gene is finite and within its bounds (callers check
  /// network data and throw InvalidInput first).
  CpgNetwork decode(const std::vector<double>& genes, const ModelConstants& constants = {}) const;

 private:
  Model model_;
  int max_units_;
  GeneRanges ranges_;
};

/// A gene read as a bit: true when ≥ 0.5.
inline bool gene_bit(double gene) { return gene >= 0.5; }

}  // namespace evo::algorithms::cpg
