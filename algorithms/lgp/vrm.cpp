#include "algorithms/lgp/vrm.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "algorithms/contracts.hpp"
#include "algorithms/detail/checks.hpp"

namespace evo::algorithms::lgp {
namespace {

// Paper II's maximum program length, the schema default.
constexpr std::uint32_t kDefaultMaxLength = 256;

std::string op_set_text(const std::vector<Op>& ops) {
  std::string out = "{";
  for (std::size_t k = 0; k < ops.size(); ++k) {
    if (k > 0) out += ", ";
    out += std::to_string(static_cast<int>(ops[k]));
  }
  return out + "}";
}

const char* op_symbol(Op op) {
  switch (op) {
    case Op::kAdd:
      return "+";
    case Op::kSub:
      return "-";
    case Op::kMul:
      return "*";
    case Op::kDiv:
      return "/";
    case Op::kSin:
      return "sin";
    case Op::kIfGreater:
      return ">";
    case Op::kIfLessEqual:
      return "<=";
  }
  return "?";
}

}  // namespace

Program make_program(std::vector<Instruction> instructions) {
  Program program{std::move(instructions)};
  auto& code = program.instructions;
  const auto n = static_cast<std::uint32_t>(code.size());
  // Backwards, so that a branch's target is known from the one after it: a branch followed by
  // a branch skips what that one skips; a branch followed by a non-branch skips just it.
  for (std::uint32_t i = n; i-- > 0;) {
    const auto op = static_cast<std::uint32_t>(code[i].op);
    EVO_DEMAND(op >= 1 && op <= kOpCount);  // run() has no case for anything else
    if (!is_branch(code[i].op)) continue;
    if (i + 1 >= n) {
      code[i].skip_to = n;  // guards nothing: a false condition just ends the program
    } else if (is_branch(code[i + 1].op)) {
      code[i].skip_to = code[i + 1].skip_to;
    } else {
      code[i].skip_to = i + 2;
    }
  }
  return program;
}

Vrm Vrm::from_schema(const proto::LgpSchema& schema) {
  Vrm vrm;
  vrm.registers_ = RegisterFile::from_schema(schema);
  std::vector<bool> seen(kOpCount + 1, false);
  for (int k = 0; k < schema.ops_size(); ++k) {
    const std::uint32_t op = schema.ops(k);
    if (op < 1 || op > kOpCount) {
      throw InvalidInput("schema.lgp.ops[" + std::to_string(k) + "]: " + std::to_string(op) +
                         " is not an op (1..7)");
    }
    seen[op] = true;
  }
  for (std::uint32_t op = 1; op <= kOpCount; ++op) {
    if (seen[op] || schema.ops_size() == 0) vrm.ops_.push_back(static_cast<Op>(op));
  }
  vrm.programs_ = detail::set_or(schema.has_programs(), schema.programs(), 1u, {1.0, 16.0}, "schema.lgp.programs",
                                 "one program");
  vrm.max_length_ = detail::set_or(schema.has_max_length(), schema.max_length(), kDefaultMaxLength,
                                   {1.0, std::numeric_limits<std::uint32_t>::max()}, "schema.lgp.max_length",
                                   "256");
  if (vrm.max_length_ > kMaxProgramLength) {
    throw InvalidInput("schema.lgp.max_length: " + std::to_string(vrm.max_length_) + " is above " +
                       std::to_string(kMaxProgramLength));
  }
  return vrm;
}

bool Vrm::allows(std::uint32_t op) const {
  return std::any_of(ops_.begin(), ops_.end(),
                     [op](Op allowed) { return static_cast<std::uint32_t>(allowed) == op; });
}

Program Vrm::decode(const proto::LgpProgram& program, std::string_view path) const {
  const auto& code = program.code();
  const auto values = static_cast<std::uint64_t>(code.size());
  const std::string where(path);
  if (values % 4 != 0) {
    throw InvalidInput(where + ".code: has " + std::to_string(values) +
                       " values, not a multiple of 4 (src1, src2, op, dst)");
  }
  const std::uint64_t length = values / 4;
  if (length == 0) throw InvalidInput(where + ".code: is empty (a program needs instructions)");
  if (length > max_length_) {
    throw InvalidInput(where + ".code: has " + std::to_string(length) +
                       " instructions, above max_length " + std::to_string(max_length_));
  }
  const std::uint32_t size = registers_.size();
  const auto element = [&](int k) { return where + ".code[" + std::to_string(k) + "]: "; };
  const auto source = [&](int k) {
    if (code[k] >= size) {
      throw InvalidInput(element(k) + "register " + std::to_string(code[k]) + " out of range (0.." +
                         std::to_string(size - 1) + ")");
    }
    return static_cast<std::uint16_t>(code[k]);
  };
  std::vector<Instruction> instructions(length);
  for (std::uint64_t i = 0; i < length; ++i) {
    const auto k = static_cast<int>(4 * i);
    Instruction& out = instructions[i];
    out.src1 = source(k);
    out.src2 = source(k + 1);
    if (!allows(code[k + 2])) {
      throw InvalidInput(element(k + 2) + "op " + std::to_string(code[k + 2]) +
                         " is not in the schema's op set " + op_set_text(ops_));
    }
    out.op = static_cast<Op>(code[k + 2]);
    if (!registers_.writable(code[k + 3])) {
      throw InvalidInput(element(k + 3) + "register " + std::to_string(code[k + 3]) +
                         " is not writable (calculation registers " +
                         std::to_string(registers_.calculation_begin()) + ".." +
                         std::to_string(registers_.constant_begin() - 1) + ")");
    }
    out.dst = static_cast<std::uint16_t>(code[k + 3]);
  }
  return make_program(std::move(instructions));
}

std::vector<Program> Vrm::decode(const proto::Genome& genome) const {
  if (!genome.has_lgp()) throw InvalidInput("genome: expected an lgp genome");
  const auto& programs = genome.lgp().programs();
  if (static_cast<std::uint32_t>(programs.size()) != programs_) {
    throw InvalidInput("genome.lgp.programs: has " + std::to_string(programs.size()) +
                       " programs, the schema " + std::to_string(programs_));
  }
  std::vector<Program> out;
  out.reserve(programs_);
  for (int p = 0; p < programs.size(); ++p) {
    out.push_back(decode(programs[p], "genome.lgp.programs[" + std::to_string(p) + "]"));
  }
  return out;
}

std::vector<bool> effective_instructions(const Program& program,
                                         std::span<const std::uint32_t> outputs) {
  const auto& code = program.instructions;
  std::uint32_t registers = 0;
  for (const std::uint32_t r : outputs) registers = std::max(registers, r + 1);
  for (const Instruction& in : code) {
    registers = std::max({registers, std::uint32_t{in.dst} + 1, std::uint32_t{in.src1} + 1,
                          std::uint32_t{in.src2} + 1});
  }
  // live[r]: the value r holds at this point of the backward pass can reach an output.
  std::vector<bool> live(registers, false);
  for (const std::uint32_t r : outputs) live[r] = true;
  std::vector<bool> effective(code.size(), false);
  for (std::size_t i = code.size(); i-- > 0;) {
    const Instruction& in = code[i];
    // Branches are marked with the instruction they guard (below), never on their own.
    if (is_branch(in.op) || !live[in.dst]) continue;
    effective[i] = true;
    bool guarded = false;
    for (std::size_t j = i; j > 0 && is_branch(code[j - 1].op); --j) {
      effective[j - 1] = true;
      live[code[j - 1].src1] = true;
      live[code[j - 1].src2] = true;
      guarded = true;
    }
    // A guarded write may be skipped, so the earlier value of dst can still reach an output.
    if (!guarded) live[in.dst] = false;
    live[in.src1] = true;
    if (in.op != Op::kSin) live[in.src2] = true;
  }
  return effective;
}

Program remove_introns(const Program& program, std::span<const std::uint32_t> outputs) {
  const std::vector<bool> effective = effective_instructions(program, outputs);
  std::vector<Instruction> kept;
  kept.reserve(program.size());
  for (std::size_t i = 0; i < program.size(); ++i) {
    if (effective[i]) kept.push_back(program.instructions[i]);
  }
  // Effective chains stay whole and keep their guarded instruction, so re-resolving the
  // targets on the shorter array gives the same control flow over the kept instructions.
  return make_program(std::move(kept));
}

proto::Genome effective_genome(std::span<const Program> programs, std::span<const std::uint32_t> outputs) {
  proto::Genome genome;
  proto::LgpGenome& lgp = *genome.mutable_lgp();
  for (const Program& program : programs) {
    proto::LgpProgram& code = *lgp.add_programs();
    const Program effective = remove_introns(program, outputs);
    code.mutable_code()->Reserve(static_cast<int>(4 * effective.size()));
    for (const Instruction& in : effective.instructions) {
      code.add_code(in.src1);
      code.add_code(in.op == Op::kSin ? 0 : in.src2);
      code.add_code(static_cast<std::uint32_t>(in.op));
      code.add_code(in.dst);
    }
  }
  return genome;
}

void run(const Program& program, double* registers) {
  const Instruction* const code = program.instructions.data();
  const std::size_t n = program.instructions.size();
  double* const r = registers;
  std::size_t pc = 0;
  while (pc < n) {
    const Instruction& in = code[pc];
    switch (in.op) {
      case Op::kAdd:
        r[in.dst] = r[in.src1] + r[in.src2];
        ++pc;
        break;
      case Op::kSub:
        r[in.dst] = r[in.src1] - r[in.src2];
        ++pc;
        break;
      case Op::kMul:
        r[in.dst] = r[in.src1] * r[in.src2];
        ++pc;
        break;
      case Op::kDiv: {
        const double denominator = r[in.src2];
        r[in.dst] = denominator == 0.0 ? kProtectedDivisionResult : r[in.src1] / denominator;
        ++pc;
        break;
      }
      case Op::kSin:
        r[in.dst] = std::sin(r[in.src1]);
        ++pc;
        break;
      case Op::kIfGreater:
        pc = r[in.src1] > r[in.src2] ? pc + 1 : in.skip_to;
        break;
      case Op::kIfLessEqual:
        pc = r[in.src1] <= r[in.src2] ? pc + 1 : in.skip_to;
        break;
    }
  }
}

std::string to_string(const Instruction& in) {
  // A stream rather than string concatenation: GCC 12 warns falsely (-Wrestrict) on
  // "r" + std::to_string(...).
  std::ostringstream out;
  const auto reg = [&out](std::uint16_t r) { out << 'r' << r; };
  if (is_branch(in.op)) {
    out << "if (";
    reg(in.src1);
    out << ' ' << op_symbol(in.op) << ' ';
    reg(in.src2);
    out << ')';
    return out.str();
  }
  reg(in.dst);
  out << " = ";
  if (in.op == Op::kSin) {
    out << "sin ";
    reg(in.src1);
    return out.str();
  }
  reg(in.src1);
  out << ' ' << op_symbol(in.op) << ' ';
  reg(in.src2);
  return out.str();
}

}  // namespace evo::algorithms::lgp
