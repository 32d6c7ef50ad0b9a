#pragma once
// The LGP set-ups of Papers II and III as named defaults (docs/papers/lgp-bipeds.md): register files,
// genome bounds, variation and the steady-state engine's rates. Problems (lgp.biped12,
// lgp.biped26) build their schema from these; job files may override the engine rates.

#include <array>
#include <cstdint>

#include "proto/evo.pb.h"

namespace evo::algorithms::lgp {

// Paper II (GECCO 2003): VRM(12, 12) on a 12-DOF humanoid, open loop.
inline constexpr std::uint32_t kPaper2IoRegisters = 12;           // one per joint
inline constexpr std::uint32_t kPaper2CalculationRegisters = 12;  // l = k work registers
inline constexpr double kPaper2InitialLengthMean = 20.0;          // Gaussian, expectation 20
inline constexpr std::uint32_t kPaper2MaxLength = 256;
inline constexpr double kPaper2HomologousFraction = 0.8;    // 4:1 homologous
inline constexpr double kPaper2CrossoverProbability = 1.0;  // 100% two-point crossover
inline constexpr double kPaper2MutationProbability = 0.8;   // one instruction changed
inline constexpr std::uint32_t kPaper2PopulationSize = 800;

// Paper III: 26-DOF biped, closed loop; 67 registers r0-r25 io, r26-r51 calculation,
// r52-r54 constants, r55-r66 sensors; ops add, sub, mul, div, sin, if >, if <=.
inline constexpr std::uint32_t kPaper3IoRegisters = 26;
inline constexpr std::uint32_t kPaper3CalculationRegisters = 26;
inline constexpr std::array<double, 3> kPaper3Constants = {0.001, 0.01, 0.1};
inline constexpr std::uint32_t kPaper3SensorRegisters = 12;  // head IMU 6 + 2 foot accels 3
inline constexpr double kPaper3InitialLengthMean = 128.0;    // <L_i>, Gaussian in [32, 512]
inline constexpr std::uint32_t kPaper3InitialLengthMin = 32;
inline constexpr std::uint32_t kPaper3InitialLengthMax = 512;
inline constexpr std::uint32_t kPaper3MaxLength = 1024;
// Paper III crosses segments of different lengths: every crossover is non-homologous.
inline constexpr double kPaper3HomologousFraction = 0.0;
inline constexpr double kPaper3CrossoverProbability = 0.8;  // p_c
// r_mut 0.2: our reading is the per-child probability of a mutation (of one instruction), the
// role Paper II's 80% has; Paper III does not define r_mut further.
inline constexpr double kPaper3MutationProbability = 0.2;
inline constexpr std::uint32_t kPaper3PopulationSize = 128;
/// Paper III's dual controllers B1 (first 3 s) and B2 (after): two programs per genome.
inline constexpr std::uint32_t kPaper3DualPrograms = 2;

/// Paper II's schema: 12 io + 12 calculation registers, ops 1..5 (no branches), initial
/// length Gaussian with mean 20 (sd the schema default mean / 4) in [1, 256], max 256.
inline proto::LgpSchema paper2_schema() {
  proto::LgpSchema schema;
  schema.set_io_registers(kPaper2IoRegisters);
  schema.set_calculation_registers(kPaper2CalculationRegisters);
  for (std::uint32_t op = 1; op <= 5; ++op) schema.add_ops(op);
  schema.set_programs(1);
  schema.set_initial_length_mean(kPaper2InitialLengthMean);
  schema.set_max_length(kPaper2MaxLength);
  return schema;
}

/// Paper II's variation: 4:1 homologous, one instruction per mutation.
inline proto::LgpVariationSpec paper2_variation() {
  proto::LgpVariationSpec variation;
  variation.set_homologous_fraction(kPaper2HomologousFraction);
  return variation;
}

/// Paper II's engine: 4-tournament, crossover 100%, mutation 80% per child.
inline proto::SteadyStateSpec paper2_engine() {
  proto::SteadyStateSpec engine;
  engine.set_variant(proto::SteadyStateSpec::FOUR_TOURNAMENT);
  engine.set_crossover_probability(kPaper2CrossoverProbability);
  engine.set_mutation_probability(kPaper2MutationProbability);
  return engine;
}

/// Paper III's schema (67 registers, ops 1..7, initial length mean 128 in [32, 512], max
/// 1024); `programs` 2 for the dual controllers B1/B2.
inline proto::LgpSchema paper3_schema(std::uint32_t programs = 1) {
  proto::LgpSchema schema;
  schema.set_io_registers(kPaper3IoRegisters);
  schema.set_calculation_registers(kPaper3CalculationRegisters);
  for (const double c : kPaper3Constants) schema.add_constants(c);
  schema.set_sensor_registers(kPaper3SensorRegisters);
  for (std::uint32_t op = 1; op <= 7; ++op) schema.add_ops(op);
  schema.set_programs(programs);
  schema.set_initial_length_mean(kPaper3InitialLengthMean);
  schema.set_initial_length_min(kPaper3InitialLengthMin);
  schema.set_initial_length_max(kPaper3InitialLengthMax);
  schema.set_max_length(kPaper3MaxLength);
  return schema;
}

/// Paper III's variation: non-homologous crossover, one instruction per mutation.
inline proto::LgpVariationSpec paper3_variation() {
  proto::LgpVariationSpec variation;
  variation.set_homologous_fraction(kPaper3HomologousFraction);
  return variation;
}

/// Paper III's engine: 4-tournament, p_c 0.8, mutation (r_mut) 0.2 per child.
inline proto::SteadyStateSpec paper3_engine() {
  proto::SteadyStateSpec engine;
  engine.set_variant(proto::SteadyStateSpec::FOUR_TOURNAMENT);
  engine.set_crossover_probability(kPaper3CrossoverProbability);
  engine.set_mutation_probability(kPaper3MutationProbability);
  return engine;
}

}  // namespace evo::algorithms::lgp
