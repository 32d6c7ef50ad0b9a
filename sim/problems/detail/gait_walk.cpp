#include "sim/problems/detail/gait_walk.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <numbers>
#include <vector>

#include "algorithms/hash.hpp"
#include "algorithms/rng.hpp"

namespace evo::sim::detail {
namespace {

constexpr GaitWalkCache::Key kEmptyKey{algorithms::kFnv1aOffsetBasis, 0x243f6a8885a308d3ULL};

// Folds one step's commanded set values into the key: FNV-1a and a multiply-xorshift mix
// over their bit patterns.
void fold(GaitWalkCache::Key& key, std::span<const double> values) {
  for (const double v : values) {
    const auto bits = std::bit_cast<std::uint64_t>(v);
    key.a = algorithms::fnv1a_step(key.a, bits);
    key.b = (key.b ^ bits) * 0x9e3779b97f4a7c15ULL;
    key.b ^= key.b >> 29;
  }
}

}  // namespace

GaitWalkCache::Counts GaitWalkCache::counts() const {
  const std::lock_guard lock(mutex_);
  return counts_;
}

std::size_t GaitWalkCache::size() const {
  const std::lock_guard lock(mutex_);
  return entries_.size();
}

bool GaitWalkCache::find(const Key& key, Checkpoint& out) {
  const std::lock_guard lock(mutex_);
  const auto it = index_.find(key.a);
  if (it == index_.end() || it->second->first.b != key.b) return false;
  entries_.splice(entries_.begin(), entries_, it->second);
  out = it->second->second;
  return true;
}

void GaitWalkCache::insert(const Key& key, const Checkpoint& checkpoint) {
  if (capacity_ == 0) return;
  const std::lock_guard lock(mutex_);
  const auto it = index_.find(key.a);
  if (it != index_.end()) {
    entries_.splice(entries_.begin(), entries_, it->second);
    return;
  }
  if (entries_.size() >= capacity_) {
    // The oldest entry's storage is reused for the new one.
    index_.erase(entries_.back().first.a);
    entries_.splice(entries_.begin(), entries_, std::prev(entries_.end()));
    entries_.front() = {key, checkpoint};
  } else {
    entries_.emplace_front(key, checkpoint);
  }
  index_[key.a] = entries_.begin();
}

void GaitWalkCache::count(bool resumed, std::uint64_t steps, std::uint64_t skipped_steps) {
  const std::lock_guard lock(mutex_);
  ++counts_.walks;
  if (resumed) ++counts_.resumed;
  counts_.steps += steps;
  counts_.skipped_steps += skipped_steps;
}

void apply_walk_noise(const proto::WalkNoise& noise, GaitWalkSettings& settings) {
  settings.slip = noise.slip();
  settings.backlash = noise.backlash();
  settings.deadband = noise.deadband();
  settings.jitter = noise.jitter();
  settings.trials = noise.trials();
}

std::uint64_t trial_seed(std::uint64_t seed, int k) {
  // splitmix64's increment: distinct, well-mixed seeds for the trials of one evaluation.
  return seed + static_cast<std::uint64_t>(k) * 0x9e3779b97f4a7c15ULL;
}

GaitWalkResult walk_gait(const ArticulatedModel& model, const ServoMapping& mapping,
                         const proto::GaitGenome& gait, const GaitWalkSettings& settings,
                         std::uint64_t seed, const GaitWalkObserver& observer,
                         GaitWalkCache* cache) {
  return walk_playback(model, mapping, GaitPlayback(gait, mapping, settings.timing), settings, seed,
                       observer, cache);
}

GaitWalkResult walk_playback(const ArticulatedModel& model, const ServoMapping& mapping,
                             GaitPlayback playback, const GaitWalkSettings& settings,
                             std::uint64_t seed, const GaitWalkObserver& observer,
                             GaitWalkCache* cache) {
  WorldConfig world = settings.world;
  std::vector<double> offset(mapping.servos(), 0.0);  // set-value units
  double clock_rate = 1.0;
  if (settings.noisy()) {
    algorithms::Rng rng(seed ^ 0x6a09e667f3bcc908ULL);
    world.contact.friction *= 1.0 - settings.slip * rng.uniform01();
    for (std::size_t s = 0; s < offset.size(); ++s) {
      const double degrees = settings.backlash * rng.uniform(-1.0, 1.0);
      offset[s] = degrees / (mapping.channels[s].rad_per_unit * 180.0 / std::numbers::pi);
    }
    // Drawn after the offsets so that slip and backlash draw what they drew before.
    if (settings.jitter > 0.0) clock_rate = 1.0 + settings.jitter * rng.uniform(-1.0, 1.0);
  }
  BipedData data(model, world, settings.options, seed);
  CoastMeter coast(std::lround(kCoastWindow / world.time_step), kCoastJointMotion, data.joint_angle(),
                   data.feet_midpoint());
  std::vector<double> set_values(mapping.servos());
  std::vector<double> shifted(mapping.servos());
  std::vector<double> targets(model.num_dofs());
  const int torso = model.torso_link;
  const Vec3 forward = model.forward;
  const Vec3 side{-forward[1], forward[0], 0.0};
  auto torso_position = [&] { return data.link_position(torso); };
  const Vec3 start = torso_position();
  const double end_time = playback.end_time() / clock_rate + settings.settle_time;
  // Gear play per servo, in set-value units; `held` is where the horn's play leaves it.
  std::vector<double> band(mapping.servos(), 0.0);
  std::vector<double> held(mapping.servos(), 0.0);
  for (std::size_t s = 0; s < band.size(); ++s) {
    band[s] = settings.deadband / (mapping.channels[s].rad_per_unit * 180.0 / std::numbers::pi);
    held[s] = mapping.channels[s].zero + offset[s];
  }
  GaitWalkResult result;
  // Checkpoints (file comment): a noiseless walk's steps depend on the set values alone.
  const std::uint64_t period = static_cast<std::uint64_t>(std::max(0, settings.checkpoint_steps));
  const bool caching = cache != nullptr && period > 0 && !settings.noisy() && !observer;
  const double cycle_end = playback.cycle_end();
  GaitWalkCache::Key key = kEmptyKey;
  GaitWalkCache::Checkpoint checkpoint;
  std::uint64_t skipped_steps = 0;
  if (caching) {
    // The keys of this walk's checkpoints in its first cycle, from its schedule alone, as
    // the loop below forms them (the same clock, the same values); then the last one kept.
    std::vector<GaitWalkCache::Key> keys;
    GaitPlayback schedule = playback;
    double t = 0.0;
    for (std::uint64_t step = 1;; ++step) {
      const bool playing = schedule.set_values_at(t, set_values);
      if (!playing && t >= end_time) break;
      fold(key, set_values);
      t += world.time_step;
      if (step % period != 0) continue;
      if (t > cycle_end) break;
      keys.push_back(key);
    }
    key = kEmptyKey;
    for (auto k = keys.rbegin(); k != keys.rend(); ++k) {
      if (!cache->find(*k, checkpoint)) continue;
      restore_biped(data, checkpoint.robot);
      result.forward = checkpoint.forward;
      result.lateral = checkpoint.lateral;
      result.max_lateral = checkpoint.max_lateral;
      held = checkpoint.held;
      coast = checkpoint.coast;
      key = *k;
      skipped_steps = data.steps();
      break;
    }
  }
  while (true) {
    const bool playing = playback.set_values_at(data.time() * clock_rate, set_values);
    if (!playing && data.time() >= end_time) break;
    for (std::size_t s = 0; s < set_values.size(); ++s) {
      const double wanted = set_values[s] + offset[s];
      held[s] = std::clamp(held[s], wanted - band[s], wanted + band[s]);
      shifted[s] = held[s];
    }
    if (caching && data.time() < cycle_end) fold(key, set_values);  // no key needed later
    mapping.angles(shifted, targets);
    set_servo_targets(model, data, targets);
    if (step_biped(model, data) == StepStatus::kBlownUp) {
      result.blown_up = true;
      break;
    }
    if (observer) observer(data, set_values);
    coast.update(data.joint_angle(), data.feet_midpoint());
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
    if (period > 0 && data.steps() % period == 0) {
      save_biped(data, checkpoint.robot);
      restore_biped(data, checkpoint.robot);
      if (caching && data.time() <= cycle_end) {
        checkpoint.forward = result.forward;
        checkpoint.lateral = result.lateral;
        checkpoint.max_lateral = result.max_lateral;
        checkpoint.held = held;
        checkpoint.coast = coast;
        cache->insert(key, checkpoint);
      }
    }
  }
  if (caching) cache->count(skipped_steps > 0, data.steps(), skipped_steps);
  // The torso's forward axis (body-fixed: every link starts with the world's orientation).
  const dReal* r = data.link_rotation(torso);
  const Vec3 axis{r[0] * forward[0] + r[1] * forward[1] + r[2] * forward[2],
                  r[4] * forward[0] + r[5] * forward[1] + r[6] * forward[2], 0.0};
  result.heading = std::atan2(axis[0] * side[0] + axis[1] * side[1],
                              axis[0] * forward[0] + axis[1] * forward[1]);
  result.time = data.time();
  result.coast_travel = coast.travel();
  result.executed_states = playback.executed_states();
  result.steps = data.steps();
  result.retaken_steps = data.retaken_steps();
  return result;
}

}  // namespace evo::sim::detail
