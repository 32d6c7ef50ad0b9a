#pragma once
// What kind of gait a run was, measured step by step: Footsteps, JointJitter, CoastMeter and
// ProgressWindow.
//
// Footsteps: the landings of a biped's feet and how far forward the feet travelled in their
// swings. A swing is a foot off the floor for at least min_swing_time s that, if min_rise > 0,
// rose at least min_rise m above its rest height; it counts as a footstep when the foot lands,
// and its forward displacement from lift-off to touch-down adds to swing_travel(). A foot that
// slides along the floor takes no footsteps and travels nothing in swings.
//
// Use: Footsteps steps(0.1, 0.01, {rest_left, rest_right}); after every physics step
// steps.update(Side::kLeft, on_floor, forward, height, time) for each foot.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <span>
#include <vector>

#include "sim/robots/articulated_model.hpp"

namespace evo::sim {

class Footsteps {
 public:
  /// Both feet start on the floor at rest heights `rest_height` (left, right), m.
  Footsteps(double min_swing_time, double min_rise, std::array<double, 2> rest_height = {0.0, 0.0})
      : min_swing_time_(min_swing_time), min_rise_(min_rise), rest_height_(rest_height) {}

  /// One sample of a foot: its touch sensor, forward coordinate and height (m), the time (s).
  void update(Side side, bool on_floor, double forward, double height, double time) {
    const auto s = static_cast<std::size_t>(side);
    Foot& f = feet_[s];
    if (!on_floor) {
      if (f.on_floor) {
        f.lifted_at = time;
        f.lift_forward = forward;
        f.peak = height;
      }
      f.peak = std::max(f.peak, height);
    } else if (!f.on_floor && time - f.lifted_at >= min_swing_time_ &&
               (min_rise_ <= 0.0 || f.peak - rest_height_[s] >= min_rise_)) {
      ++steps_[s];
      travel_ += forward - f.lift_forward;
    }
    f.on_floor = on_floor;
  }

  /// Footsteps of one foot, and of both.
  int steps(Side side) const { return steps_[static_cast<std::size_t>(side)]; }
  int steps() const { return steps_[0] + steps_[1]; }
  /// Both feet's forward displacement over their counted swings, m.
  double swing_travel() const { return travel_; }

 private:
  struct Foot {
    bool on_floor{true};
    double lifted_at{0.0}, lift_forward{0.0}, peak{0.0};
  };
  double min_swing_time_, min_rise_;
  std::array<double, 2> rest_height_;
  std::array<Foot, 2> feet_{};
  std::array<int, 2> steps_{0, 0};
  double travel_{0.0};
};

/// The mean |second difference| of the joint angles per step over every DOF (rad): a smooth
/// 1 Hz swing of 0.5 rad at 5 ms steps gives 5e-4; QuickStep's unconverged solution and
/// vibrating gaits give many times that (docs/papers/cpg.md, the solver noise). Allocates at
/// construction only.
class JointJitter {
 public:
  /// `start`: the joint angles before the first step.
  explicit JointJitter(std::span<const double> start)
      : last_angle_(start.begin(), start.end()), last_change_(start.size(), 0.0) {}

  /// The joint angles after a step.
  void update(std::span<const double> angles) {
    for (std::size_t d = 0; d < last_angle_.size(); ++d) {
      const double change = angles[d] - last_angle_[d];
      if (steps_ > 0) sum_ += std::abs(change - last_change_[d]);
      last_change_[d] = change;
      last_angle_[d] = angles[d];
    }
    ++steps_;
  }

  /// rad per step; 0 before two steps.
  double mean() const {
    return steps_ > 1 && !last_angle_.empty()
               ? sum_ / (static_cast<double>(steps_ - 1) * static_cast<double>(last_angle_.size()))
               : 0.0;
  }

