#include "algorithms/lgp/operators.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>

#include "algorithms/contracts.hpp"
#include "algorithms/detail/checks.hpp"

namespace evo::algorithms::lgp {
namespace {

// Paper II's initial mean length (Gaussian, expectation 20); the schema default.
constexpr double kDefaultInitialMean = 20.0;
// The papers give no spread; a quarter of the mean keeps lengths positive (4 sigma).
constexpr double kDefaultSdFraction = 0.25;

std::uint32_t length_of(const proto::LgpProgram& program) {
  return static_cast<std::uint32_t>(program.code_size() / 4);
}

// Two distinct sorted cut points uniform in [0, n]. @pre n >= 1.
std::pair<std::uint32_t, std::uint32_t> cut_points(std::uint32_t n, Rng& rng) {
  auto a = static_cast<std::uint32_t>(rng.below(n + 1));
  auto b = static_cast<std::uint32_t>(rng.below(n));
  if (b >= a) ++b;
  if (a > b) std::swap(a, b);
  return {a, b};
}

// Instructions [0, cut_a) of `head`, [m_begin, m_end) of `middle`, [cut_b, end) of `head`.
proto::LgpProgram splice(const proto::LgpProgram& head, std::uint32_t cut_a, std::uint32_t cut_b,
                         const proto::LgpProgram& middle, std::uint32_t m_begin,
                         std::uint32_t m_end) {
  proto::LgpProgram out;
  auto& code = *out.mutable_code();
  const auto& h = head.code();
  const auto& m = middle.code();
  code.Reserve(static_cast<int>(4 * (cut_a + (m_end - m_begin) + (length_of(head) - cut_b))));
  code.Add(h.begin(), h.begin() + 4 * cut_a);
  code.Add(m.begin() + 4 * m_begin, m.begin() + 4 * m_end);
  code.Add(h.begin() + 4 * cut_b, h.end());
  return out;
}

// Uniform in [begin, begin + count) other than `current` (any of them if current is outside).
// @pre count >= 2 or current outside the range.
std::uint32_t other_than(std::uint32_t current, std::uint32_t begin, std::uint32_t count,
                         Rng& rng) {
  if (current < begin || current >= begin + count) {
    return begin + static_cast<std::uint32_t>(rng.below(count));
  }
  auto pick = static_cast<std::uint32_t>(rng.below(count - 1));
  if (begin + pick >= current) ++pick;
  return begin + pick;
}

}  // namespace

InitialLength InitialLength::from_schema(const proto::LgpSchema& schema, std::uint32_t max_length) {
  InitialLength length;
  const auto limit = static_cast<double>(max_length);
  length.mean = detail::set_or(schema.has_initial_length_mean(), schema.initial_length_mean(), kDefaultInitialMean,
                               {0.0, limit, true}, "schema.lgp.initial_length_mean", "20");
  length.sd = detail::set_or(schema.has_initial_length_sd(), schema.initial_length_sd(),
                             kDefaultSdFraction * length.mean, {0.0, limit}, "schema.lgp.initial_length_sd",
                             "a quarter of the mean");
  length.min = detail::set_or(schema.has_initial_length_min(), schema.initial_length_min(), 1u, {1.0, limit},
                              "schema.lgp.initial_length_min", "1");
  length.max = schema.has_initial_length_max() ? schema.initial_length_max() : max_length;
  if (length.max == 0) {
    throw InvalidInput("schema.lgp.initial_length_max: 0 is below 1 (leave it unset for max_length)");
  }
  if (length.max > max_length) {
    throw InvalidInput("schema.lgp.initial_length_max: " + std::to_string(length.max) +
                       " is above max_length " + std::to_string(max_length));
  }
  if (length.min > length.max) {
    throw InvalidInput("schema.lgp.initial_length_min: " + std::to_string(length.min) +
                       " is above initial_length_max " + std::to_string(length.max));
  }
  return length;
}

void random_instruction(const Vrm& vrm, Rng& rng, proto::LgpProgram& program) {
  const RegisterFile& file = vrm.registers();
  const auto size = file.size();
  const auto src1 = static_cast<std::uint32_t>(rng.below(size));
  const auto src2 = static_cast<std::uint32_t>(rng.below(size));
  const Op op = vrm.ops()[rng.below(vrm.ops().size())];
  const auto dst =
      file.calculation_begin() + static_cast<std::uint32_t>(rng.below(file.calculation_count()));
  program.add_code(src1);
  program.add_code(src2);
  program.add_code(static_cast<std::uint32_t>(op));
  program.add_code(dst);
}

proto::LgpProgram random_program(const Vrm& vrm, const InitialLength& length, Rng& rng) {
  const double drawn = std::round(rng.normal(length.mean, length.sd));
  const auto clamped = static_cast<std::uint32_t>(
      std::clamp(drawn, static_cast<double>(length.min), static_cast<double>(length.max)));
  proto::LgpProgram program;
  program.mutable_code()->Reserve(static_cast<int>(4 * clamped));
  for (std::uint32_t i = 0; i < clamped; ++i) random_instruction(vrm, rng, program);
  return program;
}

proto::LgpGenome random_genome(const Vrm& vrm, const InitialLength& length, Rng& rng) {
  proto::LgpGenome genome;
  for (std::uint32_t p = 0; p < vrm.programs(); ++p) {
    *genome.add_programs() = random_program(vrm, length, rng);
  }
  return genome;
}

std::pair<proto::LgpProgram, proto::LgpProgram> homologous_crossover(
    const proto::LgpProgram& first, const proto::LgpProgram& second, Rng& rng) {
  const std::uint32_t shorter = std::min(length_of(first), length_of(second));
  EVO_DEMAND(shorter >= 1);
  const auto [p1, p2] = cut_points(shorter, rng);
  return {splice(first, p1, p2, second, p1, p2), splice(second, p1, p2, first, p1, p2)};
}

std::pair<proto::LgpProgram, proto::LgpProgram> two_point_crossover(const proto::LgpProgram& first,
                                                                    const proto::LgpProgram& second,
                                                                    std::uint32_t max_length,
                                                                    Rng& rng) {
  const auto la = static_cast<std::int64_t>(length_of(first));
  const auto lb = static_cast<std::int64_t>(length_of(second));
  const auto m = static_cast<std::int64_t>(max_length);
  EVO_DEMAND(la >= 1 && lb >= 1 && la <= m && lb <= m);
  const auto [a1, a2] = cut_points(static_cast<std::uint32_t>(la), rng);
  const std::int64_t sa = a2 - a1;
  // Second segment length sb: children la - sa + sb and lb - sb + sa in [1, max_length].
  const std::int64_t lo = std::max<std::int64_t>({1, 1 - la + sa, lb + sa - m});
  const std::int64_t hi = std::min<std::int64_t>({lb, m - la + sa, lb + sa - 1});
  EVO_DEMAND(lo <= hi);  // sb = min(sa, lb) is always admissible
  // Two distinct uniform points give length s in (lb - s + 1) ways: weight the draw so.
  std::uint64_t total = 0;
  for (std::int64_t s = lo; s <= hi; ++s) total += static_cast<std::uint64_t>(lb - s + 1);
  std::uint64_t pick = rng.below(total);
  std::int64_t sb = lo;
  while (pick >= static_cast<std::uint64_t>(lb - sb + 1)) {
    pick -= static_cast<std::uint64_t>(lb - sb + 1);
    ++sb;
  }
  const auto b1 = static_cast<std::uint32_t>(rng.below(static_cast<std::uint64_t>(lb - sb + 1)));
  const auto b2 = b1 + static_cast<std::uint32_t>(sb);
  return {splice(first, a1, a2, second, b1, b2), splice(second, b1, b2, first, a1, a2)};
}

std::pair<proto::LgpGenome, proto::LgpGenome> crossover_genomes(const Vrm& vrm,
                                                                const proto::LgpGenome& first,
                                                                const proto::LgpGenome& second,
                                                                double homologous_fraction,
                                                                Rng& rng) {
  EVO_DEMAND(static_cast<std::uint32_t>(first.programs_size()) == vrm.programs());
  EVO_DEMAND(static_cast<std::uint32_t>(second.programs_size()) == vrm.programs());
  std::pair<proto::LgpGenome, proto::LgpGenome> children;
  for (int p = 0; p < first.programs_size(); ++p) {
    auto pair =
        rng.bernoulli(homologous_fraction)
            ? homologous_crossover(first.programs(p), second.programs(p), rng)
            : two_point_crossover(first.programs(p), second.programs(p), vrm.max_length(), rng);
    *children.first.add_programs() = std::move(pair.first);
    *children.second.add_programs() = std::move(pair.second);
  }
  return children;
}

bool mutate_instruction(const Vrm& vrm, proto::LgpProgram& program, std::uint32_t index,
                        MutationKind kind, Rng& rng) {
  EVO_DEMAND(index < length_of(program));
  const RegisterFile& file = vrm.registers();
  auto& code = *program.mutable_code();
  const int base = static_cast<int>(4 * index);
  switch (kind) {
    case MutationKind::kRegister: {
      std::array<int, 3> fields{};  // offsets in the instruction: 0 src1, 1 src2, 3 dst
      std::size_t count = 0;
      if (file.size() >= 2) {
        fields[count++] = 0;
        fields[count++] = 1;
      }
      if (file.calculation_count() >= 2) fields[count++] = 3;
      if (count == 0) return false;
      const int field = fields[rng.below(count)];
      std::uint32_t& value = code[base + field];
      value = field == 3
                  ? other_than(value, file.calculation_begin(), file.calculation_count(), rng)
                  : other_than(value, 0, file.size(), rng);
      return true;
    }
    case MutationKind::kOperator: {
      const std::vector<Op>& ops = vrm.ops();
      if (ops.size() < 2) return false;
      std::uint32_t& value = code[base + 2];
      const auto at = static_cast<std::uint32_t>(
          std::find(ops.begin(), ops.end(), static_cast<Op>(value)) - ops.begin());
      value = static_cast<std::uint32_t>(
          ops[other_than(at, 0, static_cast<std::uint32_t>(ops.size()), rng)]);
      return true;
    }
    case MutationKind::kConstant: {
      if (file.constant_count() < 2) return false;
      std::array<int, 2> fields{};
      std::size_t count = 0;
      for (const int field : {0, 1}) {
        if (file.is_constant(code[base + field])) fields[count++] = field;
      }
      if (count == 0) return false;
      std::uint32_t& value = code[base + fields[rng.below(count)]];
      value = other_than(value, file.constant_begin(), file.constant_count(), rng);
      return true;
    }
  }
  return false;
}

bool mutate_instruction(const Vrm& vrm, proto::LgpProgram& program, std::uint32_t index, Rng& rng) {
  EVO_DEMAND(index < length_of(program));
  const RegisterFile& file = vrm.registers();
  const auto& code = program.code();
  const int base = static_cast<int>(4 * index);
  // The kinds this instruction admits, drawn uniformly.
  std::array<MutationKind, 3> kinds{};
  std::size_t count = 0;
  if (file.size() >= 2 || file.calculation_count() >= 2) kinds[count++] = MutationKind::kRegister;
  if (vrm.ops().size() >= 2) kinds[count++] = MutationKind::kOperator;
  if (file.constant_count() >= 2 &&
      (file.is_constant(code[base]) || file.is_constant(code[base + 1]))) {
    kinds[count++] = MutationKind::kConstant;
  }
  if (count == 0) return false;
  return mutate_instruction(vrm, program, index, kinds[rng.below(count)], rng);
}

std::uint32_t mutate_genome(const Vrm& vrm, proto::LgpGenome& genome, double instruction_rate,
                            Rng& rng) {
  std::uint64_t total = 0;
  for (const proto::LgpProgram& program : genome.programs()) total += length_of(program);
  EVO_DEMAND(total > 0);
  std::uint32_t changed = 0;
  if (instruction_rate > 0.0) {
    for (proto::LgpProgram& program : *genome.mutable_programs()) {
      const std::uint32_t n = length_of(program);
      for (std::uint32_t i = 0; i < n; ++i) {
        if (rng.bernoulli(instruction_rate) && mutate_instruction(vrm, program, i, rng)) {
          ++changed;
        }
      }
    }
    if (changed > 0) return changed;
  }
  // One instruction uniform over the genome: a program with probability length / total.
  std::uint64_t pick = rng.below(total);
  for (proto::LgpProgram& program : *genome.mutable_programs()) {
    const std::uint32_t n = length_of(program);
    if (pick < n) {
      return mutate_instruction(vrm, program, static_cast<std::uint32_t>(pick), rng) ? 1 : 0;
    }
    pick -= n;
  }
  EVO_DEMAND(false);  // pick < total
  return 0;
}

}  // namespace evo::algorithms::lgp
