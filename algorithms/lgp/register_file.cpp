#include "algorithms/lgp/register_file.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "algorithms/contracts.hpp"

namespace evo::algorithms::lgp {
namespace {

std::string block(const char* name, std::uint32_t begin, std::uint32_t count) {
  return std::string(name) + " " + std::to_string(begin) + ".." + std::to_string(begin + count - 1);
}

}  // namespace

RegisterFile RegisterFile::from_schema(const proto::LgpSchema& schema) {
  RegisterFile file;
  if (schema.calculation_registers() == 0) {
    throw InvalidInput(
        "schema.lgp.calculation_registers: must be > 0 (programs write only "
        "calculation registers)");
  }
  const std::uint64_t total =
      std::uint64_t{schema.io_registers()} + schema.calculation_registers() +
      static_cast<std::uint64_t>(schema.constants_size()) + schema.sensor_registers();
  if (total > kMaxRegisters) {
    throw InvalidInput("schema.lgp: " + std::to_string(total) + " registers (io " +
                       std::to_string(schema.io_registers()) + ", calculation " +
                       std::to_string(schema.calculation_registers()) + ", constants " +
                       std::to_string(schema.constants_size()) + ", sensors " +
                       std::to_string(schema.sensor_registers()) + ") are above " +
                       std::to_string(kMaxRegisters));
  }
  for (int c = 0; c < schema.constants_size(); ++c) {
    if (!std::isfinite(schema.constants(c))) {
      std::ostringstream value;
      value << schema.constants(c);
      throw InvalidInput("schema.lgp.constants[" + std::to_string(c) + "]: " + value.str() +
                         " is not finite");
    }
  }
  file.io_count_ = schema.io_registers();
  file.calculation_count_ = schema.calculation_registers();
  file.sensor_count_ = schema.sensor_registers();
  file.constants_.assign(schema.constants().begin(), schema.constants().end());
  return file;
}

std::vector<std::uint32_t> RegisterFile::calculation_registers() const {
  std::vector<std::uint32_t> out(calculation_count_);
  for (std::uint32_t k = 0; k < calculation_count_; ++k) out[k] = calculation_begin() + k;
  return out;
}

void RegisterFile::reset(std::span<double> registers) const {
  EVO_DEMAND(registers.size() == size());
  std::fill(registers.begin(), registers.end(), 0.0);
  std::copy(constants_.begin(), constants_.end(), registers.begin() + constant_begin());
}

std::vector<double> RegisterFile::make_registers() const {
  std::vector<double> registers(size());
  reset(registers);
  return registers;
}

std::string RegisterFile::describe() const {
  std::string out;
  const auto add = [&](const char* name, std::uint32_t begin, std::uint32_t count) {
    if (count == 0) return;
    if (!out.empty()) out += ", ";
    out += block(name, begin, count);
  };
  add("io", io_begin(), io_count_);
  add("calculation", calculation_begin(), calculation_count_);
  add("constants", constant_begin(), constant_count());
  add("sensors", sensor_begin(), sensor_count_);
  return out;
}

}  // namespace evo::algorithms::lgp
