#include "sim/robots/elvina12.hpp"

#include "algorithms/contracts.hpp"

namespace evo::sim::elvina12 {

std::vector<std::int64_t> hand_coded_genes() {
  std::vector<std::int64_t> genes;
  genes.reserve(kGenes);
  for (const auto& state : kHandCodedGait)
    genes.insert(genes.end(), std::begin(state), std::end(state));
  return genes;
}

proto::GaitGenome gait_states(std::span<const std::int64_t> genes) {
  EVO_DEMAND(genes.size() == static_cast<std::size_t>(kGenes));
  proto::GaitGenome gait;
  for (int i = 0; i < kStates; ++i) {
    proto::GaitState& state = *gait.add_states();
    for (int s = 0; s < kServos; ++s) {
      state.add_angles(
          static_cast<std::int32_t>(genes[static_cast<std::size_t>(i * kGenesPerState + s)]));
    }
  }
  return gait;
}

std::vector<GaitStateTiming> state_timing(std::span<const std::int64_t> genes) {
  EVO_DEMAND(genes.size() == static_cast<std::size_t>(kGenes));
  std::vector<GaitStateTiming> timing(kStates);
  for (int i = 0; i < kStates; ++i) {
    const auto base = static_cast<std::size_t>(i * kGenesPerState + kServos);
    timing[static_cast<std::size_t>(i)].transition =
        kTick * static_cast<double>(kMaxValue + 1 - genes[base]);
    timing[static_cast<std::size_t>(i)].hold = kTick * static_cast<double>(genes[base + 1]);
  }
  return timing;
}

ServoMapping servo_mapping(const ArticulatedModel& model) {
  return make_servo_mapping(model, kServoSpecs, kDegreesPerUnit);
}

}  // namespace evo::sim::elvina12
