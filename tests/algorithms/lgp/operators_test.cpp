#include "algorithms/lgp/operators.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <map>
#include <set>
#include <utility>
#include <vector>

#include "algorithms/lgp/paper_defaults.hpp"
#include "algorithms/rng.hpp"
#include "tests/algorithms/lgp/lgp_test_support.hpp"

namespace evo::algorithms::lgp {
namespace {

using testing::Code;
using testing::length_of;
using testing::message_of;
using testing::program_of;
using testing::small_schema;

using Instr = std::array<std::uint32_t, 4>;

Instr instruction(const proto::LgpProgram& program, std::uint32_t i) {
  const int k = static_cast<int>(4 * i);
  return {program.code(k), program.code(k + 1), program.code(k + 2), program.code(k + 3)};
}

std::vector<Instr> instructions(const proto::LgpProgram& program) {
  std::vector<Instr> out;
  for (std::uint32_t i = 0; i < length_of(program); ++i) out.push_back(instruction(program, i));
  return out;
}

// A Paper III program of `n` instructions, each unique within `tag` (src1, src2 encode the
// position; dst 26 + tag), so that crossover children show where each instruction came from.
proto::LgpProgram tagged(std::uint32_t n, std::uint32_t tag) {
  std::vector<Code> code;
  for (std::uint32_t i = 0; i < n; ++i) code.push_back({i % 67, i / 67, 1, 26 + tag});
  return program_of(code);
}

// True if `child` is head[0, a1) + middle[b1, b2) + head[a2, end) with a non-empty middle
// (the instructions of head and middle are unique and tell the parents apart by dst).
bool is_splice(const proto::LgpProgram& child, const proto::LgpProgram& head,
               const proto::LgpProgram& middle) {
  const std::vector<Instr> c = instructions(child);
  const std::vector<Instr> h = instructions(head);
  const std::vector<Instr> m = instructions(middle);
  std::size_t at = 0;
  std::size_t a1 = 0;
  while (at < c.size() && a1 < h.size() && c[at] == h[a1]) ++at, ++a1;
  if (at == c.size()) return false;
  const auto b1 = static_cast<std::size_t>(std::find(m.begin(), m.end(), c.at(at)) - m.begin());
  std::size_t b2 = b1;
  while (at < c.size() && b2 < m.size() && c[at] == m[b2]) ++at, ++b2;
  if (b2 == b1) return false;
  const std::size_t suffix = c.size() - at;
  if (suffix > h.size()) return false;
  const std::size_t a2 = h.size() - suffix;
  if (a2 < a1) return false;
  return std::equal(c.begin() + static_cast<std::ptrdiff_t>(at), c.end(),
                    h.begin() + static_cast<std::ptrdiff_t>(a2));
}

// ---------------------------------------------------------------------------------------
// Initial length and random programs.

TEST(LgpInitialLength, DefaultsAreMeanTwentySdAQuarterOfItAndTheMaxLength) {
  proto::LgpSchema schema;
  const InitialLength length = InitialLength::from_schema(schema, 256);
  EXPECT_EQ(length.mean, 20.0);
  EXPECT_EQ(length.sd, 5.0);
  EXPECT_EQ(length.min, 1u);
  EXPECT_EQ(length.max, 256u);
  const InitialLength paper3 = InitialLength::from_schema(paper3_schema(), kPaper3MaxLength);
  EXPECT_EQ(paper3.mean, 128.0);
  EXPECT_EQ(paper3.sd, 32.0);
  EXPECT_EQ(paper3.min, 32u);
  EXPECT_EQ(paper3.max, 512u);
}

TEST(LgpInitialLength, RejectsBoundsThatDoNotFit) {
  proto::LgpSchema schema;
  schema.set_initial_length_min(40);
  schema.set_initial_length_max(32);
  EXPECT_EQ(message_of([&] { InitialLength::from_schema(schema, 256); }),
            "schema.lgp.initial_length_min: 40 is above initial_length_max 32");
  schema.set_initial_length_max(300);
  EXPECT_EQ(message_of([&] { InitialLength::from_schema(schema, 256); }),
            "schema.lgp.initial_length_max: 300 is above max_length 256");
  schema = proto::LgpSchema();
  schema.set_initial_length_mean(-1.0);
  EXPECT_EQ(message_of([&] { InitialLength::from_schema(schema, 256); }),
            "schema.lgp.initial_length_mean: -1 is outside (0, 256] (leave it unset for 20)");
}

TEST(LgpRandomProgram, PaperThreeLengthsAreGaussianAroundTheMeanWithinTheBounds) {
  const Vrm vrm = Vrm::from_schema(paper3_schema());
  const InitialLength length = InitialLength::from_schema(paper3_schema(), vrm.max_length());
  Rng rng(1);
  double sum = 0.0;
  constexpr int kPrograms = 2000;
  std::set<std::uint32_t> dsts;
  std::set<std::uint32_t> sources;
  std::set<std::uint32_t> ops;
  for (int i = 0; i < kPrograms; ++i) {
    const proto::LgpProgram program = random_program(vrm, length, rng);
    const std::uint32_t n = length_of(program);
    ASSERT_GE(n, 32u);
    ASSERT_LE(n, 512u);
    sum += n;
    EXPECT_NO_THROW(vrm.decode(program, "p"));
    for (const Instr& in : instructions(program)) {
      sources.insert(in[0]);
      sources.insert(in[1]);
      ops.insert(in[2]);
      dsts.insert(in[3]);
    }
  }
  EXPECT_NEAR(sum / kPrograms, 128.0, 3.0);
  // Sources range over all 67 registers, dst over the 26 calculation registers, ops 1..7.
  EXPECT_EQ(sources.size(), 67u);
  EXPECT_EQ(dsts.size(), 26u);
  EXPECT_EQ(*dsts.begin(), 26u);
  EXPECT_EQ(*dsts.rbegin(), 51u);
  EXPECT_EQ(ops, (std::set<std::uint32_t>{1, 2, 3, 4, 5, 6, 7}));
}

TEST(LgpRandomProgram, PaperTwoProgramsUseNoBranches) {
  const Vrm vrm = Vrm::from_schema(paper2_schema());
  const InitialLength length = InitialLength::from_schema(paper2_schema(), vrm.max_length());
  Rng rng(2);
  std::set<std::uint32_t> ops;
  for (int i = 0; i < 200; ++i) {
    for (const Instr& in : instructions(random_program(vrm, length, rng))) ops.insert(in[2]);
  }
  EXPECT_EQ(ops, (std::set<std::uint32_t>{1, 2, 3, 4, 5}));
}

// ---------------------------------------------------------------------------------------
// Crossover.

TEST(LgpCrossover, HomologousCrossoverSwapsOneSegmentAtTheSamePositions) {
  Rng rng(3);
  for (int trial = 0; trial < 2000; ++trial) {
    const auto la = static_cast<std::uint32_t>(rng.uniform_int(1, 40));
    const auto lb = static_cast<std::uint32_t>(rng.uniform_int(1, 40));
    const proto::LgpProgram a = tagged(la, 0);
    const proto::LgpProgram b = tagged(lb, 1);
    const auto [c, d] = homologous_crossover(a, b, rng);
    ASSERT_EQ(length_of(c), la);
    ASSERT_EQ(length_of(d), lb);
    // Position i of the first child holds b's instruction i exactly where the second child
    // holds a's, in one contiguous non-empty block.
    std::vector<std::uint32_t> swapped;
    for (std::uint32_t i = 0; i < la; ++i) {
      if (instruction(c, i) == instruction(a, i)) continue;
      ASSERT_LT(i, lb);
      ASSERT_EQ(instruction(c, i), instruction(b, i));
      ASSERT_EQ(instruction(d, i), instruction(a, i));
      swapped.push_back(i);
    }
    ASSERT_FALSE(swapped.empty());
    EXPECT_EQ(swapped.back() - swapped.front() + 1, swapped.size());
    for (std::uint32_t i = 0; i < lb; ++i) {
      const bool in_block = !swapped.empty() && i >= swapped.front() && i <= swapped.back();
      if (!in_block) {
        ASSERT_EQ(instruction(d, i), instruction(b, i));
      }
    }
  }
}

TEST(LgpCrossover, TwoPointCrossoverSplicesSegmentsOfDifferentLengths) {
  Rng rng(4);
  int changed = 0;
  constexpr int kTrials = 2000;
  for (int trial = 0; trial < kTrials; ++trial) {
    const auto la = static_cast<std::uint32_t>(rng.uniform_int(1, 60));
    const auto lb = static_cast<std::uint32_t>(rng.uniform_int(1, 60));
    const proto::LgpProgram a = tagged(la, 0);
    const proto::LgpProgram b = tagged(lb, 1);
    const auto [c, d] = two_point_crossover(a, b, 1024, rng);
    ASSERT_TRUE(is_splice(c, a, b)) << "trial " << trial;
    ASSERT_TRUE(is_splice(d, b, a)) << "trial " << trial;
    // Segments are exchanged, so instructions are conserved.
    ASSERT_EQ(length_of(c) + length_of(d), la + lb);
    if (length_of(c) != la) ++changed;
  }
  // Independent points: lengths change in most crossovers (equal segments are the exception).
  EXPECT_GT(changed, kTrials * 3 / 4);
}

TEST(LgpCrossover, TwoPointCrossoverNeverExceedsMaxLengthNorEmptiesAChild) {
  Rng rng(5);
  constexpr std::uint32_t kMax = 16;
  std::set<std::uint32_t> lengths;
  for (int trial = 0; trial < 5000; ++trial) {
    // Long and short parents at the bounds, where most free draws would overflow.
    const auto la = static_cast<std::uint32_t>(trial % 3 == 0 ? kMax : rng.uniform_int(1, kMax));
    const auto lb = static_cast<std::uint32_t>(trial % 3 == 1 ? 1 : rng.uniform_int(1, kMax));
    const auto [c, d] = two_point_crossover(tagged(la, 0), tagged(lb, 1), kMax, rng);
    ASSERT_GE(length_of(c), 1u);
    ASSERT_GE(length_of(d), 1u);
    ASSERT_LE(length_of(c), kMax);
    ASSERT_LE(length_of(d), kMax);
    lengths.insert(length_of(c));
  }
  EXPECT_EQ(lengths.size(), kMax);  // every length 1..16 is reachable
  // Single-instruction parents exchange their one instruction.
  const auto [c, d] = two_point_crossover(tagged(1, 0), tagged(1, 1), kMax, rng);
  EXPECT_EQ(instructions(c), instructions(tagged(1, 1)));
  EXPECT_EQ(instructions(d), instructions(tagged(1, 0)));
}

TEST(LgpCrossover, GenomeCrossoverPairsProgramsOfTheSameIndex) {
  const Vrm vrm = Vrm::from_schema(paper3_schema(kPaper3DualPrograms));
  Rng rng(6);
  for (int trial = 0; trial < 500; ++trial) {
    proto::LgpGenome a;
    proto::LgpGenome b;
    // dst tags program index and parent: 26 + 2 * program + parent.
    *a.add_programs() = tagged(30, 0);
    *a.add_programs() = tagged(20, 2);
    *b.add_programs() = tagged(25, 1);
    *b.add_programs() = tagged(35, 3);
    const auto [c, d] = crossover_genomes(vrm, a, b, trial % 2 == 0 ? 1.0 : 0.0, rng);
    ASSERT_EQ(c.programs_size(), 2);
    ASSERT_EQ(d.programs_size(), 2);
    for (const proto::LgpGenome* child : {&c, &d}) {
      for (int p = 0; p < 2; ++p) {
        for (const Instr& in : instructions(child->programs(p))) {
          ASSERT_TRUE(in[3] == 26u + 2 * p || in[3] == 27u + 2 * p)
              << "program " << p << " holds an instruction of program " << (in[3] - 26) / 2;
        }
      }
    }
    EXPECT_EQ(length_of(c.programs(0)) + length_of(d.programs(0)), 55u);
    EXPECT_EQ(length_of(c.programs(1)) + length_of(d.programs(1)), 55u);
    if (trial % 2 == 0) {  // homologous: lengths kept
      EXPECT_EQ(length_of(c.programs(0)), 30u);
      EXPECT_EQ(length_of(d.programs(1)), 35u);
    }
  }
}

// ---------------------------------------------------------------------------------------
// Mutation.

// The instructions and fields that differ between two programs of equal length.
std::pair<int, int> differences(const proto::LgpProgram& a, const proto::LgpProgram& b) {
  int instructions_changed = 0;
  int fields_changed = 0;
  for (std::uint32_t i = 0; i < length_of(a); ++i) {
    const Instr x = instruction(a, i);
    const Instr y = instruction(b, i);
    int fields = 0;
    for (int f = 0; f < 4; ++f) fields += x[f] != y[f] ? 1 : 0;
    fields_changed += fields;
    instructions_changed += fields > 0 ? 1 : 0;
  }
  return {instructions_changed, fields_changed};
}

TEST(LgpMutation, RateZeroChangesExactlyOneFieldOfOneInstruction) {
  const Vrm vrm = Vrm::from_schema(paper3_schema(2));
  const InitialLength length = InitialLength::from_schema(paper3_schema(), vrm.max_length());
  Rng rng(7);
  std::map<int, int> field_counts;  // which field changed
  for (int trial = 0; trial < 3000; ++trial) {
    const proto::LgpGenome parent = random_genome(vrm, length, rng);
    proto::LgpGenome child = parent;
    ASSERT_EQ(mutate_genome(vrm, child, 0.0, rng), 1u);
    int instructions_changed = 0;
    for (int p = 0; p < 2; ++p) {
      ASSERT_EQ(length_of(child.programs(p)), length_of(parent.programs(p)));
      const auto [changed, fields] = differences(parent.programs(p), child.programs(p));
      instructions_changed += changed;
      if (changed > 0) {
        ASSERT_EQ(fields, 1);
        for (std::uint32_t i = 0; i < length_of(parent.programs(p)); ++i) {
          const Instr x = instruction(parent.programs(p), i);
          const Instr y = instruction(child.programs(p), i);
          for (int f = 0; f < 4; ++f) {
            if (x[f] != y[f]) ++field_counts[f];
          }
        }
      }
    }
    ASSERT_EQ(instructions_changed, 1);
    proto::Genome genome;
    *genome.mutable_lgp() = child;
    ASSERT_NO_THROW(vrm.decode(genome));
  }
  // Every field can change: sources, operator, destination.
  EXPECT_EQ(field_counts.size(), 4u);
}

TEST(LgpMutation, PositiveRateChangesThatShareOfInstructionsAndAtLeastOne) {
  const Vrm vrm = Vrm::from_schema(paper3_schema());
  Rng rng(8);
  const proto::LgpProgram fixed = random_program(vrm, InitialLength{100.0, 0.0, 100, 100}, rng);
  double total = 0.0;
  constexpr int kTrials = 500;
  for (int trial = 0; trial < kTrials; ++trial) {
    proto::LgpGenome genome;
    *genome.add_programs() = fixed;
    const std::uint32_t reported = mutate_genome(vrm, genome, 0.2, rng);
    const auto [changed, fields] = differences(fixed, genome.programs(0));
    ASSERT_EQ(static_cast<std::uint32_t>(changed), reported);
    total += changed;
  }
  EXPECT_NEAR(total / kTrials, 20.0, 1.0);
  // A tiny rate still changes one instruction.
  proto::LgpGenome genome;
  *genome.add_programs() = fixed;
  EXPECT_EQ(mutate_genome(vrm, genome, 1e-9, rng), 1u);
  EXPECT_EQ(differences(fixed, genome.programs(0)).first, 1);
}

TEST(LgpMutation, ConstantMutationPicksAnotherConstant) {
  const Vrm vrm = Vrm::from_schema(paper3_schema());
  Rng rng(9);
  std::set<std::uint32_t> seen;
  for (int trial = 0; trial < 300; ++trial) {
    // r26 = r52 + r0: only src1 refers to a constant.
    proto::LgpProgram program = program_of({{52, 0, 1, 26}});
    ASSERT_TRUE(mutate_instruction(vrm, program, 0, MutationKind::kConstant, rng));
    const Instr in = instruction(program, 0);
    EXPECT_TRUE(in[0] == 53u || in[0] == 54u) << in[0];
    EXPECT_EQ(in[1], 0u);
    EXPECT_EQ(in[2], 1u);
    EXPECT_EQ(in[3], 26u);
    seen.insert(in[0]);
  }
  EXPECT_EQ(seen, (std::set<std::uint32_t>{53, 54}));
  // No constant source, or a single constant: nothing to change.
  proto::LgpProgram program = program_of({{0, 1, 1, 26}});
  EXPECT_FALSE(mutate_instruction(vrm, program, 0, MutationKind::kConstant, rng));
  proto::LgpSchema one_constant = small_schema();
  one_constant.mutable_constants()->RemoveLast();
  const Vrm single = Vrm::from_schema(one_constant);
  program = program_of({{5, 5, 1, 2}});
  EXPECT_FALSE(mutate_instruction(single, program, 0, MutationKind::kConstant, rng));
}

TEST(LgpMutation, RegisterMutationKeepsTheDestinationWritable) {
  const Vrm vrm = Vrm::from_schema(paper3_schema());
  Rng rng(10);
  std::set<std::uint32_t> dsts;
  for (int trial = 0; trial < 2000; ++trial) {
    proto::LgpProgram program = program_of({{0, 1, 1, 26}});
    ASSERT_TRUE(mutate_instruction(vrm, program, 0, MutationKind::kRegister, rng));
    const Instr in = instruction(program, 0);
    ASSERT_EQ(in[2], 1u);  // the operator is not a register
    ASSERT_TRUE(vrm.registers().writable(in[3]));
    ASSERT_LT(in[0], 67u);
    ASSERT_LT(in[1], 67u);
    dsts.insert(in[3]);
  }
  EXPECT_EQ(dsts.size(), 26u);  // 26 itself (unchanged dst) and the 25 others
}

TEST(LgpMutation, OperatorMutationStaysInTheOpSet) {
  const Vrm vrm = Vrm::from_schema(paper2_schema());
  Rng rng(11);
  std::set<std::uint32_t> ops;
  for (int trial = 0; trial < 500; ++trial) {
    proto::LgpProgram program = program_of({{0, 1, 3, 12}});
    ASSERT_TRUE(mutate_instruction(vrm, program, 0, MutationKind::kOperator, rng));
    ops.insert(instruction(program, 0)[2]);
  }
  EXPECT_EQ(ops, (std::set<std::uint32_t>{1, 2, 4, 5}));  // any but the current 3
}

TEST(LgpMutation, OneInstructionMutationChoosesProgramsByLength) {
  const Vrm vrm = Vrm::from_schema(paper3_schema(2));
  Rng rng(12);
  proto::LgpGenome parent;
  *parent.add_programs() = random_program(vrm, InitialLength{10.0, 0.0, 10, 10}, rng);
  *parent.add_programs() = random_program(vrm, InitialLength{90.0, 0.0, 90, 90}, rng);
  int first = 0;
  constexpr int kTrials = 4000;
  for (int trial = 0; trial < kTrials; ++trial) {
    proto::LgpGenome child = parent;
    mutate_genome(vrm, child, 0.0, rng);
    if (differences(parent.programs(0), child.programs(0)).first > 0) ++first;
  }
  EXPECT_NEAR(static_cast<double>(first) / kTrials, 0.1, 0.02);
}

// ---------------------------------------------------------------------------------------
// Determinism.

TEST(LgpOperators, SameSeedGivesTheSameGenomesChildrenAndMutants) {
  const Vrm vrm = Vrm::from_schema(paper3_schema(2));
  const InitialLength length = InitialLength::from_schema(paper3_schema(), vrm.max_length());
  const auto sequence = [&](std::uint64_t seed) {
    Rng rng(seed);
    std::vector<std::string> out;
    const proto::LgpGenome a = random_genome(vrm, length, rng);
    const proto::LgpGenome b = random_genome(vrm, length, rng);
    auto [c, d] = crossover_genomes(vrm, a, b, 0.5, rng);
    mutate_genome(vrm, c, 0.0, rng);
    mutate_genome(vrm, d, 0.1, rng);
    for (const proto::LgpGenome* genome : std::vector<const proto::LgpGenome*>{&a, &b, &c, &d}) {
      out.push_back(genome->SerializeAsString());
    }
    return out;
  };
  EXPECT_EQ(sequence(42), sequence(42));
  EXPECT_NE(sequence(42), sequence(43));
}

}  // namespace
}  // namespace evo::algorithms::lgp