 private:
  std::vector<double> last_angle_, last_change_;
  double sum_{0.0};
  long steps_{0};
};

/// CoastMeter's defaults for the bipeds: 0.5 s windows, rigid below 1 mrad of joint motion.
inline constexpr double kCoastWindow = 0.5;        // s
inline constexpr double kCoastJointMotion = 1e-3;  // rad, summed over the DOFs in a window

/// The path the feet travel while the robot is rigid: over consecutive windows of
/// `window_steps` steps, the feet midpoint's path (in the floor plane) in every window in
/// which the joints turned by less than `still_motion` rad in all (summed |change| over the
/// DOFs and steps). A gait that walks coasts 0; a rigid robot that spins or slides on its
/// feet (stalled motors, ODE's contact and joint error corrections putting energy in:
/// docs/papers/lgp-bipeds.md, the spin artefact) coasts the distance it travels. Allocates at
/// construction only.
class CoastMeter {
 public:
  /// An empty meter (no travel, one-step windows), for a saved walk state to be assigned to.
  CoastMeter() = default;
  /// `angles`, `feet`: the joint angles and the feet midpoint (x, y, z) before the first step.
  CoastMeter(long window_steps, double still_motion, std::span<const double> angles, const Vec3& feet)
      : window_steps_(std::max<long>(1, window_steps)),
        still_motion_(still_motion),
        last_angle_(angles.begin(), angles.end()),
        last_feet_(feet) {}

  /// The joint angles and feet midpoint after a step. Returns the path of the window this
  /// step closed if the robot was rigid in it (it adds to travel()), else 0.
  double update(std::span<const double> angles, const Vec3& feet) {
    path_ += std::hypot(feet[0] - last_feet_[0], feet[1] - last_feet_[1]);
    last_feet_ = feet;
    for (std::size_t d = 0; d < last_angle_.size(); ++d) {
      motion_ += std::abs(angles[d] - last_angle_[d]);
      last_angle_[d] = angles[d];
    }
    double coasted = 0.0;
    if (++steps_ % window_steps_ == 0) {
      if (motion_ < still_motion_) coasted = path_;
      travel_ += coasted;
      path_ = 0.0;
      motion_ = 0.0;
    }
    return coasted;
  }

  /// The feet midpoint's path over the rigid windows so far, m.
  double travel() const { return travel_; }

 private:
  long window_steps_{1};
  double still_motion_{0.0};
  std::vector<double> last_angle_;
  Vec3 last_feet_{};
  double path_{0.0}, motion_{0.0}, travel_{0.0};
  long steps_{0};
};

/// The progress of a position (m, measured from the episode's start) over a sliding window of
/// the last `window_steps` samples: the position now minus the one `window_steps` samples ago,
/// or minus the start (0) while fewer have been taken. best() is the largest progress of any
/// window (at least 0), e.g. the max_speed of a gait times the window's length; a stall rule
/// reads progress() once full(). Allocates at construction only.
class ProgressWindow {
 public:
  /// An empty window of one step, for a saved state to be assigned to.
  ProgressWindow() = default;
  explicit ProgressWindow(long window_steps)
      : ring_(static_cast<std::size_t>(std::max<long>(1, window_steps)), 0.0) {}

  /// The position after a step. Returns progress().
  double update(double position) {
    const auto window = static_cast<long>(ring_.size());
    double& then = ring_[static_cast<std::size_t>(samples_ % window)];
    progress_ = position - (samples_ >= window ? then : 0.0);
    best_ = std::max(best_, progress_);
    then = position;
    ++samples_;
    return progress_;
  }

  /// The progress over the last window (since the start until it is full), m.
  double progress() const { return progress_; }
  /// The largest progress() so far, m; 0 before any or if none was positive.
  double best() const { return best_; }
  /// At least `window_steps` samples taken: progress() spans a whole window.
  bool full() const { return samples_ >= static_cast<long>(ring_.size()); }

 private:
  std::vector<double> ring_ = std::vector<double>(1, 0.0);  // the positions of the last window
  long samples_{0};
  double progress_{0.0}, best_{0.0};
};

}  // namespace evo::sim
