#pragma once
// The virtual register machine (VRM) of Papers II and III: decoding, structural intron
// removal and the interpreter of linear genetic programs.
//
// A genome program (proto::LgpProgram) is a flat list of 4-integer instructions
// (src1, src2, op, dst) over the registers of a RegisterFile. Ops (Op): 1 add, 2 sub, 3 mul,
// 4 protected div (1e8 for a zero denominator), 5 sin (src1 only; src2 is carried but
// ignored), 6 if src1 > src2, 7 if src1 <= src2. A false condition skips the next
// instruction; when that instruction is itself a branch, the instruction it guards is
// skipped with it (C's `if (a) if (b) x;`, Brameier & Banzhaf's nested branches), so a chain
// of branches guards the first non-branch after it and that runs only if every condition in
// the chain holds.
//
// Use from a problem (decode once per evaluation, run every control step):
//
//   const lgp::Vrm vrm = lgp::Vrm::from_schema(schema.lgp());              // once per job
//   // per evaluation; throws InvalidInput naming the field for a bad genome:
//   const std::vector<lgp::Program> programs = vrm.decode(genome);
//   const lgp::Program effective =
//       lgp::remove_introns(programs[0], vrm.registers().calculation_registers());
//   std::vector<double> r = vrm.registers().make_registers();              // constants loaded
//   // every control step: write the io, calculation and sensor registers (remove_introns
//   // assumes every writable non-output register is loaded before each run), then
//   lgp::run(effective, r.data());  // then read the outputs (calculation registers)
//
// Non-finite values: the interpreter never traps or invokes undefined behaviour on NaN or
// inf (sin(inf) is NaN, comparisons with NaN are false, so both branch kinds skip). Callers
// treat a non-finite output register as "no command" for that actuator.
// Thread-safety: Vrm and Program are immutable values; run() writes only the register array
// it is given, so one Program may run in many threads on separate register arrays.

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "algorithms/lgp/register_file.hpp"
#include "proto/evo.pb.h"

namespace evo::algorithms::lgp {

/// The VRM's operations, numbered as in the genome (Paper III's encoding).
enum class Op : std::uint8_t {
  kAdd = 1,
  kSub = 2,
  kMul = 3,
  kDiv = 4,          // protected: kProtectedDivisionResult when the denominator is 0
  kSin = 5,          // sin(src1); src2 ignored
  kIfGreater = 6,    // if (src1 > src2)
  kIfLessEqual = 7,  // if (src1 <= src2)
};
/// The largest op code.
inline constexpr std::uint32_t kOpCount = 7;
/// Paper III: "returns 1e8 for a zero denominator".
inline constexpr double kProtectedDivisionResult = 1e8;
/// Bound on max_length for schemas from the network (memory and 32-bit jump targets).
inline constexpr std::uint32_t kMaxProgramLength = 1u << 20;

/// True for the two conditional ops.
constexpr bool is_branch(Op op) { return op == Op::kIfGreater || op == Op::kIfLessEqual; }

/// One decoded instruction: 12 bytes, register numbers are indices into the register array.
struct Instruction {
  Op op{Op::kAdd};
  std::uint16_t dst{0};
  std::uint16_t src1{0};
  std::uint16_t src2{0};
  /// Branches only: the index execution continues at when the condition is false (past the
  /// guarded instruction and any branches chained before it).
  std::uint32_t skip_to{0};
};

/// A decoded program: a flat instruction array with branch targets resolved. Built by
/// Vrm::decode (the full program) or remove_introns (its effective part).
struct Program {
  std::vector<Instruction> instructions;

  std::size_t size() const { return instructions.size(); }
};

/// Builds `instructions` into a Program, resolving the branch targets. @pre every register
/// number is valid for the register array the program will run on.
Program make_program(std::vector<Instruction> instructions);

/// The VRM of one problem: its register file, instruction set and genome bounds, built once
/// per job from the schema. decode() is the validation of genomes: a genome that decodes is
/// safe to run.
class Vrm {
 public:
  // A small value: copy freely.
  Vrm() = default;

  /// The VRM of `schema` (defaults applied: ops empty = 1..7, programs 0 = 1, max_length 0 =
  /// 256). @throws InvalidInput naming the field ("schema.lgp.ops[2]: 9 is not an op (1..7)").
  static Vrm from_schema(const proto::LgpSchema& schema);

  const RegisterFile& registers() const { return registers_; }
  /// The allowed ops, ascending, without repeats.
  const std::vector<Op>& ops() const { return ops_; }
  bool allows(std::uint32_t op) const;
  /// Programs per genome (Paper III's dual controllers B1/B2: 2).
  std::uint32_t programs() const { return programs_; }
  /// Longest valid program (instructions).
  std::uint32_t max_length() const { return max_length_; }

  /// Decodes and validates one program; `path` names it in errors ("genome.lgp.programs[0]").
  /// @throws InvalidInput ("genome.lgp.programs[0].code[13]: register 80 out of range
  /// (0..66)") if the code is empty, longer than max_length, not a multiple of 4, or has a
  /// register out of range, a non-writable dst or an op outside the op set.
  Program decode(const proto::LgpProgram& program, std::string_view path) const;
  /// Decodes every program of an LGP genome (paths "genome.lgp.programs[i]").
  /// @throws InvalidInput if `genome` is not LGP, has the wrong number of programs, or a
  /// program does not decode.
  std::vector<Program> decode(const proto::Genome& genome) const;

 private:
  RegisterFile registers_;
  std::vector<Op> ops_;
  std::uint32_t programs_{1};
  std::uint32_t max_length_{256};
};

/// Marks the structurally effective instructions of `program` for the registers `outputs`
/// (Brameier & Banzhaf's backward pass): an instruction is effective if the value it writes
/// can reach an output register at the end of the program; a branch is effective iff the
/// instruction it guards is (a chain of branches goes with the instruction after it).
/// @pre every output is a register of the program's register array.
std::vector<bool> effective_instructions(const Program& program,
                                         std::span<const std::uint32_t> outputs);

/// The effective part of `program` (introns removed): from the same registers, running it
/// leaves every register in `outputs` bit-for-bit as running the full program does. Other
/// calculation registers may end differently, so a caller that runs it step after step
/// must load every writable register that is not an output before each run (Papers II and
/// III load the joint angles into all calculation registers every step; both use all of
/// them as outputs).
Program remove_introns(const Program& program, std::span<const std::uint32_t> outputs);

/// The effective parts of `programs` (remove_introns for `outputs`) as a genome, one
/// LgpProgram each, in genome encoding (src1, src2, op, dst; a sine's ignored src2 as 0):
/// genomes whose programs have the same effective parts give equal ones, so it keys results
/// of problems whose registers are all loaded before each run (Problem::canonical). Not for
/// evolution: an empty effective part gives an empty program.
proto::Genome effective_genome(std::span<const Program> programs, std::span<const std::uint32_t> outputs);

/// Executes `program` once on `registers`; no allocation, no exceptions, no UB on NaN/inf.
/// @pre `registers` holds at least as many doubles as the register file the program was
/// decoded for.
void run(const Program& program, double* registers);

/// "r26 = r3 + r55" style text of one instruction ("if (r1 > r2)" for branches).
std::string to_string(const Instruction& instruction);

}  // namespace evo::algorithms::lgp
