#include "algorithms/gait/operators.hpp"

#include <algorithm>
#include <cmath>

#include "algorithms/contracts.hpp"

namespace evo::algorithms::gait {
namespace {

// floor((a + b) / 2) for integers of either sign.
int floor_mean(int a, int b) {
  const int sum = a + b;
  return sum >= 0 ? sum / 2 : -((-sum + 1) / 2);
}

}  // namespace

double parametric_probability(const GaitRates& rates, int states) {
  EVO_DEMAND(states > 0 && rates.free_per_state > 0);
  return std::min(1.0, rates.parametric_scale / (rates.free_per_state * states));
}

double structural_probability(const GaitRates& rates, int states) {
  if (states < 2 || rates.structural_scale <= 0.0) return 0.0;
  return std::min(1.0, rates.structural_scale / (states - 1));
}

int mutate_parameters(proto::GaitGenome& genome, const GaitBounds& bounds,
                      const GaitRates& rates, Rng& rng) {
  const int n = genome.states_size();
  EVO_DEMAND(n > 0);
  const double p = parametric_probability(rates, n);
  int changed = 0;
  for (proto::GaitState& state : *genome.mutable_states()) {
    EVO_DEMAND(state.angles_size() == bounds.servos);
    for (int j = 0; j < bounds.servos; ++j) {
      if (bounds.frozen[static_cast<std::size_t>(j)]) continue;
      if (!rng.bernoulli(p)) continue;
      const int delta = static_cast<int>(rng.uniform_int(-rates.angle_step, rates.angle_step));
      const int value = std::clamp(state.angles(j) + delta, bounds.angle_min, bounds.angle_max);
      if (value != state.angles(j)) ++changed;
      state.set_angles(j, value);
    }
    if (rng.bernoulli(p) && bounds.ramp_max > 0) {
      const int r = state.ramp();
      const int next = r <= 0 ? 1 : r >= bounds.ramp_max ? bounds.ramp_max - 1
                                                         : (rng.bernoulli(0.5) ? r + 1 : r - 1);
      state.set_ramp(next);
      ++changed;
    }
  }
  return changed;
}

proto::GaitState mean_state(const proto::GaitState& a, const proto::GaitState& b) {
  EVO_DEMAND(a.angles_size() == b.angles_size());
  proto::GaitState mean;
  for (int j = 0; j < a.angles_size(); ++j) mean.add_angles(floor_mean(a.angles(j), b.angles(j)));
  mean.set_ramp(floor_mean(a.ramp(), b.ramp()));
  return mean;
}

int insert_states(proto::GaitGenome& genome, const GaitBounds& bounds, const GaitRates& rates,
                  Rng& rng) {
  const int n = genome.states_size();
  const double p = structural_probability(rates, n);
  if (p <= 0.0) return 0;
  // Decide every gap of the gait as it was, then insert from the back so that earlier gap
  // indices stay valid; the draws do not depend on the room left (same stream either way).
  std::vector<int> gaps;
  for (int i = 0; i + 1 < n; ++i) {
    if (rng.bernoulli(p)) gaps.push_back(i);
  }
  const int room = std::max(0, bounds.max_states - n);
  if (static_cast<int>(gaps.size()) > room) gaps.resize(static_cast<std::size_t>(room));
  std::vector<proto::GaitState> states(genome.states().begin(), genome.states().end());
  for (auto it = gaps.rbegin(); it != gaps.rend(); ++it) {
    const auto i = static_cast<std::size_t>(*it);
    proto::GaitState mean = mean_state(states[i], states[i + 1]);
    states.insert(states.begin() + static_cast<std::ptrdiff_t>(i + 1), std::move(mean));
  }
  genome.clear_states();
  for (auto& state : states) *genome.add_states() = std::move(state);
  return static_cast<int>(gaps.size());
}

}  // namespace evo::algorithms::gait
