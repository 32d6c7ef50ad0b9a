#pragma once
// GaitSchedule: run-time gait modulation of a CPG walker (thesis §5.5.2): when to scale the
// bias (speed), scale the time constants (frequency), stop, go, and switch to another CPG
// network with the bias "slightly reduced" and "gradually increased again towards its
// original value" (thesis Figure 5.7).
//
// Text form (problem option `schedule`, `evo replay --schedule`): events "T ACTION" separated
// by ';' or new lines, T in seconds, non-decreasing:
//   T bias=S   ramp the bias scale to S (hip2 excepted, see Paper6Network::add_bias_scale)
//   T time=S   from T on, every τ_u and τ_v times S (> 1: slower)
//   T stop     ramp the bias to 0: the rhythm dies out and the robot stands
//   T go       ramp the bias back to the level of the last bias= (or the initial level)
//   T switch   change to the second network; the bias drops to switch_bias times the level
//              and is ramped back over switch_ramp seconds
//   T push=FX,FY[,S]  ours (a robustness test, not the thesis's): a horizontal force of FX N
//              forward and FY N to the left (the robot's start frame) on the torso for S
//              seconds (default kDefaultPushSeconds); the bias is left alone
// Ramps are linear over `ramp` seconds from the value at T; an event during a ramp starts
// from where the ramp had got to.
// Thread-safety: immutable after construction; bias() is const.

#include <string>
#include <vector>

namespace evo::algorithms::cpg {

/// One event of a GaitSchedule.
struct GaitEvent {
  enum class Kind { kBias, kTimeScale, kStop, kGo, kSwitch, kPush };
  double time{0.0};
  Kind kind{Kind::kBias};
  double value{0.0};  // kBias, kTimeScale: the new scale; kPush: the forward force (N)
  double lateral{0.0};   // kPush: the force to the left (N)
  double seconds{0.0};   // kPush: how long it lasts
};

/// Ramp lengths and levels of a schedule.
struct GaitScheduleSettings {
  double initial_bias{1.0};
  double ramp{0.5};         // s, bias=, stop and go
  double switch_bias{0.8};  // ours: "slightly reduced" (thesis Figure 5.7)
  double switch_ramp{2.0};  // s, ours
};

/// A parsed schedule; see the file comment.
class GaitSchedule {
 public:
  GaitSchedule() : GaitSchedule(GaitScheduleSettings{}, {}) {}
  /// @pre events sorted by time, settings.ramp > 0, settings.switch_ramp > 0.
  GaitSchedule(const GaitScheduleSettings& settings, std::vector<GaitEvent> events);

  /// Parses the text form. @throws InvalidInput "FIELD: event N ('...'): ..." naming the
  /// event for a bad time, an unknown action, a value out of range or times out of order.
  static GaitSchedule parse(const std::string& text, const GaitScheduleSettings& settings,
                            const std::string& field);

  /// The bias scale at time t (piecewise linear).
  double bias(double t) const;
  const std::vector<GaitEvent>& events() const { return events_; }
  bool has_switch() const;
  /// A short label of an event for plots ("stop", "bias=0.7", ...).
  static std::string label(const GaitEvent& event);

  // Bias range and time-scale range a schedule accepts.
  static constexpr double kMaxBias = 2.0;
  static constexpr double kMinTimeScale = 0.25;
  static constexpr double kMaxTimeScale = 4.0;
  // A push's default length and the largest force and length a schedule accepts.
  static constexpr double kDefaultPushSeconds = 0.1;
  static constexpr double kMaxPushForce = 1000.0;
  static constexpr double kMaxPushSeconds = 10.0;

 private:
  struct Key {
    double time;
    double value;
  };
  double value_at(double t) const;
  void ramp_to(double time, double target, double seconds);

  std::vector<GaitEvent> events_;
  std::vector<Key> keys_;  // (keys) times non-decreasing; constant after the last
};

}  // namespace evo::algorithms::cpg
