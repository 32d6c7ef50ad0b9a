#include "sim/problems/detail/cpg_biped14_fitness.hpp"

#include <algorithm>
#include <cmath>

namespace evo::sim::detail {

double running_fitness(const CpgBiped14FitnessTerms& terms, double x, double y,
                       const Biped14WalkMeasures& walk) {
  const double s = terms.step_fitness;
  const double turned =
      terms.heading_penalty > 0.0 && walk.steps() > 0
          ? terms.heading_penalty * walk.heading_sum() / static_cast<double>(walk.steps())
          : 0.0;
  return (s > 0.0 ? (1.0 - s) * x + s * std::min(x, 0.5 * walk.swing_travel()) : x) - std::abs(y) -
         turned;
}

FallLookback::FallLookback(double seconds, double time_step)
    : steps_(std::lround(seconds / time_step)),
      recent_(static_cast<std::size_t>(steps_ + 1), 0.0) {}

void FallLookback::record(long step, double fitness) {
  recent_[static_cast<std::size_t>(step % (steps_ + 1))] = fitness;
}

double FallLookback::before(long steps) const {
  return steps > steps_ ? recent_[static_cast<std::size_t>((steps - steps_) % (steps_ + 1))] : 0.0;
}

double final_fitness(const CpgBiped14FitnessTerms& terms, double fitness, bool fell, double time,
                     double duration, const FallLookback& lookback,
                     const Biped14WalkMeasures& walk) {
  double f = fitness;
  if (lookback.on() && fell) f = lookback.before(walk.steps());
  if (terms.fall_scaling && fell && f > 0.0) f *= time / duration;
  if (terms.jitter_scale > 0.0 && f > 0.0)
    f *= terms.jitter_scale / (terms.jitter_scale + walk.jitter());
  if (terms.support_penalty && f > 0.0) f *= 1.0 - walk.on_support();
  if (terms.single_support_target > 0.0 && f > 0.0) {
    f *= std::min(1.0, walk.single_support() / terms.single_support_target);
  }
  const double alive_share = fell ? time / duration : 1.0;
  f += terms.alive_bonus * alive_share;
  return f;
}

}  // namespace evo::sim::detail
