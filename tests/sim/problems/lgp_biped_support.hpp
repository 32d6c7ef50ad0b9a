#pragma once
// The lgp.biped tests' helpers: Paper III's registers, scripted programs, spec builders.

#include <gtest/gtest.h>

#include <cmath>

#include "sim/problems/builtin.hpp"
#include "tests/sim/problems/typed_spec.hpp"

namespace evo::sim {
namespace {

using algorithms::Evaluation;

// Paper III's register numbers.
inline constexpr std::uint32_t kIo = 0, kCalc = 26, kC001 = 52, kC01 = 53, kC1 = 54;
inline constexpr std::uint32_t kAdd = 1, kSub = 2, kMul = 3, kDiv = 4;

inline std::unique_ptr<const algorithms::Problem> make(const std::string& name,
                                                       const std::string& params = "") {
  return builtin_problems().make(typed_spec(name, params));
}

struct Code {
  proto::Genome genome;
  proto::LgpProgram* program;
  Code() : program(genome.mutable_lgp()->add_programs()) {}
  Code& op(std::uint32_t src1, std::uint32_t src2, std::uint32_t op, std::uint32_t dst) {
    for (const std::uint32_t x : {src1, src2, op, dst}) program->add_code(x);
    return *this;
  }
};

// Every calculation register of the closed-loop VRM set to `value_register` + `value_register`.
inline Code all_motors(std::uint32_t value_register, std::uint32_t op = kAdd) {
  Code code;
  for (std::uint32_t j = 0; j < 26; ++j) code.op(value_register, value_register, op, kCalc + j);
  return code;
}

inline double measure(const Evaluation& e, const std::string& key) {
  const auto it = e.measures.find(key);
  EXPECT_NE(it, e.measures.end()) << key;
  return it == e.measures.end() ? std::nan("") : it->second;
}

inline proto::ProblemSpec hips_welded(const std::string& params = "") {
  // examples/lgp-bipeds/hips_stage1_welded.textproto's problem without its rules (step_share,
  // stop.coast), which the tests add where they need them.
  proto::ProblemSpec spec = typed_spec(
      "lgp.biped26",
      "joints { driven: [\"left_hip\", \"right_hip\"] weld_held: true } "
      "stop { energy_budget: 2560 } physics { stepper: EXACT }");
  add_params(spec, params);
  return spec;
}

}  // namespace
}  // namespace evo::sim
