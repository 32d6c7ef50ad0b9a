#include "sim/problems/detail/gait_walk.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "algorithms/rng.hpp"

namespace evo::sim::detail {

GaitWalkResult walk_gait(const ArticulatedModel& model, const ServoMapping& mapping,
                         const proto::GaitGenome& gait, const GaitWalkSettings& settings,
                         std::uint64_t seed, const GaitWalkObserver& observer) {
  return walk_playback(model, mapping, GaitPlayback(gait, mapping, settings.timing), settings,
                       seed, observer);
}

GaitWalkResult walk_playback(const ArticulatedModel& model, const ServoMapping& mapping,
                             GaitPlayback playback, const GaitWalkSettings& settings,
                             std::uint64_t seed, const GaitWalkObserver& observer) {
  WorldConfig world = settings.world;
  std::vector<double> offset(mapping.servos(), 0.0);  // set-value units
  if (settings.slip > 0.0 || settings.backlash > 0.0) {
    algorithms::Rng rng(seed ^ 0x6a09e667f3bcc908ULL);
    world.contact.friction *= 1.0 - settings.slip * rng.uniform01();
    for (std::size_t s = 0; s < offset.size(); ++s) {
      const double degrees = settings.backlash * rng.uniform(-1.0, 1.0);
      offset[s] = degrees / (mapping.channels[s].rad_per_unit * 180.0 / std::numbers::pi);
    }
  }
  BipedData data(model, world, settings.options, seed);
  std::vector<double> set_values(mapping.servos());
  std::vector<double> shifted(mapping.servos());
  std::vector<double> targets(model.num_dofs());
  const int torso = model.torso_link;
  const Vec3 forward = model.forward;
  const Vec3 side{-forward[1], forward[0], 0.0};
  auto torso_position = [&] {
    const dReal* p = dBodyGetPosition(data.body(torso));
    return Vec3{p[0], p[1], p[2]};
  };
  const Vec3 start = torso_position();
  const double end_time = playback.end_time() + settings.settle_time;
  GaitWalkResult result;
  while (true) {
    const bool playing = playback.set_values_at(data.time(), set_values);
    if (!playing && data.time() >= end_time) break;
    for (std::size_t s = 0; s < set_values.size(); ++s) shifted[s] = set_values[s] + offset[s];
    mapping.angles(shifted, targets);
    set_servo_targets(model, data, targets);
    if (step_biped(model, data) == StepStatus::kBlownUp) {
      result.blown_up = true;
      break;
    }
    if (observer) observer(data, set_values);
    const Vec3 p = torso_position();
    const Vec3 d{p[0] - start[0], p[1] - start[1], p[2] - start[2]};
    result.forward = d[0] * forward[0] + d[1] * forward[1];
    result.lateral = d[0] * side[0] + d[1] * side[1];
    result.max_lateral = std::max(result.max_lateral, std::abs(result.lateral));
    if (data.fallen()) {
      result.fell = true;
      break;
    }
    if (result.forward >= settings.distance) {
      result.crossed = true;
      result.in_gate = std::abs(result.lateral) <= settings.gate_half_width;
      break;
    }
  }
  // The torso's forward axis (body-fixed: every link starts with the world's orientation).
  const dReal* r = dBodyGetRotation(data.body(torso));
  const Vec3 axis{r[0] * forward[0] + r[1] * forward[1] + r[2] * forward[2],
                  r[4] * forward[0] + r[5] * forward[1] + r[6] * forward[2], 0.0};
  result.heading = std::atan2(axis[0] * side[0] + axis[1] * side[1],
                              axis[0] * forward[0] + axis[1] * forward[1]);
  result.time = data.time();
  result.executed_states = playback.executed_states();
  result.steps = data.steps();
  return result;
}

}  // namespace evo::sim::detail
