// Fuzz target: robot model files (sim/robots/articulated_model.hpp) parsed and, when they
// parse, built into a simulated biped that takes 20 steps: a model that parses must never
// make ODE assert or blow the process up.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "algorithms/contracts.hpp"
#include "sim/robots/articulated_model.hpp"
#include "sim/robots/biped.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    const auto model = evo::sim::parse_articulated_model(
        std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.model");
    evo::sim::BipedData biped(model, evo::sim::WorldConfig{});
    for (int i = 0; i < 20; ++i) {
      if (evo::sim::step_biped(model, biped) != evo::sim::StepStatus::kOk) break;
    }
  } catch (const evo::InvalidInput&) {
  }
  return 0;
}
