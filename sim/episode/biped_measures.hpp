#pragma once
// BipedEpisodeMeasures: what one episode of an articulated biped (BipedData) measures step by
// step and reports at its end, measured from the episode's start pose:
//   progress   each step the feet's forward displacements from the start, d_left + d_right
//              (feet_travel), summed over the steps (progress_sum: Paper III's eq. 2 sum and
//              eq. 5's F(i)); the feet midpoint (half of it) over a sliding 5 s window
//              (ProgressWindow: max_speed, a stall rule);
//   gait       footsteps and swing travel (Footsteps), joint jitter (JointJitter), the path
//              coasted while rigid (CoastMeter, 0.5 s windows);
//   direction  the torso's turn from its start heading, the feet midpoint's lateral travel.
// The stop rules (sim/episode/stop_rules.hpp) read it after every step (sample()); write()
// gives the measures at the end. Allocates at construction only.
//
// Use: BipedEpisodeMeasures measures(model, data, min_swing_time) in the start pose; after
// every physics step measures.after_step(data); at the end measures.write(data, time, m).
#include <map>
#include <string>

#include "sim/episode/stop_rules.hpp"
#include "sim/robots/biped.hpp"
#include "sim/robots/gait_measures.hpp"

namespace evo::sim {

/// The window of the max_speed measure and the stall rule.
inline constexpr double kProgressWindow = 5.0;  // s

class BipedEpisodeMeasures {
 public:
  /// `data` in the episode's start pose, before its first step; a footstep is a foot off the
  /// floor for at least `min_swing_time` s (Footsteps, no rise needed).
  BipedEpisodeMeasures(const ArticulatedModel& model, const BipedData& data, double min_swing_time);

  /// After every physics step (not after one that blew up).
  void after_step(const BipedData& data);

  /// A foot's displacement along the forward axis since the start, m (signed).
  double displacement(const BipedData& data, Side side) const;
  /// d_left + d_right now, m.
  double feet_travel(const BipedData& data) const;
  /// feet_travel summed over the steps so far, m.
  double progress_sum() const { return progress_sum_; }
  /// The share of feet_travel made in counted swings, in [0, 1]; 1 if the feet did not move
  /// forward (a slide along the floor has share 0).
  double swing_share(const BipedData& data) const;
  /// The torso's turn from its start heading, rad, positive to the left.
  double heading_turn(const BipedData& data) const;
  const Footsteps& footsteps() const { return footsteps_; }

  /// What `rules` read after the step that made `steps` steps: fallen and energy from
  /// `data`, the rest from these measures; heading_turn and at_rest (the return of the
  /// callable `at_rest()`, e.g. the controller at a fixed point and biped_at_rest) only when
  /// the rules read them.
  template <class AtRest>
  EpisodeSample sample(const BipedData& data, long steps, const StopRules& rules, AtRest at_rest) const {
    EpisodeSample s;
    s.steps = steps;
    s.fallen = data.fallen();
    s.energy = data.total_energy();
    s.progress_sum = progress_sum_;
    s.coasted = coasted_;
    s.window_progress = window_.progress();
    s.window_full = window_.full();
    if (rules.reads_heading()) s.heading_turn = heading_turn(data);
    if (rules.reads_rest()) s.at_rest = at_rest();
    return s;
  }

  /// The measures at the end, `time` s after the start: distance (m, the feet midpoint along
  /// the forward axis), speed and max_speed (m/s; max_speed the best kProgressWindow window's
  /// progress over its length, or over `time` if shorter), fell, energy (J), steps_left,
  /// steps_right, jitter (rad/step), swing_travel, coast_travel (m), swing_share,
  /// head_height, head_height_start (m), heading (degrees, positive to the left), lateral
  /// (m, the feet midpoint's travel to the left of the forward axis).
  void write(const BipedData& data, double time, std::map<std::string, double>& m) const;

 private:
  const ArticulatedModel* model_;
  double time_step_;
  std::array<double, 2> foot_start_;  // forward coordinates, left and right
  Vec3 midpoint_start_;
  double heading_start_;
  double progress_sum_{0.0};
  double coasted_{0.0};  // the last step's CoastMeter::update
  ProgressWindow window_;
  CoastMeter coast_;
  Footsteps footsteps_;
  JointJitter jitter_;
};

/// Every joint slower than `joint_rate` rad/s and every link than `link_speed` m/s.
bool biped_at_rest(const ArticulatedModel& model, const BipedData& data, double link_speed, double joint_rate);

}  // namespace evo::sim
