#pragma once
// The genetic operators of linear genetic programs (Papers II and III) on genome programs
// (proto::LgpProgram, 4 integers an instruction), for the registers and ops of a Vrm.
//
// random_program (Algorithm 2.2): the length is round(Gaussian(mean, sd)) clamped to
//   [min, max] of InitialLength; each instruction gets an op uniform in the op set, a dst
//   uniform among the calculation registers and two sources uniform among all registers
//   (io, calculation, constants, sensors; src2 is drawn for sin too, where it is ignored).
// homologous_crossover: two distinct cut points p1 < p2 uniform in [0, min(la, lb)]; the
//   segment [p1, p2) is exchanged between the parents at the same positions, so both children
//   keep their parent's length (Paper II's 4:1 homologous share).
// two_point_crossover (non-homologous): cut points drawn independently per parent (Paper
//   III's Figure 4: segments of different lengths, lengths change). The first parent's
//   segment [a1, a2) is two distinct uniform points in [0, la]; the second's is drawn the
//   same way but conditioned on both children having 1..max_length instructions (exactly
//   rejection sampling of its two points, done in closed form: its length s is drawn with
//   weight lb - s + 1 among the admissible lengths, then its start uniformly). Such a
//   length always exists for valid parents (s = min(la_segment, lb) works), so children are
//   never empty and never exceed max_length, with no retries. Segments are never empty.
// mutate_instruction: one change to one instruction, always to a different value. The kind
//   is uniform among those possible for the instruction: a register reference (one of src1,
//   src2, dst uniformly; a source becomes another register of the whole file, dst another
//   calculation register), the operator (another op of the op set), or a constant (a source
//   that refers to a constant register becomes another constant register: Paper III's
//   "change a constant to another randomly chosen constant"; possible only with >= 2
//   constants). A schema with one register and one op has nothing to change.
// Genomes (several programs, Paper III's dual controllers): crossover_genomes crosses
//   programs of the same index only, each pair independently (homologous with probability
//   homologous_fraction). mutate_genome with instruction_rate 0 changes exactly one
//   instruction, uniform over all instructions of the genome (so a program is chosen with
//   probability proportional to its length); with instruction_rate > 0 every instruction
//   of every program changes with that probability, and if none did, one uniform instruction
//   changes (at least one per mutated child).
//
// Randomness comes only from the Rng passed in: same inputs and Rng state => same output.
// Preconditions (EVO_DEMAND): inputs are valid for the Vrm (Vrm::decode accepts them).

#include <cstdint>
#include <utility>

#include "algorithms/lgp/vrm.hpp"
#include "algorithms/rng.hpp"
#include "proto/evo.pb.h"

namespace evo::algorithms::lgp {

/// Initial length distribution of random programs (Algorithm 2.2).
struct InitialLength {
  double mean{20.0};
  double sd{5.0};
  std::uint32_t min{1};
  std::uint32_t max{256};

  /// The schema's initial length with defaults applied (mean 0 = 20, sd 0 = mean / 4, min
  /// 0 = 1, max 0 = max_length). @throws InvalidInput naming the field
  /// ("schema.lgp.initial_length_min: 40 is above initial_length_max 32") if malformed.
  static InitialLength from_schema(const proto::LgpSchema& schema, std::uint32_t max_length);
};

/// A random instruction: op from the op set, dst a calculation register, sources any.
void random_instruction(const Vrm& vrm, Rng& rng, proto::LgpProgram& program);
/// A random program (Algorithm 2.2).
proto::LgpProgram random_program(const Vrm& vrm, const InitialLength& length, Rng& rng);
/// A random genome of vrm.programs() programs.
proto::LgpGenome random_genome(const Vrm& vrm, const InitialLength& length, Rng& rng);

/// Homologous two-point crossover; children keep their parents' lengths.
std::pair<proto::LgpProgram, proto::LgpProgram> homologous_crossover(
    const proto::LgpProgram& first, const proto::LgpProgram& second, Rng& rng);
/// Non-homologous two-point crossover; children have 1..max_length instructions.
/// @pre both parents have 1..max_length instructions.
std::pair<proto::LgpProgram, proto::LgpProgram> two_point_crossover(const proto::LgpProgram& first,
                                                                    const proto::LgpProgram& second,
                                                                    std::uint32_t max_length,
                                                                    Rng& rng);
/// Crosses programs of equal index; each pair homologous with probability
/// `homologous_fraction`. @pre both genomes have vrm.programs() valid programs.
std::pair<proto::LgpGenome, proto::LgpGenome> crossover_genomes(const Vrm& vrm,
                                                                const proto::LgpGenome& first,
                                                                const proto::LgpGenome& second,
                                                                double homologous_fraction,
                                                                Rng& rng);

/// The three changes of one instruction (Paper III: "change any of the register
/// destinations", "change the operator", "change a constant").
enum class MutationKind { kRegister, kOperator, kConstant };

/// Changes instruction `index` of `program` by `kind`, always to a different value; false
/// (nothing changed) if the instruction does not admit that kind (one op only, fewer than 2
/// constants or no constant source, ...). @pre index < the program's instructions.
bool mutate_instruction(const Vrm& vrm, proto::LgpProgram& program, std::uint32_t index,
                        MutationKind kind, Rng& rng);
/// Changes instruction `index` of `program` once by a kind drawn uniformly among those it
/// admits (see the file comment); false if it admits none. @pre index < its instructions.
bool mutate_instruction(const Vrm& vrm, proto::LgpProgram& program, std::uint32_t index, Rng& rng);
/// Mutates a genome: one instruction (instruction_rate 0) or each with instruction_rate, at
/// least one. Returns the number of instructions changed.
std::uint32_t mutate_genome(const Vrm& vrm, proto::LgpGenome& genome, double instruction_rate,
                            Rng& rng);

}  // namespace evo::algorithms::lgp
