#pragma once
// Servo gaits (Papers I and VII): a robot whose joints are position-controlled servos driven
// by a cyclic sequence of states of integer set values.
//
// ServoMapping: servo set value -> DOF target angle, angle = sign (s - zero) rad_per_unit,
// one entry per servo (a servo drives one DOF of an ArticulatedModel).
// GaitPlayback: plays a GaitGenome as a real servo controller board does (Paper VII's RCB-1):
// first a fixed start step, a transition from the start pose (every servo at its zero)
// to state 1 over start_step_time; then the states cyclically 2, ..., N, 1, 2, ...; the
// transition from state k to the next lasts ramp_base + ramp_step R_k (Paper VII: "the
// speed of the transition from the current state to the next one"), during which the set
// values move linearly from state k's to the next state's. The servos follow the set values with
// their own speed and torque limits (BipedData's servo-target mode). Playback ends when
// max_states states (Paper VII: 100, the board's limit) have been executed. A second
// constructor times each state on its own (Paper I's board: per state a transition time into
// it and a delay held at it; GaitStateTiming). The schedule is built once in the
// constructor; set_values_at allocates nothing.

#include <algorithm>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "proto/evo.pb.h"
#include "sim/robots/articulated_model.hpp"

namespace evo::sim {

/// One servo's set value -> angle map: angle = sign (value - zero) rad_per_unit on `dof`.
struct ServoChannel {
  int dof{-1};
  double zero{0.0};
  double sign{1.0};
  double rad_per_unit{0.0};
};

/// Set value -> target angle of every servo of a robot (see the file comment).
struct ServoMapping {
  std::vector<ServoChannel> channels;  // (servos)

  std::size_t servos() const { return channels.size(); }
  /// The set value at which `servo`'s DOF angle is `angle` (rad), not rounded.
  double set_value(std::size_t servo, double angle) const;
  /// Writes the target angle of every DOF (num_dofs) for `set_values` (servos); DOFs no
  /// servo drives get NaN (hold). @pre sizes as said.
  void angles(std::span<const double> set_values, std::span<double> targets) const;
};

/// Builds a mapping from (dof name, zero, sign) triples of `model`.
/// @throws InvalidInput naming the DOF if the model has no such DOF.
struct ServoSpec {
  const char* dof;
  int zero;
  int sign;
};
ServoMapping make_servo_mapping(const ArticulatedModel& model, std::span<const ServoSpec> specs,
                                double degrees_per_unit);

/// Timing of a GaitPlayback.
struct GaitTiming {
  double ramp_base{0.1};        // s, transition time at R = 0
  double ramp_step{0.07};       // s per unit of R
  double start_step_time{1.0};  // s, the fixed start step into state 1
  int max_states{100};          // executed gait states (the start step not counted)
};

/// Paper I's timing of one state: the transition into it lasts `transition` s, then the
/// set values stay at it for `hold` s before the next transition begins.
struct GaitStateTiming {
  double transition{0.0};
  double hold{0.0};
};

/// A GaitGenome's schedule of set values over time (see the file comment).
class GaitPlayback {
 public:
  /// Paper VII's playback: the transition from state k takes ramp_base + ramp_step R_k.
  /// @pre `gait` has states with `mapping.servos()` set values each (validated).
  GaitPlayback(const proto::GaitGenome& gait, const ServoMapping& mapping,
               const GaitTiming& timing);
  /// Paper I's playback: the start step into state 1 (timing.start_step_time), state 1's hold,
  /// then for k = 1 .. timing.max_states the transition into state k mod N and its hold
  /// (`per_state`, one per state; the ramps and timing.ramp_* are not used).
  /// @pre as above, per_state.size() == states, every time >= 0.
  GaitPlayback(const proto::GaitGenome& gait, const ServoMapping& mapping,
               const GaitTiming& timing, std::span<const GaitStateTiming> per_state);

  /// Set values at time `t` (s since the start) into `out` (servos). Returns false once
  /// playback has ended (out then holds the last state). Calls must have non-decreasing t.
  bool set_values_at(double t, std::span<double> out);
  /// Gait transitions begun by the last call (0 during the start step).
  int executed_states() const {
    return transitions_[static_cast<std::size_t>(
        std::min(segment_, static_cast<int>(ends_.size()) - 1))];
  }
  /// Time at which the last state's transition (or hold) ends, s.
  double end_time() const { return ends_.back(); }
  /// Time at which the first cycle ends: every state's set values and timing have been
  /// played by then (the transition back into state 1 and, Paper I, its hold), s. Two
  /// different gaits' schedules part before it.
  double cycle_end() const;

 private:
  void load_rows(const proto::GaitGenome& gait, const ServoMapping& mapping);
  void add_segment(std::size_t from, std::size_t to, double end, int transitions);

  std::size_t servos_{0};
  int states_{0};
  std::vector<double> values_;  // (states + 1) x servos: row 0 the start pose, row i state i-1
  // Segments: segment 0 is the start step; a hold is a segment with from == to.
  std::vector<double> ends_;           // (segments) end time, s
  std::vector<std::size_t> from_row_;  // (segments) row of values_ at the segment's start
  std::vector<std::size_t> to_row_;    // (segments) row at its end
  std::vector<int> transitions_;       // (segments) gait transitions begun by this segment
  int segment_{0};
};

}  // namespace evo::sim
