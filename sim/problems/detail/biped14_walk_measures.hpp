#pragma once
// What a biped14 walk did, accumulated after every physics step (cpg.biped14's measures):
// the pelvis' progress in the start frame (x forward, y to the left), the shares of steps on
// the posture support, on one foot (single_support) and on none (airborne), the feet's
// highest lift (foot_lift, m), the footsteps and their swing travel (Footsteps), the joints'
// jitter (JointJitter), the coasting travel (CoastMeter) and the heading. The pelvis yaws
// with every stride (hip3 held, it spans the staggered feet), so the heading is a running
// mean over about a second of the unit vector of the pelvis' yaw (rad about the vertical,
// positive to the left); heading_mean_abs is the mean of its magnitude over the steps.
// sim/robots/gait_measures.hpp has the step-by-step meters reused here.

#include <array>

#include "algorithms/problem.hpp"
#include "sim/robots/articulated_model.hpp"
#include "sim/robots/biped14.hpp"
#include "sim/robots/gait_measures.hpp"

namespace evo::sim::detail {

/// The measures of one walk (see the file comment). The model must outlive it.
class Biped14WalkMeasures {
 public:
  /// Starts from `robot` before its first step; `time_step`: the world's (s); a swing is at
  /// least `swing_time` s off the floor and `swing_height` m up (Footsteps).
  Biped14WalkMeasures(const ArticulatedModel& model, const Biped14& robot, double time_step,
                      double swing_time, double swing_height);

  /// After every physics step.
  void update(const Biped14& robot);

  /// The pelvis' displacement from its start: `x` forward, `y` to the left (m).
  void progress(const Biped14& robot, double& x, double& y) const;
  /// Steps measured so far.
  long steps() const { return steps_; }
  /// The running-mean heading (rad; 0 before the first step).
  double heading() const;
  /// The sum over the steps of |heading()|.
  double heading_sum() const { return heading_sum_; }
  /// The feet's forward travel in their counted swings (m).
  double swing_travel() const { return swings_.swing_travel(); }
  /// The share of the steps with a support end on the ground (0 before the first step).
  double on_support() const;
  /// The share of the steps with exactly one foot on the ground (0 before the first step).
  double single_support() const;
  /// The joints' mean |second difference| (rad per step).
  double jitter() const { return jitter_.mean(); }

  /// Sets measures on_support, single_support, airborne, foot_lift, jitter, coast_travel,
  /// swings, swing_travel, heading and heading_mean_abs of `e`.
  void write(algorithms::Evaluation& e) const;
  /// The measures a walk cut short (a diverged network, a blow-up) reports as 0: jitter,
  /// coast_travel, swings, swing_travel, heading, heading_mean_abs.
  static void write_unmeasured(algorithms::Evaluation& e);

 private:
  // Radians the pelvis' forward axis has turned about the vertical from the model's forward
  // direction, in (-pi, pi]; positive to the left.
  double yaw(const Biped14& robot) const;

  const ArticulatedModel& model_;
  int pelvis_;
  double x0_, y0_;
  Vec3 pelvis_forward_{};             // the model's forward direction in the pelvis' start frame
  std::array<double, 2> foot_start_;  // the feet's heights at the start (left, right)
  Footsteps swings_;
  JointJitter jitter_;
  CoastMeter coast_;
  long steps_{0}, steps_on_support_{0}, steps_single_{0}, steps_airborne_{0};
  double foot_lift_{0.0};
  double heading_cos_{1.0}, heading_sin_{0.0}, heading_sum_{0.0};
  double heading_weight_;  // the running mean's weight per step
};

}  // namespace evo::sim::detail
