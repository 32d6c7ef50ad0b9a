#include "sim/problems/detail/lgp_open_loop.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <utility>

#include "algorithms/hash.hpp"

namespace evo::sim::detail {

namespace lgp = algorithms::lgp;

OpenLoopStatesController::OpenLoopStatesController(const LgpBipedSettings& settings, const lgp::RegisterFile& file,
                                                   const lgp::Program& program, std::vector<double> state,
                                                   std::vector<double> targets, long steps)
    : settings_(settings),
      file_(file),
      program_(program),
      registers_(file.make_registers()),
      state_(std::move(state)),
      targets_(std::move(targets)),
      move_from_(state_.size(), 0.0),
      move_targets_(state_.size(), 0.0) {
  visited_.reserve(static_cast<std::size_t>(steps) + 1);
  visited_.push_back(state_hash());
}

OpenLoopState next_open_loop_state(const LgpBipedSettings& settings, std::size_t dof, double x,
                                   double state, double target) {
  if (!std::isfinite(x)) return {state, target};
  const ArticulatedModel& model = settings.model;
  const double lower = model.dof_lower_limit[dof], upper = model.dof_upper_limit[dof];
  if (!settings.servo_units) {
    const double angle = std::clamp(x, lower, upper);
    return {angle, angle};
  }
  const double zero = settings.servo_zero, unit = settings.servo_rad_per_unit;
  // The integer set values whose angles lie within the joint's limits.
  const double lo = std::clamp(std::ceil(zero + lower / unit), settings.servo_min_value, settings.servo_max_value);
  const double hi = std::clamp(std::floor(zero + upper / unit), lo, settings.servo_max_value);
  const double value = std::round(std::clamp(x, lo, hi));
  return {value, std::clamp((value - zero) * unit, lower, upper)};
}

std::uint64_t OpenLoopStatesController::state_hash() const {
  std::uint64_t h = algorithms::kFnv1aOffsetBasis;
  for (const double x : state_) h = algorithms::fnv1a_step(h, std::bit_cast<std::uint64_t>(x + 0.0));
  return h;
}

void OpenLoopStatesController::before_step(long, BipedData& data) {
  const ArticulatedModel& model = settings_.model;
  const std::size_t dofs = state_.size();
  if (need_move_) {
    // One program run = one move: from the current target state to the next.
    for (std::size_t j = 0; j < dofs; ++j) {
      registers_[file_.io_begin() + j] = state_[j];
      registers_[file_.calculation_begin() + j] = state_[j];
    }
    run(program_, registers_.data());
    move_from_ = targets_;
    double move_seconds = 0.0;
    for (std::size_t j = 0; j < dofs; ++j) {
      if (!settings_.drives(j)) continue;  // keeps its start state
      const OpenLoopState next =
          next_open_loop_state(settings_, j, registers_[file_.calculation_begin() + j], state_[j], targets_[j]);
      state_[j] = next.state;
      targets_[j] = next.target;
      move_seconds = std::max(move_seconds, std::abs(targets_[j] - move_from_[j]) /
                                                (model.dof_speed[j] * settings_.options.speed_scale));
    }
    move_steps_ = std::max<long>(1, std::lround(std::ceil(move_seconds / settings_.world.time_step)));
    if (!settings_.synchronised_moves) set_servo_targets(model, data, targets_);
    visited_.push_back(state_hash());
    need_move_ = false;
    move_step_ = 0;
  }
  if (settings_.synchronised_moves) {
    const double share = std::min(1.0, static_cast<double>(move_step_ + 1) / static_cast<double>(move_steps_));
    for (std::size_t j = 0; j < dofs; ++j) move_targets_[j] = move_from_[j] + share * (targets_[j] - move_from_[j]);
    set_servo_targets(model, data, move_targets_);
  }
}

void OpenLoopStatesController::after_step(const BipedData& data) {
  ++move_step_;
  bool reached = true;
  const auto& angle = data.joint_angle();
  for (std::size_t j = 0; j < state_.size() && reached; ++j) {
    reached = std::abs(angle[j] - targets_[j]) < settings_.move_tolerance;
  }
  need_move_ = reached || move_step_ >= settings_.move_max_steps;
}

bool OpenLoopStatesController::at_fixed_point() const {
  return visited_.size() >= 2 && visited_.back() == visited_[visited_.size() - 2];
}

void OpenLoopStatesController::write(std::map<std::string, double>& m) const {
  LgpBipedController::write(m);
  double period = 0.0;
  for (std::size_t i = visited_.size() - 1; i-- > 0;) {
    if (visited_[i] == visited_.back()) {
      period = static_cast<double>(visited_.size() - 1 - i);
      break;
    }
  }
  m["state_period"] = period;
}

}  // namespace evo::sim::detail
