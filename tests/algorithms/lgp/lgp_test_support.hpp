#pragma once
// Builders shared by the LGP tests: a small register file, programs written out by hand and
// the InvalidInput message of an action.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "tests/invalid_input.hpp"
#include "algorithms/contracts.hpp"
#include "algorithms/lgp/vrm.hpp"
#include "proto/evo.pb.h"

namespace evo::algorithms::lgp::testing {

/// 8 registers: io r0-r1, calculation r2-r4, constants r5 = 0.5 and r6 = 2, sensor r7; ops
/// 1..7.
inline proto::LgpSchema small_schema() {
  proto::LgpSchema schema;
  schema.set_io_registers(2);
  schema.set_calculation_registers(3);
  schema.add_constants(0.5);
  schema.add_constants(2.0);
  schema.set_sensor_registers(1);
  schema.set_max_length(64);
  return schema;
}

/// One instruction (src1, src2, op, dst) as written in a genome.
struct Code {
  std::uint32_t src1;
  std::uint32_t src2;
  std::uint32_t op;
  std::uint32_t dst;
};

inline proto::LgpProgram program_of(const std::vector<Code>& code) {
  proto::LgpProgram program;
  for (const Code& c : code) {
    program.add_code(c.src1);
    program.add_code(c.src2);
    program.add_code(c.op);
    program.add_code(c.dst);
  }
  return program;
}

inline proto::Genome genome_of(const std::vector<proto::LgpProgram>& programs) {
  proto::Genome genome;
  for (const auto& program : programs) *genome.mutable_lgp()->add_programs() = program;
  return genome;
}

using test_support::message_of;

inline std::uint32_t length_of(const proto::LgpProgram& program) {
  return static_cast<std::uint32_t>(program.code_size() / 4);
}

}  // namespace evo::algorithms::lgp::testing
