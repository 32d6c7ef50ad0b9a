#include "sim/episode/stop_rules.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "algorithms/contracts.hpp"

namespace evo::sim {

long episode_steps(double max_time, double time_step) {
  return static_cast<long>(std::llround(max_time / time_step));
}

StopRules::StopRules(const StopRuleSettings& settings, std::string_view path) : settings_(settings) {
  const auto check = [&](const char* field, double value, bool positive) {
    if (!std::isfinite(value) || value < 0.0 || (positive && value == 0.0)) {
      throw InvalidInput(std::string(path) + "." + field + ": " + std::to_string(value) + " is not " +
                         (positive ? "> 0" : ">= 0"));
    }
  };
  check("time_step", settings.time_step, true);
  check("max_time", settings.max_time, false);
  check("energy_budget", settings.energy_budget, false);
  check("slow_fc", settings.slow_fc, false);
  check("slow_ic", settings.slow_ic, settings.slow_progress);
  check("coast_path", settings.coast_path, false);
  check("stall_progress", settings.stall_progress, false);
  check("heading", settings.heading, false);
  check("rest_time", settings.rest_time, false);
  steps_ = episode_steps(settings.max_time, settings.time_step);
  heading_limit_ = settings.heading * std::numbers::pi / 180.0;
  if (settings.rest_time > 0.0) {
    rest_steps_needed_ = std::max<long>(1, std::lround(settings.rest_time / settings.time_step));
  }
}

std::optional<EpisodeEnd> StopRules::after_step(const EpisodeSample& sample) {
  const StopRuleSettings& s = settings_;
  if (sample.fallen) return EpisodeEnd::kFall;
  if (s.energy_budget > 0.0 && sample.energy >= s.energy_budget) return EpisodeEnd::kEnergy;
  if (s.slow_progress &&
      (sample.progress_sum + s.slow_ic) / static_cast<double>(sample.steps) < (s.slow_fc + s.slow_ic) / s.slow_ic) {
    return EpisodeEnd::kSlowProgress;
  }
  if (s.coast && sample.coasted > s.coast_path) return EpisodeEnd::kCoast;
  if (s.stall_progress > 0.0 && sample.window_full && sample.window_progress < s.stall_progress) {
    return EpisodeEnd::kStall;
  }
  if (heading_limit_ > 0.0 && std::abs(sample.heading_turn) > heading_limit_) return EpisodeEnd::kHeading;
  if (rest_steps_needed_ > 0) {
    rest_steps_ = sample.at_rest ? rest_steps_ + 1 : 0;
    if (rest_steps_ >= rest_steps_needed_) return EpisodeEnd::kRest;
  }
  if (sample.steps >= steps_) return EpisodeEnd::kTime;
  return std::nullopt;
}

}  // namespace evo::sim
