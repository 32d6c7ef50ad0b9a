#pragma once
// LgpBipedSettings: everything fixed about one lgp.biped12 (Paper II) or lgp.biped26 (Paper
// III) job, read from its parameters (lgp_biped.hpp read_common_lgp_biped_params and the two
// problems' registrations), and the open-loop state map next_open_loop_state that both the
// start pose and Paper II's controller use. What the fields mean for the two controllers:
// lgp_biped.hpp.

#include <cstddef>
#include <vector>

#include "proto/evo.pb.h"
#include "sim/robots/articulated_model.hpp"
#include "sim/robots/biped.hpp"

namespace evo::sim::detail {

/// How a program drives the robot.
enum class LgpController {
  kOpenLoopStates,    // Paper II
  kClosedLoopSignum,  // Paper III
};

/// Everything fixed about one lgp.biped* job.
struct LgpBipedSettings {
  ArticulatedModel model;
  WorldConfig world;
  BipedOptions options;
  proto::LgpSchema schema;
  LgpController controller{LgpController::kClosedLoopSignum};
  double max_time{36.0};        // s
  // Paper III.
  int control_interval{5};      // eta, steps between motor updates
  double kappa{0.12};           // signum dead zone
  /// Paper III loads the joint angles into the calculation registers too, so a joint whose
  /// register the program leaves alone keeps moving away from 0 once past kappa; false
  /// starts them at 0 instead (such a joint holds). Not the paper's: a diagnostic.
  bool calculation_angles{true};
  double dual_switch_time{3.0};  // s, used when schema.programs() == 2
  double energy_budget{1280.0};  // J, 0 = none
  bool slow_progress{true};
  double slow_fc{20.0};
  double slow_ic{1000.0};
  bool footstep_penalty{false};
  // Paper II.
  double weight_w{10.0};
  double move_tolerance{0.02};  // rad
  int move_max_steps{63};
  /// Ours (param synchronised_moves): a move's targets travel from the last state to the
  /// next together, each joint at the speed that makes them all arrive when the joint with
  /// the farthest way at its preset speed does (a keyframe servo controller's move), instead
  /// of every servo running at its own full speed to its target.
  bool synchronised_moves{false};
  /// Ours (param rest_stop, Paper II only): end the evaluation (end 8) once the program's
  /// state map has reached a fixed point and the robot has been at rest for kRestWindow (every
  /// link slower than 1 mm/s, every joint than 0.01 rad/s): nothing moves after that, so eq. 1
  /// is what it would be at the end, to within the solver's drift, for a fraction of the steps.
  bool rest_stop{false};
  /// Paper II's state registers: false = target angles in rad (the start pose all 0); true
  /// = servo set values (integers, the start pose at servo_zero; see the file comment).
  bool servo_units{false};
  double servo_zero{128.0};           // set value of angle 0
  double servo_min_value{0.0};        // set values are integers in [servo_min_value,
  double servo_max_value{255.0};      // servo_max_value]
  double servo_rad_per_unit{0.0};     // rad per set-value unit
  // Footsteps: a foot that leaves the floor for at least this long and lands again.
  double min_swing_time{0.05};  // s
  /// Ours, in [0, 1]: the distance part of the fitness (eq. 2's sum, eq. 1's d_left +
  /// d_right) times 1 - s + s q, q the share of the feet's forward travel made in swings
  /// (measure swing_share), so at 1 a foot sliding along the floor earns nothing.
  double step_share{0.0};
  /// Ours: end the evaluation (end 6) when the feet travel more than kCoastStopPath in a
  /// window of kCoastWindow in which the joints hardly turned (measure coast_travel): a
  /// rigid robot cannot travel on its own; such motion is the contact solution's artefact
  /// (docs/papers/lgp-bipeds.md).
  bool coast_stop{false};
  /// Ours, m (0 = off): end the evaluation (end 7) when the feet midpoint advanced less than
  /// this over the last 5 s (the max_speed window), so a gait that stops walking stops
  /// earning; eq. 5 lets a robot stand with its feet ahead to the end.
  double stall_progress{0.0};
  /// Ours, degrees (0 = off): end the evaluation (end 9) once the torso has turned more than
  /// this from its start heading (measure heading), so a gait that walks in a curve stops
  /// earning before it faces sideways; eq. 2 only counts the forward axis, and a turning
  /// walk's legs end up crossing.
  double heading_stop{0.0};
  /// Ours (param mirror, Paper III's closed loop only): a controller symmetric by
  /// construction. The program runs twice per control step, on the inputs as they are and on
  /// their mirror image across the robot's sagittal plane (left and right DOFs and foot
  /// sensors swapped, roll and yaw angles and the lateral components negated); the left DOFs
  /// and the unpaired ones take the first run's outputs, each right DOF the second run's
  /// output for its left partner (sign-corrected). Needs forward +x and DOFs named left_/right_.
  bool mirror{false};
  /// (num_dofs) 1: the program drives this DOF; 0: it holds its start angle (option
  /// active_joints, ours: a stage of Paper III's walkers "activated the hip joints
  /// primarily"). Empty: every DOF is driven.
  std::vector<char> active_dofs;
  /// Whether the program drives DOF `dof` (active_dofs).
  bool drives(std::size_t dof) const { return active_dofs.empty() || active_dofs[dof] != 0; }
  /// (num_dofs) rad (option start_pose, ours): the pose the servos take, over settle_time,
  /// before the evaluation starts from it; the fall rule, the energy, the distances and eq. 1's
  /// h_start are measured from that pose. Empty: the model's pose (every angle 0).
  std::vector<double> start_angles;
  double settle_time{2.0};  // s: the pose is reached evenly over its first half
  /// Ours (params push_trials K and push_impulse J, N s; 0 = off): the fitness is the mean
  /// of the plain run and K more in which the torso link gets one horizontal push of J, trial
  /// k (1..K) at max_time k / (K + 1) into the evaluation, to the robot's left, right, front
  /// and back in turn, so selection favours gaits that recover from a push. Deterministic
  /// like every evaluation. The measures are the plain run's, plus push_worst (the lowest
  /// trial fitness), push_falls (pushed trials that fell) and plain_fitness.
  int push_trials{0};
  double push_impulse{0.0};
};

/// Paper II: a DOF's next state (register units) and target angle (rad) from the program's
/// output x for it; a non-finite x keeps `state` and `target`. Radians: x clamped to the
/// DOF's limits, both. Servo units: x clamped to the integer set values within the limits
/// (and within [0, servo_max_value]) and rounded; the target is its angle.
struct OpenLoopState {
  double state;
  double target;
};
OpenLoopState next_open_loop_state(const LgpBipedSettings& settings, std::size_t dof, double x,
                                   double state, double target);

}  // namespace evo::sim::detail
