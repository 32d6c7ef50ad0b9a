#pragma once
// RegisterFile: the register layout of a virtual register machine (VRM) of Papers II and III.
//
// Registers are 0-based, in four consecutive blocks: io, calculation, constants, sensors
// (proto::LgpSchema). Only the calculation registers are writable by a program; io, constant
// and sensor registers are read-only while a program runs. Paper III's VRM has 67 registers:
// r0-r25 io (one per DOF), r26-r51 calculation, r52-r54 the constants 0.001, 0.01, 0.1 and
// r55-r66 sensors; Paper II's VRM(12, 12) has 12 io and 12 calculation registers.
//
// A problem builds one RegisterFile per job (through Vrm::from_schema), then per evaluation
// allocates one register array of size() doubles with make_registers() and, every control
// step, writes its io/calculation/sensor blocks before running the program.
// Thread-safety: immutable after construction; share it freely.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "proto/evo.pb.h"

namespace evo::algorithms::lgp {

/// Bounds that keep a schema from the network within memory (and register numbers in 16 bits).
inline constexpr std::uint32_t kMaxRegisters = 4096;

/// The register layout of one VRM: counts, offsets and the constant values.
class RegisterFile {
 public:
  // A small value: copy freely.
  RegisterFile() = default;

  /// The layout of `schema`.
  /// @throws InvalidInput naming the field ("schema.lgp.calculation_registers: must be > 0",
  /// "schema.lgp.constants[1]: nan is not finite") if the layout is malformed.
  static RegisterFile from_schema(const proto::LgpSchema& schema);

  std::uint32_t io_count() const { return io_count_; }
  std::uint32_t calculation_count() const { return calculation_count_; }
  std::uint32_t constant_count() const { return static_cast<std::uint32_t>(constants_.size()); }
  std::uint32_t sensor_count() const { return sensor_count_; }
  /// All registers: io + calculation + constants + sensors.
  std::uint32_t size() const { return sensor_begin() + sensor_count_; }

  /// First register of each block (the io block starts at 0).
  std::uint32_t io_begin() const { return 0; }
  std::uint32_t calculation_begin() const { return io_count_; }
  std::uint32_t constant_begin() const { return io_count_ + calculation_count_; }
  std::uint32_t sensor_begin() const { return constant_begin() + constant_count(); }

  /// True for the calculation registers, the only ones a program may write.
  bool writable(std::uint32_t r) const { return r >= calculation_begin() && r < constant_begin(); }
  /// True for the constant registers.
  bool is_constant(std::uint32_t r) const { return r >= constant_begin() && r < sensor_begin(); }
  /// The values of the constant registers, in register order.
  const std::vector<double>& constants() const { return constants_; }
  /// The calculation registers, in order: the outputs of Papers II and III.
  std::vector<std::uint32_t> calculation_registers() const;

  /// Zeroes `registers` and loads the constants. @pre registers.size() == size().
  void reset(std::span<double> registers) const;
  /// A zeroed register array of size() with the constants loaded.
  std::vector<double> make_registers() const;
  /// "io 0..25, calculation 26..51, constants 52..54, sensors 55..66" (empty blocks left out).
  std::string describe() const;

 private:
  std::uint32_t io_count_{0};
  std::uint32_t calculation_count_{0};
  std::uint32_t sensor_count_{0};
  std::vector<double> constants_;  // (constant_count) values, in register order
};

}  // namespace evo::algorithms::lgp
