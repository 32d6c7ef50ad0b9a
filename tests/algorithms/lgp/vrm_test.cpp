#include "algorithms/lgp/vrm.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "algorithms/lgp/operators.hpp"
#include "algorithms/lgp/paper_defaults.hpp"
#include "algorithms/lgp/register_file.hpp"
#include "algorithms/rng.hpp"
#include "tests/algorithms/lgp/lgp_test_support.hpp"

namespace evo::algorithms::lgp {
namespace {

using testing::Code;
using ::testing::ElementsAre;
using ::testing::HasSubstr;
using testing::message_of;
using testing::program_of;
using testing::small_schema;

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// Decodes `code` for the small register file and runs it once on `registers`.
std::vector<double> run_code(const std::vector<Code>& code, std::vector<double> registers) {
  const Vrm vrm = Vrm::from_schema(small_schema());
  EXPECT_EQ(registers.size(), vrm.registers().size());
  run(vrm.decode(program_of(code), "program"), registers.data());
  return registers;
}

// r0 = 3, r1 = 4, calculation r2..r4 = 10, 20, 30, constants 0.5 and 2, sensor r7 = -1.
std::vector<double> start_registers() { return {3, 4, 10, 20, 30, 0.5, 2, -1}; }

// The literal semantics, written independently of Instruction::skip_to: a false condition
// skips the next instruction, and a skipped branch takes the instruction it guards with it.
void reference_run(const Program& program, double* r) {
  const auto& code = program.instructions;
  std::size_t pc = 0;
  while (pc < code.size()) {
    const Instruction& in = code[pc];
    if (!is_branch(in.op)) {
      // run() on a one-instruction program computes the arithmetic the same way.
      run(Program{{in}}, r);
      ++pc;
      continue;
    }
    const bool holds = in.op == Op::kIfGreater ? r[in.src1] > r[in.src2] : r[in.src1] <= r[in.src2];
    ++pc;
    if (holds) continue;
    while (pc < code.size() && is_branch(code[pc].op)) ++pc;  // skipped branches
    ++pc;                                                     // and what they guard
  }
}

bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

// ---------------------------------------------------------------------------------------
// Register file.

TEST(RegisterFile, PaperThreeLayoutHas67Registers) {
  const RegisterFile file = RegisterFile::from_schema(paper3_schema());
  EXPECT_EQ(file.size(), 67u);
  EXPECT_EQ(file.io_begin(), 0u);
  EXPECT_EQ(file.calculation_begin(), 26u);
  EXPECT_EQ(file.constant_begin(), 52u);
  EXPECT_EQ(file.sensor_begin(), 55u);
  EXPECT_EQ(file.describe(), "io 0..25, calculation 26..51, constants 52..54, sensors 55..66");
  EXPECT_FALSE(file.writable(25));
  EXPECT_TRUE(file.writable(26));
  EXPECT_TRUE(file.writable(51));
  EXPECT_FALSE(file.writable(52));
  EXPECT_TRUE(file.is_constant(54));
  EXPECT_FALSE(file.is_constant(55));
  const std::vector<double> registers = file.make_registers();
  EXPECT_EQ(registers[52], 0.001);
  EXPECT_EQ(registers[53], 0.01);
  EXPECT_EQ(registers[54], 0.1);
  EXPECT_EQ(registers[0], 0.0);
  EXPECT_EQ(registers[66], 0.0);
  EXPECT_EQ(file.calculation_registers().front(), 26u);
  EXPECT_EQ(file.calculation_registers().size(), 26u);
}

TEST(RegisterFile, PaperTwoLayoutIsTwelvePlusTwelve) {
  const RegisterFile file = RegisterFile::from_schema(paper2_schema());
  EXPECT_EQ(file.size(), 24u);
  EXPECT_EQ(file.calculation_begin(), 12u);
  EXPECT_EQ(file.describe(), "io 0..11, calculation 12..23");
}

TEST(RegisterFile, RejectsMalformedLayoutsNamingTheField) {
  proto::LgpSchema schema = small_schema();
  schema.set_calculation_registers(0);
  EXPECT_EQ(message_of([&] { RegisterFile::from_schema(schema); }),
            "schema.lgp.calculation_registers: must be > 0 (programs write only calculation "
            "registers)");
  schema = small_schema();
  schema.set_constants(1, kNan);
  EXPECT_EQ(message_of([&] { RegisterFile::from_schema(schema); }),
            "schema.lgp.constants[1]: nan is not finite");
  schema = small_schema();
  schema.set_sensor_registers(5000);
  EXPECT_THAT(message_of([&] { RegisterFile::from_schema(schema); }),
              HasSubstr("schema.lgp: 5007 registers"));
}

// ---------------------------------------------------------------------------------------
// Vrm: schema and decoding.

TEST(Vrm, EmptyOpListMeansAllSevenOps) {
  const Vrm vrm = Vrm::from_schema(small_schema());
  EXPECT_EQ(vrm.ops().size(), 7u);
  EXPECT_EQ(vrm.programs(), 1u);
  EXPECT_EQ(vrm.max_length(), 64u);
  proto::LgpSchema schema = small_schema();
  schema.clear_max_length();
  EXPECT_EQ(Vrm::from_schema(schema).max_length(), 256u);
  EXPECT_THAT(Vrm::from_schema(paper2_schema()).ops(),
              ElementsAre(Op::kAdd, Op::kSub, Op::kMul, Op::kDiv, Op::kSin));
}

TEST(Vrm, RejectsAnUnknownOpInTheSchema) {
  proto::LgpSchema schema = small_schema();
  schema.add_ops(1);
  schema.add_ops(9);
  EXPECT_EQ(message_of([&] { Vrm::from_schema(schema); }),
            "schema.lgp.ops[1]: 9 is not an op (1..7)");
}

TEST(Vrm, DecoderNamesTheOutOfRangeRegister) {
  const Vrm vrm = Vrm::from_schema(paper3_schema());
  // Instruction 3's src2 is element 13.
  const proto::LgpProgram program =
      program_of({{0, 1, 1, 26}, {0, 1, 1, 26}, {0, 1, 1, 26}, {0, 80, 1, 26}});
  EXPECT_EQ(message_of([&] { vrm.decode(program, "genome.lgp.programs[0]"); }),
            "genome.lgp.programs[0].code[13]: register 80 out of range (0..66)");
  EXPECT_EQ(message_of([&] {
              vrm.decode(program_of({{67, 1, 1, 26}}), "p");
            }),
            "p.code[0]: register 67 out of range (0..66)");
}

TEST(Vrm, DecoderRejectsWritesToReadOnlyRegisters) {
  const Vrm vrm = Vrm::from_schema(paper3_schema());
  for (const std::uint32_t read_only : {0u, 25u, 52u, 54u, 55u, 66u, 67u}) {
    EXPECT_EQ(message_of([&] {
                vrm.decode(program_of({{0, 1, 1, read_only}}), "p");
              }),
              "p.code[3]: register " + std::to_string(read_only) +
                  " is not writable (calculation registers 26..51)");
  }
  EXPECT_NO_THROW(vrm.decode(program_of({{0, 1, 1, 26}, {0, 1, 1, 51}}), "p"));
}

TEST(Vrm, DecoderRejectsOpsOutsideTheOpSet) {
  const Vrm paper2 = Vrm::from_schema(paper2_schema());
  EXPECT_EQ(message_of([&] {
              paper2.decode(program_of({{0, 1, 6, 12}}), "p");
            }),
            "p.code[2]: op 6 is not in the schema's op set {1, 2, 3, 4, 5}");
  const Vrm all = Vrm::from_schema(small_schema());
  EXPECT_EQ(message_of([&] {
              all.decode(program_of({{0, 1, 0, 2}}), "p");
            }),
            "p.code[2]: op 0 is not in the schema's op set {1, 2, 3, 4, 5, 6, 7}");
  EXPECT_EQ(message_of([&] {
              all.decode(program_of({{0, 1, 8, 2}}), "p");
            }),
            "p.code[2]: op 8 is not in the schema's op set {1, 2, 3, 4, 5, 6, 7}");
}

TEST(Vrm, DecoderRejectsMalformedCode) {
  const Vrm vrm = Vrm::from_schema(small_schema());
  proto::LgpProgram ragged = program_of({{0, 1, 1, 2}});
  ragged.add_code(3);
  EXPECT_EQ(message_of([&] { vrm.decode(ragged, "p"); }),
            "p.code: has 5 values, not a multiple of 4 (src1, src2, op, dst)");
  EXPECT_EQ(message_of([&] { vrm.decode(proto::LgpProgram(), "p"); }),
            "p.code: is empty (a program needs instructions)");
  const proto::LgpProgram long_program = program_of(std::vector<Code>(65, Code{0, 1, 1, 2}));
  EXPECT_EQ(message_of([&] { vrm.decode(long_program, "p"); }),
            "p.code: has 65 instructions, above max_length 64");
}

TEST(Vrm, GenomeDecodingChecksKindAndProgramCount) {
  const Vrm dual = Vrm::from_schema(paper3_schema(2));
  const proto::LgpProgram good = program_of({{0, 1, 1, 26}});
  EXPECT_EQ(dual.decode(testing::genome_of({good, good})).size(), 2u);
  EXPECT_EQ(message_of([&] { dual.decode(testing::genome_of({good})); }),
            "genome.lgp.programs: has 1 programs, the schema 2");
  EXPECT_EQ(message_of([&] { dual.decode(proto::Genome()); }), "genome: expected an lgp genome");
  EXPECT_EQ(message_of([&] {
              dual.decode(testing::genome_of({good, program_of({{0, 1, 1, 0}})}));
            }),
            "genome.lgp.programs[1].code[3]: register 0 is not writable (calculation registers "
            "26..51)");
}

// ---------------------------------------------------------------------------------------
// Interpreter semantics.

TEST(VrmRun, ArithmeticOpsWriteTheirDestination) {
  // r2 = r0 + r1, r3 = r0 - r1, r4 = r0 * r7.
  const auto r = run_code({{0, 1, 1, 2}, {0, 1, 2, 3}, {0, 7, 3, 4}}, start_registers());
  EXPECT_THAT(r, ElementsAre(3, 4, 7, -1, -3, 0.5, 2, -1));
  // r2 = r1 / r6 = 2, r3 = r6 / r5 = 4.
  const auto q = run_code({{1, 6, 4, 2}, {6, 5, 4, 3}}, start_registers());
  EXPECT_EQ(q[2], 2.0);
  EXPECT_EQ(q[3], 4.0);
}

TEST(VrmRun, ProtectedDivisionByZeroGivesOneHundredMillion) {
  std::vector<double> registers = start_registers();
  registers[1] = 0.0;
  EXPECT_EQ(run_code({{0, 1, 4, 2}}, registers)[2], 1e8);
  registers[1] = -0.0;
  EXPECT_EQ(run_code({{0, 1, 4, 2}}, registers)[2], 1e8);
  registers[0] = 0.0;  // 0 / 0 too
  EXPECT_EQ(run_code({{0, 1, 4, 2}}, registers)[2], kProtectedDivisionResult);
}

TEST(VrmRun, SineUsesTheFirstSourceOnly) {
  std::vector<double> registers = start_registers();
  const auto a = run_code({{0, 1, 5, 2}}, registers);
  registers[1] = kNan;  // src2 must not matter
  const auto b = run_code({{0, 1, 5, 2}}, registers);
  EXPECT_EQ(a[2], std::sin(3.0));
  EXPECT_EQ(b[2], std::sin(3.0));
}

TEST(VrmRun, TrueConditionRunsTheNextInstruction) {
  // if (r1 > r0) r2 = r0 + r0; r3 = r1 + r1.
  const auto r = run_code({{1, 0, 6, 2}, {0, 0, 1, 2}, {1, 1, 1, 3}}, start_registers());
  EXPECT_EQ(r[2], 6.0);
  EXPECT_EQ(r[3], 8.0);
  // if (r0 <= r1) likewise.
  EXPECT_EQ(run_code({{0, 1, 7, 2}, {0, 0, 1, 2}}, start_registers())[2], 6.0);
  EXPECT_EQ(run_code({{0, 0, 7, 2}, {0, 0, 1, 2}}, start_registers())[2], 6.0);  // equal
}

TEST(VrmRun, FalseConditionSkipsExactlyTheNextInstruction) {
  // if (r0 > r1) r2 = r0 + r0; r3 = r1 + r1.  (3 > 4 is false)
  const auto r = run_code({{0, 1, 6, 2}, {0, 0, 1, 2}, {1, 1, 1, 3}}, start_registers());
  EXPECT_EQ(r[2], 10.0);  // skipped
  EXPECT_EQ(r[3], 8.0);   // runs
  // if (r1 <= r0) is false as well.
  const auto s = run_code({{1, 0, 7, 2}, {0, 0, 1, 2}, {1, 1, 1, 3}}, start_registers());
  EXPECT_EQ(s[2], 10.0);
  EXPECT_EQ(s[3], 8.0);
}

TEST(VrmRun, SkippedBranchTakesTheInstructionItGuardsWithIt) {
  // if (r0 > r1) [false]; if (r0 <= r1) [true, but skipped]; r2 = r0 + r0; r3 = r1 + r1.
  const std::vector<Code> chain = {{0, 1, 6, 2}, {0, 1, 7, 2}, {0, 0, 1, 2}, {1, 1, 1, 3}};
  const auto r = run_code(chain, start_registers());
  EXPECT_EQ(r[2], 10.0);  // the guarded instruction is skipped with the skipped branch
  EXPECT_EQ(r[3], 8.0);   // the one after the guarded instruction runs
}

TEST(VrmRun, ChainedConditionsMustAllHold) {
  // if (c1) if (c2) r2 = r0 + r0; r3 = r1 + r1.
  const auto chain = [](std::uint32_t first_op, std::uint32_t second_op) {
    return run_code({{1, 0, first_op, 2}, {1, 0, second_op, 2}, {0, 0, 1, 2}, {1, 1, 1, 3}},
                    start_registers());
  };
  // r1 > r0 holds (op 6), r1 <= r0 does not (op 7).
  EXPECT_EQ(chain(6, 6)[2], 6.0);
  EXPECT_EQ(chain(6, 7)[2], 10.0);
  EXPECT_EQ(chain(7, 6)[2], 10.0);
  EXPECT_EQ(chain(7, 7)[2], 10.0);
  for (const auto& ops : {std::pair{6u, 6u}, {6u, 7u}, {7u, 6u}, {7u, 7u}}) {
    EXPECT_EQ(chain(ops.first, ops.second)[3], 8.0);
  }
}

TEST(VrmRun, BranchesAtTheEndDoNothing) {
  const auto r = run_code({{0, 0, 1, 2}, {0, 1, 6, 2}, {1, 0, 6, 3}}, start_registers());
  EXPECT_EQ(r[2], 6.0);
  EXPECT_EQ(r[3], 20.0);
}

TEST(VrmRun, BranchTargetsSkipTheWholeChain) {
  const Vrm vrm = Vrm::from_schema(small_schema());
  const Program program = vrm.decode(
      program_of({{0, 1, 6, 2}, {0, 1, 7, 2}, {0, 0, 1, 2}, {1, 1, 1, 3}, {0, 1, 6, 2}}), "p");
  EXPECT_EQ(program.instructions[0].skip_to, 3u);
  EXPECT_EQ(program.instructions[1].skip_to, 3u);
  EXPECT_EQ(program.instructions[4].skip_to, 5u);
}

TEST(VrmRun, NonFiniteValuesPropagateWithoutTrapping) {
  std::vector<double> registers = start_registers();
  registers[0] = kInf;
  registers[1] = kNan;
  // r2 = sin r0 (NaN); r3 = r0 - r0 (NaN); r4 = r0 * r5 (inf); if (r1 > r5) r2 = r5 + r5;
  // if (r1 <= r5) r3 = r5 + r5: NaN comparisons are false, so both writes are skipped.
  const auto r = run_code({{0, 0, 5, 2},
                           {0, 0, 2, 3},
                           {0, 5, 3, 4},
                           {1, 5, 6, 2},
                           {5, 5, 1, 2},
                           {1, 5, 7, 3},
                           {5, 5, 1, 3}},
                          registers);
  EXPECT_TRUE(std::isnan(r[2]));
  EXPECT_TRUE(std::isnan(r[3]));
  EXPECT_EQ(r[4], kInf);
  // A NaN denominator is not zero: NaN, not 1e8.
  EXPECT_TRUE(std::isnan(run_code({{0, 1, 4, 2}}, registers)[2]));
}

TEST(VrmRun, InterpreterMatchesTheLiteralSemanticsOnRandomPrograms) {
  const Vrm vrm = Vrm::from_schema(small_schema());
  InitialLength length{12.0, 8.0, 1, 64};
  Rng rng(11);
  for (int trial = 0; trial < 3000; ++trial) {
    const Program program = vrm.decode(random_program(vrm, length, rng), "p");
    std::vector<double> a = vrm.registers().make_registers();
    for (double& value : a) value = rng.uniform(-2.0, 2.0);
    std::vector<double> b = a;
    run(program, a.data());
    reference_run(program, b.data());
    for (std::size_t k = 0; k < a.size(); ++k) {
      ASSERT_TRUE(same_bits(a[k], b[k])) << "trial " << trial << " register " << k;
    }
  }
}

// ---------------------------------------------------------------------------------------
// Intron removal.

// Outputs {r2} of the small register file:
//   0: r4 = r0 + r1        effective (r4 feeds 5)
//   1: r3 = r0 * r6        intron (r3 is overwritten by 2 before it is read)
//   2: r3 = r5 - r1        effective
//   3: r2 = r3 + r0        effective
//   4: if (r0 > r7)        effective (guards 5)
//   5: r2 = sin r4 (src2 r3 unread)   effective; guarded, so r2 from 3 stays live
//   6: r3 = r2 / r2        intron (r3 is not an output)
//   7: if (r1 <= r0)       intron (the chain guards an intron)
//   8: if (r0 > r1)        intron
//   9: r4 = r2 + r2        intron
//  10: if (r0 > r0)        intron (guards nothing)
const std::vector<Code> kHandWritten = {{0, 1, 1, 4}, {0, 6, 3, 3}, {5, 1, 2, 3}, {3, 0, 1, 2},
                                        {0, 7, 6, 2}, {4, 3, 5, 2}, {2, 2, 4, 3}, {1, 0, 7, 2},
                                        {0, 1, 6, 2}, {2, 2, 1, 4}, {0, 0, 6, 2}};

std::vector<std::string> texts(const Program& program) {
  std::vector<std::string> out;
  for (const Instruction& in : program.instructions) out.push_back(to_string(in));
  return out;
}

TEST(IntronRemoval, HandWrittenProgramKeepsExactlyTheEffectiveInstructions) {
  const Vrm vrm = Vrm::from_schema(small_schema());
  const Program full = vrm.decode(program_of(kHandWritten), "p");
  const std::vector<std::uint32_t> outputs = {2};
  EXPECT_THAT(effective_instructions(full, outputs),
              ElementsAre(true, false, true, true, true, true, false, false, false, false, false));
  const Program effective = remove_introns(full, outputs);
  EXPECT_THAT(texts(effective), ElementsAre("r4 = r0 + r1", "r3 = r5 - r1", "r2 = r3 + r0",
                                            "if (r0 > r7)", "r2 = sin r4"));
  EXPECT_EQ(effective.instructions[3].skip_to, 5u);
}

TEST(IntronRemoval, ChainOfBranchesGoesWithTheInstructionItGuards) {
  const Vrm vrm = Vrm::from_schema(small_schema());
  const Program full = vrm.decode(program_of(kHandWritten), "p");
  // With r4 as the output, 9 is effective and so is its chain 7-8; 9 is guarded, so r4 from
  // 0 stays live through it.
  const std::vector<std::uint32_t> outputs = {4};
  EXPECT_THAT(effective_instructions(full, outputs),
              ElementsAre(true, false, true, true, true, true, false, true, true, true, false));
  const Program effective = remove_introns(full, outputs);
  EXPECT_EQ(effective.size(), 8u);
  EXPECT_EQ(effective.instructions[5].skip_to, 8u);  // if (r1 <= r0): past r4 = r2 + r2
  EXPECT_EQ(effective.instructions[6].skip_to, 8u);
}

TEST(IntronRemoval, ProgramWithoutEffectiveInstructionsBecomesEmpty) {
  const Vrm vrm = Vrm::from_schema(small_schema());
  const Program full = vrm.decode(program_of({{0, 1, 1, 3}, {0, 1, 6, 4}}), "p");
  const std::vector<std::uint32_t> outputs = {2};
  EXPECT_EQ(remove_introns(full, outputs).size(), 0u);
  std::vector<double> registers = start_registers();
  run(remove_introns(full, outputs), registers.data());
  EXPECT_EQ(registers, start_registers());
}

// Thousands of random programs and inputs: the effective program leaves every output
// register bit-for-bit as the full program does.
void expect_outputs_unchanged(const proto::LgpSchema& schema, const InitialLength& length,
                              std::uint64_t seed) {
  const Vrm vrm = Vrm::from_schema(schema);
  const RegisterFile& file = vrm.registers();
  Rng rng(seed);
  std::size_t full_total = 0;
  std::size_t effective_total = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const Program full = vrm.decode(random_program(vrm, length, rng), "p");
    // Outputs: every calculation register, or a random non-empty subset of them.
    std::vector<std::uint32_t> outputs;
    for (const std::uint32_t r : file.calculation_registers()) {
      if (trial % 2 == 0 || rng.bernoulli(0.3)) outputs.push_back(r);
    }
    if (outputs.empty()) outputs.push_back(file.calculation_begin());
    const Program effective = remove_introns(full, outputs);
    full_total += full.size();
    effective_total += effective.size();
    for (int input = 0; input < 4; ++input) {
      std::vector<double> a = file.make_registers();
      for (std::uint32_t r = 0; r < file.size(); ++r) {
        if (file.is_constant(r)) continue;
        const double u = rng.uniform01();
        // Mostly ordinary values; some exact zeros (protected division), equal pairs and
        // non-finite values.
        a[r] = u < 0.05   ? 0.0
               : u < 0.08 ? 1.0
               : u < 0.09 ? kInf
               : u < 0.10 ? kNan
                          : rng.uniform(-3.0, 3.0);
      }
      std::vector<double> b = a;
      // Several control steps in a row, as a problem runs them: the outputs carry over, the
      // other writable registers are loaded afresh (the same in both) before every run.
      for (int step = 0; step < 3; ++step) {
        if (step > 0) {
          for (const std::uint32_t r : file.calculation_registers()) {
            if (std::find(outputs.begin(), outputs.end(), r) != outputs.end()) continue;
            a[r] = b[r] = rng.uniform(-3.0, 3.0);
          }
        }
        run(full, a.data());
        run(effective, b.data());
      }
      for (const std::uint32_t r : outputs) {
        ASSERT_TRUE(same_bits(a[r], b[r])) << "trial " << trial << " input " << input
                                           << " register " << r << ": " << a[r] << " vs " << b[r];
      }
    }
  }
  // Not a timing: the removal actually removes something on random programs.
  EXPECT_LT(effective_total, full_total);
}

TEST(IntronRemoval, NeverChangesTheOutputsOfRandomSmallPrograms) {
  expect_outputs_unchanged(small_schema(), InitialLength{16.0, 8.0, 1, 64}, 1);
}

TEST(IntronRemoval, NeverChangesTheOutputsOfRandomPaperThreePrograms) {
  expect_outputs_unchanged(paper3_schema(), InitialLength{128.0, 32.0, 32, 512}, 2);
}

TEST(IntronRemoval, NeverChangesTheOutputsOfRandomPaperTwoPrograms) {
  expect_outputs_unchanged(paper2_schema(), InitialLength{20.0, 5.0, 1, 256}, 3);
}

TEST(EffectiveGenome, IsTheEffectiveInstructionsSoIntronVariantsGiveTheSameOne) {
  const Vrm vrm = Vrm::from_schema(small_schema());
  const std::vector<std::uint32_t> outputs = {2};
  const auto genome_of = [&](const std::vector<Code>& code) {
    return effective_genome(std::vector<Program>{vrm.decode(program_of(code), "p")}, outputs);
  };
  const proto::Genome hand = genome_of(kHandWritten);
  // The effective instructions of the hand-written program, in genome encoding, the sine's
  // src2 as 0.
  EXPECT_THAT(hand.lgp().programs(0).code(),
              ElementsAre(0, 1, 1, 4, 5, 1, 2, 3, 3, 0, 1, 2, 0, 7, 6, 2, 4, 0, 5, 2));
  // An intron changed (instruction 1 writes r3 before r3 is rewritten; 6..10 reach no
  // output) and the sine's ignored src2 changed: the same effective genome.
  std::vector<Code> variant = kHandWritten;
  variant[1] = {1, 1, 2, 3};
  variant[8] = {2, 0, 7, 4};
  variant[5] = {4, 1, 5, 2};
  EXPECT_EQ(genome_of(variant).SerializeAsString(), hand.SerializeAsString());
  // An effective instruction changed: another.
  variant[2] = {5, 0, 2, 3};
  EXPECT_NE(genome_of(variant).SerializeAsString(), hand.SerializeAsString());
}

}  // namespace
}  // namespace evo::algorithms::lgp
