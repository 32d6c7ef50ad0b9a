#include "sim/robots/kondo17.hpp"

namespace evo::sim::kondo17 {
namespace {

template <std::size_t N>
proto::GaitGenome gait_of(const int (&rows)[N][kServos + 1]) {
  proto::GaitGenome gait;
  for (const auto& row : rows) {
    proto::GaitState& state = *gait.add_states();
    for (int j = 0; j < kServos; ++j) state.add_angles(row[j]);
    state.set_ramp(row[kServos]);
  }
  return gait;
}

}  // namespace

proto::GaitGenome standard_gait() { return gait_of(kStandardGait); }
proto::GaitGenome paper7_best_gait() { return gait_of(kPaper7BestGait); }

ServoMapping servo_mapping(const ArticulatedModel& model) {
  return make_servo_mapping(model, kServoSpecs, kDegreesPerUnit);
}

}  // namespace evo::sim::kondo17
