#include "sim/controllers/utility.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "algorithms/contracts.hpp"
#include "algorithms/uf/utility_set.hpp"

namespace evo::sim {

void update_hormones(const HormoneParameters& parameters, double strongest_ir, bool charging,
                     double time_step, Hormones& hormones) {
  hormones.fear = std::max(strongest_ir,
                           hormones.fear * std::exp(-time_step / parameters.fear_decay_time));
  if (charging) {
    hormones.inverse_satiation *= std::exp(-time_step / parameters.satiation_time);
  } else {
    hormones.inverse_satiation =
        1.0 - (1.0 - hormones.inverse_satiation) *
                  std::exp(-time_step / parameters.hunger_rise_time);
  }
}

MotorSignals behaviour_signals(const BehaviourParameters& parameters, Behaviour behaviour,
                               const WheeledRobotData& robot, BehaviourMemory& memory) {
  const auto& s = robot.ir_reading;
  const bool entered = !memory.has_previous || memory.previous != behaviour;
  memory.previous = behaviour;
  memory.has_previous = true;
  switch (behaviour) {
    case Behaviour::kStraightLine:
      return {parameters.forward_signal, parameters.forward_signal};
    case Behaviour::kObstacleAvoidance: {
      if (entered) {
        // Turn away from the side that reads more: s1, s2 are on the right, s4, s5 on the left.
        memory.turn_direction = (s[0] + s[1] >= s[3] + s[4]) ? 1 : -1;
      }
      const bool front_free = s[1] < parameters.front_sector_free &&
                              s[2] < parameters.front_sector_free &&
                              s[3] < parameters.front_sector_free;
      if (front_free) return {0.0, 0.0};
      const double turn = parameters.turn_signal * memory.turn_direction;
      return {-turn, turn};
    }
    case Behaviour::kBatteryCharging:
      return {0.0, 0.0};
    case Behaviour::kCornerSeeking: {
      if (robot.on_station) return {0.0, 0.0};
      if (robot.beacon_intensity <= 0.0) {
        return {-parameters.turn_signal, parameters.turn_signal};  // search, counter-clockwise
      }
      if (std::abs(robot.beacon_bearing) > parameters.beacon_aligned) {
        const double turn = robot.beacon_bearing > 0.0 ? parameters.turn_signal
                                                       : -parameters.turn_signal;
        return {-turn, turn};
      }
      return {parameters.approach_signal, parameters.approach_signal};
    }
  }
  return {0.0, 0.0};
}

const std::vector<std::uint32_t>& utility_variable_counts(UfTask task) {
  static const std::vector<std::uint32_t> apartment = {6, 7, 2};
  static const std::vector<std::uint32_t> guard = {4, 3, 3, 2, 1};
  return task == UfTask::kApartment ? apartment : guard;
}

std::size_t utility_variables(UfTask task, std::size_t polynomial, const WheeledRobotData& robot,
                              const Hormones& hormones, double* values) {
  const auto& s = robot.ir_reading;
  const double p1 = std::clamp(robot.energy, 0.0, 1.0);
  if (task == UfTask::kApartment) {
    switch (polynomial) {
      case 0:
        std::copy(s.begin(), s.end(), values);
        values[5] = p1;
        return 6;
      case 1:
        std::copy(s.begin(), s.end(), values);
        values[5] = p1;
        values[6] = hormones.fear;
        return 7;
      default:
        values[0] = p1;
        values[1] = hormones.inverse_satiation;
        return 2;
    }
  }
  const double left = std::max(s[3], s[4]);
  const double front = s[2];
  const double right = std::max(s[0], s[1]);
  switch (polynomial) {
    case 0:
      values[0] = left, values[1] = front, values[2] = right, values[3] = p1;
      return 4;
    case 1:
      values[0] = left, values[1] = front, values[2] = right;
      return 3;
    case 2:
      values[0] = front, values[1] = p1, values[2] = robot.beacon_intensity;
      return 3;
    case 3:
      values[0] = p1, values[1] = robot.beacon_intensity;
      return 2;
    default:
      values[0] = robot.on_station ? 1.0 : 0.0;
      return 1;
  }
}

std::size_t arbitrate(const double* values, std::size_t count) {
  std::size_t best = 0;
  double best_value = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < count; ++i) {
    if (values[i] > best_value) {
      best = i;
      best_value = values[i];
    }
  }
  return best;
}

UtilitySelector::UtilitySelector(UfTask task, const algorithms::uf::UtilitySet& utilities)
    : task_(task), utilities_(&utilities) {
  const auto& counts = utility_variable_counts(task);
  EVO_DEMAND(utilities.size() == counts.size());
  for (std::size_t j = 0; j < counts.size(); ++j) {
    EVO_DEMAND(utilities.variables(j) == counts[j]);
  }
}

double UtilitySelector::utility(std::size_t polynomial, const WheeledRobotData& robot,
                                const Hormones& hormones) {
  utility_variables(task_, polynomial, robot, hormones, scratch_.data());
  const double value = utilities_->evaluate(polynomial, scratch_.data());
  utility_[polynomial] =
      std::isnan(value) ? -std::numeric_limits<double>::infinity() : value;
  return utility_[polynomial];
}

Behaviour UtilitySelector::select(const WheeledRobotData& robot, const Hormones& hormones) {
  if (task_ == UfTask::kApartment) {
    for (std::size_t j = 0; j < 3; ++j) utility(j, robot, hormones);
    return static_cast<Behaviour>(arbitrate(utility_.data(), 3));
  }
  for (std::size_t j = 0; j < 3; ++j) utility(j, robot, hormones);
  const std::size_t top = arbitrate(utility_.data(), 3);
  if (top == 0) return Behaviour::kStraightLine;
  if (top == 1) return Behaviour::kObstacleAvoidance;
  // U3 won: energy maintenance; its sub-behaviours decide.
  utility(3, robot, hormones);
  utility(4, robot, hormones);
  return arbitrate(utility_.data() + 3, 2) == 0 ? Behaviour::kCornerSeeking
                                                : Behaviour::kBatteryCharging;
}

}  // namespace evo::sim
