#pragma once
// cpg.biped14's pushes: horizontal forces on the torso during a walk, from the gait schedule's
// `push` events (forward and leftward components in the start frame) and, ours (a robustness
// test), `count` random pushes of `force` N for `seconds` s per walk, each at a random time
// after the support's first seconds plus one and in a random horizontal direction. A push
// lasts from its time to its time plus its seconds; a later push replaces one under way.

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "algorithms/cpg/gait_schedule.hpp"
#include "sim/robots/articulated_model.hpp"
#include "sim/robots/biped14.hpp"

namespace evo::sim::detail {

/// The random pushes' settings (CpgBiped14Params.random_pushes).
struct RandomPushSettings {
  int count{0};
  /// >= 0: the pushes drawn from it instead of the task seed, the same for every genome
  /// (common random numbers: a deterministic, comparable F); -1: the task seed.
  std::int64_t seed{-1};
  double force{10.0};  // N
  double seconds{algorithms::cpg::GaitSchedule::kDefaultPushSeconds};
};

/// The pushes of one walk, applied step by step.
class CpgBiped14Pushes {
 public:
  /// The schedule's pushes and the random ones of walk `walk` of trial `trial` (drawn from
  /// `seed` or settings.seed, see gait_walk.hpp's trial_seed) over `duration` s; `forward`:
  /// the model's forward direction (the start frame's x).
  CpgBiped14Pushes(const algorithms::cpg::GaitSchedule& schedule,
                   const RandomPushSettings& settings, const SupportConfig& support,
                   std::uint64_t seed, std::size_t walk, int trial, double duration,
                   const Vec3& forward);

  /// Pushes `link` of `robot` over the step of `time_step` s starting at `now` if a push is
  /// under way.
  void apply(Biped14& robot, int link, double now, double time_step);

 private:
  // A horizontal force on the torso (N, world frame) from `time` to `until`.
  struct Push {
    double time;
    double until;
    std::array<double, 2> force;
  };
  std::vector<Push> pushes_;  // by time
  std::size_t next_{0};       // the pushes begun so far
};

}  // namespace evo::sim::detail
