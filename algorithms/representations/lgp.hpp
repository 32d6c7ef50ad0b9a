#pragma once
// LgpRepresentation: linear genetic programs of Papers II and III (docs/papers/lgp-bipeds.md), one or more
// programs per genome for the virtual register machine of the problem's schema.lgp.
//
// random_genome: Algorithm 2.2 per program (lgp::random_program). crossover: per program
//   index (Paper III's B1 with B1, B2 with B2), two-point; homologous with probability
//   homologous_fraction, else non-homologous (lgp::crossover_genomes). mutate: one
//   instruction (instruction_rate 0, Paper II) or each instruction with instruction_rate, at
//   least one (lgp::mutate_genome). validate: Vrm::decode, i.e. the checks a problem's
//   decode makes before running. The operators are in algorithms/lgp/operators.hpp.
// Diversity: 1 minus the mean share of the population holding each instruction: over every
//   instruction occurrence (program index, src1, src2, op, dst) of every genome, the share of
//   genomes holding that instruction in that program, averaged and rescaled so that a
//   population of copies gives 0 and one whose genomes share no instruction gives 1.
//   Program lengths alone would miss convergence of content; whole-genome identity would
//   read 1 as soon as crossover made every genome slightly different.

#include <string>
#include <utility>
#include <vector>

#include "algorithms/lgp/operators.hpp"
#include "algorithms/lgp/vrm.hpp"
#include "algorithms/representation.hpp"

namespace evo::algorithms {

/// LGP genomes; see the file comment for the operators.
class LgpRepresentation final : public Representation {
 public:
  /// @throws InvalidInput naming the field ("schema.lgp.calculation_registers: ...",
  /// "demes.variation.lgp.homologous_fraction: ...") if the schema or variation is malformed.
  LgpRepresentation(const proto::GenomeSchema& schema, const proto::LgpVariationSpec& variation);

  std::string name() const override { return "lgp"; }
  proto::Genome random_genome(Rng& rng) const override;
  std::pair<proto::Genome, proto::Genome> crossover(const proto::Genome& first,
                                                    const proto::Genome& second,
                                                    Rng& rng) const override;
  void mutate(proto::Genome& genome, Rng& rng) const override;
  /// @throws InvalidInput naming the program and element
  /// ("genome.lgp.programs[0].code[13]: register 80 out of range (0..66)").
  void validate(const proto::Genome& genome) const override;
  double diversity(const std::vector<const proto::Genome*>& genomes) const override;

  /// The machine genomes are decoded for.
  const lgp::Vrm& vrm() const { return vrm_; }
  const lgp::InitialLength& initial_length() const { return initial_length_; }
  double homologous_fraction() const { return homologous_fraction_; }
  double instruction_rate() const { return instruction_rate_; }

 private:
  lgp::Vrm vrm_;
  lgp::InitialLength initial_length_;
  double homologous_fraction_{0.0};
  double instruction_rate_{0.0};
};

}  // namespace evo::algorithms
