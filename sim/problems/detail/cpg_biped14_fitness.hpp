#pragma once
// cpg.biped14's fitness (CpgBiped14Params.fitness, the CpgBiped14Fitness group): Paper VI's
// F = x − |y| (the pelvis' forward distance minus its sideways deviation, §III-C) with our
// terms. Every step (running_fitness):
//   step_fitness s:     F = (1 − s) x + s min(x, half the feet's swing travel) − |y|: at 1,
//                       distance made without footsteps does not count;
//   heading_penalty k:  minus k m per rad of mean |heading| over the run so far.
// At the end of the walk (final_fitness), in this order:
//   fall_lookback L:    a walk that falls keeps the F it had L s before the fall (0 if it fell
//                       sooner), so the dive of the fall itself earns nothing;
//   fall_scaling:       a walk that falls keeps the share of F of the time it lasted (a lunge
//                       that falls at 2 s of 40 earns a twentieth of its distance);
//   jitter_scale j0:    F times j0 / (j0 + jitter): a gait that vibrates (rides the solver's
//                       noise or a stick-slip cycle) keeps little of its distance;
//   support_penalty:    Paper VI Method 1's second strategy: F times the share of the steps on
//                       which no support end touched the ground;
//   single_support_target σ: F times min(1, single_support / σ): a hop on both feet keeps
//                       single_support / σ of F;
//   alive_bonus b:      plus b times the share of the run the robot stayed up, added last, so
//                       a population that cannot yet step first learns to stand (Paper III's
//                       stages).
// The multiplying terms apply only to a positive F; each is off at 0 (false).

#include <vector>

#include "sim/problems/detail/biped14_walk_measures.hpp"

namespace evo::sim::detail {

/// The fitness terms' settings (see the file comment; swing_time and swing_height define a
/// footstep for step_fitness and the swings measure).
struct CpgBiped14FitnessTerms {
  bool fall_scaling{false};
  double fall_lookback{0.0};  // s
  bool support_penalty{false};
  double step_fitness{0.0};
  double jitter_scale{0.0};
  double alive_bonus{0.0};
  double single_support_target{0.0};
  double heading_penalty{0.0};  // m per rad
  double swing_time{0.1};       // s
  double swing_height{0.01};    // m
};

/// F after a step: the pelvis' progress `x` (forward), `y` (sideways) and the walk so far.
double running_fitness(const CpgBiped14FitnessTerms& terms, double x, double y,
                       const Biped14WalkMeasures& walk);

/// The running F of the last fall_lookback seconds (a ring; allocates at construction only).
class FallLookback {
 public:
  FallLookback(double seconds, double time_step);
  /// The F after step `step` (1, 2, ...).
  void record(long step, double fitness);
  /// The F recorded fall_lookback s before step `steps`, or 0 if the walk is not that long.
  double before(long steps) const;
  /// Whether fall_lookback is on (at least one step).
  bool on() const { return steps_ > 0; }

 private:
  long steps_;
  std::vector<double> recent_;  // steps_ + 1 values
};

/// The F of a walk that ended with running F `fitness` after `time` of `duration` s, fallen or
/// not, with the final terms applied (see the file comment).
double final_fitness(const CpgBiped14FitnessTerms& terms, double fitness, bool fell, double time,
                     double duration, const FallLookback& lookback,
                     const Biped14WalkMeasures& walk);

}  // namespace evo::sim::detail
