#include "sim/robots/servo_gait.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "algorithms/contracts.hpp"

namespace evo::sim {

double ServoMapping::set_value(std::size_t servo, double angle) const {
  const ServoChannel& c = channels.at(servo);
  return c.zero + angle / (c.sign * c.rad_per_unit);
}

void ServoMapping::angles(std::span<const double> set_values, std::span<double> targets) const {
  EVO_DEMAND(set_values.size() == channels.size());
  for (double& target : targets) target = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t s = 0; s < channels.size(); ++s) {
    const ServoChannel& c = channels[s];
    EVO_DEMAND(c.dof >= 0 && static_cast<std::size_t>(c.dof) < targets.size());
    targets[static_cast<std::size_t>(c.dof)] = c.sign * (set_values[s] - c.zero) * c.rad_per_unit;
  }
}

ServoMapping make_servo_mapping(const ArticulatedModel& model, std::span<const ServoSpec> specs,
                                double degrees_per_unit) {
  ServoMapping mapping;
  for (const ServoSpec& spec : specs) {
    const int dof = model.find_dof(spec.dof);
    if (dof < 0) {
      throw InvalidInput(model.source + ": no DOF '" + spec.dof +
                                     "' for a servo of the gait robot");
    }
    EVO_DEMAND(spec.sign == 1 || spec.sign == -1);
    mapping.channels.push_back({dof, static_cast<double>(spec.zero),
                                static_cast<double>(spec.sign),
                                degrees_per_unit * std::numbers::pi / 180.0});
  }
  return mapping;
}

void GaitPlayback::load_rows(const proto::GaitGenome& gait, const ServoMapping& mapping) {
  servos_ = mapping.servos();
  states_ = gait.states_size();
  EVO_DEMAND(states_ > 0);
  values_.reserve((static_cast<std::size_t>(states_) + 1) * servos_);
  for (std::size_t s = 0; s < servos_; ++s) values_.push_back(mapping.channels[s].zero);
  for (const proto::GaitState& state : gait.states()) {
    EVO_DEMAND(static_cast<std::size_t>(state.angles_size()) == servos_);
    for (const int value : state.angles()) values_.push_back(value);
  }
}

void GaitPlayback::add_segment(std::size_t from, std::size_t to, double end, int transitions) {
  from_row_.push_back(from);
  to_row_.push_back(to);
  ends_.push_back(end);
  transitions_.push_back(transitions);
}

GaitPlayback::GaitPlayback(const proto::GaitGenome& gait, const ServoMapping& mapping,
                           const GaitTiming& timing) {
  load_rows(gait, mapping);
  EVO_DEMAND(timing.max_states > 0);
  const auto states = static_cast<std::size_t>(states_);
  // Row i + 1 holds gait state i; segment k >= 1 moves from state (k - 1) mod N to k mod N.
  double t = timing.start_step_time;
  add_segment(0, 1, t, 0);
  for (int k = 1; k <= timing.max_states; ++k) {
    const std::size_t from = static_cast<std::size_t>(k - 1) % states;
    // A state's ramp times the transition from it to the next state (Paper VII §II-C).
    t += timing.ramp_base + timing.ramp_step * gait.states(static_cast<int>(from)).ramp();
    add_segment(from + 1, static_cast<std::size_t>(k) % states + 1, t, k);
  }
}

GaitPlayback::GaitPlayback(const proto::GaitGenome& gait, const ServoMapping& mapping,
                           const GaitTiming& timing, std::span<const GaitStateTiming> per_state) {
  load_rows(gait, mapping);
  EVO_DEMAND(timing.max_states > 0 && per_state.size() == static_cast<std::size_t>(states_));
  const auto states = static_cast<std::size_t>(states_);
  double t = timing.start_step_time;
  add_segment(0, 1, t, 0);
  if (per_state[0].hold > 0.0) add_segment(1, 1, t += per_state[0].hold, 0);
  for (int k = 1; k <= timing.max_states; ++k) {
    const std::size_t from = static_cast<std::size_t>(k - 1) % states;
    const std::size_t to = static_cast<std::size_t>(k) % states;
    EVO_DEMAND(per_state[to].transition >= 0.0 && per_state[to].hold >= 0.0);
    add_segment(from + 1, to + 1, t += per_state[to].transition, k);
    if (per_state[to].hold > 0.0) add_segment(to + 1, to + 1, t += per_state[to].hold, k);
  }
}

double GaitPlayback::cycle_end() const {
  double end = ends_.front();
  for (std::size_t k = 0; k < ends_.size() && transitions_[k] <= states_; ++k) end = ends_[k];
  return end;
}

bool GaitPlayback::set_values_at(double t, std::span<double> out) {
  EVO_DEMAND(out.size() == servos_);
  const int segments = static_cast<int>(ends_.size());
  while (segment_ < segments && t >= ends_[static_cast<std::size_t>(segment_)]) ++segment_;
  if (segment_ >= segments) {
    const std::size_t row = to_row_.back();
    for (std::size_t s = 0; s < servos_; ++s) out[s] = values_[row * servos_ + s];
    return false;
  }
  const auto k = static_cast<std::size_t>(segment_);
  const double begin = k == 0 ? 0.0 : ends_[k - 1];
  const double end = ends_[k];
  const double w = end > begin ? std::clamp((t - begin) / (end - begin), 0.0, 1.0) : 1.0;
  const double* a = &values_[from_row_[k] * servos_];
  const double* b = &values_[to_row_[k] * servos_];
  for (std::size_t s = 0; s < servos_; ++s) out[s] = a[s] + w * (b[s] - a[s]);
  return true;
}

}  // namespace evo::sim
