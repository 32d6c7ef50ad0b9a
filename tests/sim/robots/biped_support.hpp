#pragma once
// BipedData's test helpers: the example models, their worlds and stepping them.

#include "sim/robots/biped.hpp"

#include <cmath>
#include <string>

namespace evo::sim {
namespace {

inline ArticulatedModel load(const std::string& name) {
  return load_articulated_model(std::string(EVO_TEST_SOURCE_DIR) + "/examples/lgp-bipeds/models/" + name);
}

inline int steps_for(const WorldConfig& config, double seconds) {
  return static_cast<int>(std::lround(seconds / config.time_step));
}

// Steps with the current commands; returns false if the physics blew up.
inline bool run(const ArticulatedModel& model, BipedData& data, int steps) {
  for (int i = 0; i < steps; ++i) {
    if (step_biped(model, data) != StepStatus::kOk) return false;
  }
  return true;
}

}  // namespace
}  // namespace evo::sim
