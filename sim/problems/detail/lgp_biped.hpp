#pragma once
// The Problem shared by lgp.biped12 (Paper II) and lgp.biped26 (Paper III): linear genetic
// programs run on the virtual register machine (algorithms/lgp/) drive an ODE biped
// (sim/robots/biped.hpp) for one evaluation; the two papers differ in the controller, the
// fitness and the termination rules, all of which are fields of LgpBipedSettings.
//
// Paper II, open loop (Controller::kOpenLoopStates): the program maps the current target
// joint state to the next one. Before a move the io and calculation registers hold the
// current target state (one register per DOF); after the program the calculation
// registers are the next target state, which the joints approach in servo-target mode. A
// move ends when every joint is within move_tolerance of its target or after
// move_max_steps steps (our choice: the paper says only "one program run = one move").
// Fitness (eq. 1): W (1 - h_start / h_stop) + d_left + d_right, h the head height, d a foot's
// displacement along the forward axis (signed: backward movement is punished).
// State units: Paper II's registers are "a register state vector of k integers", the
// robot's servo target positions, which the thesis gives as integers in [0, 255]. With
// servo_units the registers hold such set values: the start pose is every joint at
// servo_zero, the program's final calculation registers are rounded to integers and
// clamped to the set values within the joint's limits, and set value s means the angle
// (s - servo_zero) servo_rad_per_unit. Without it they hold the target angles in rad
// (start pose 0, clamped to the limits, not rounded).
//
// Paper III, closed loop (Controller::kClosedLoopSignum): every control_interval (eta)
// steps the joint angles are loaded into the io and the calculation registers and the
// sensors (head IMU 3 accelerations + 3 angular rates, the 3-axis accelerometer of each
// foot, SI units) into the sensor registers; the modified signum xi (kappa) of each final
// calculation register sets its DOF's motor direction (-1, 0, +1 times the preset speed).
// With dual controllers the genome's program 0 (B1) runs until dual_switch_time, program 1
// (B2) after. Fitness (eq. 2): F = sum over steps of (r_R + r_L) . y, the feet's positions
// on the forward axis; optionally times the footstep penalty 1 / sqrt(s) (eq. 6; s = the
// left plus right footsteps, at least 1). Termination: time, a fall, the energy budget E_i
// (sum |M| |dphi| in J; 0 = none) and the slow-progress rule eq. 5
// ((F(i) + i_c) / t_i < (F_c + i_c) / i_c, t_i the step count).
//
// Both: deterministic, and the same for every seed (the papers evaluate every individual
// under identical conditions), so a replay reproduces the run's fitness exactly.
// Non-finite program outputs drive no motor (direction 0 / target kept); a physics
// blow-up ends the evaluation with fitness 0 and the measure blown_up = 1; a genome that
// does not decode (register or op out of range) is rejected with InvalidInput naming it.
// Measures: distance (m, the feet's midpoint along the forward axis), speed (m/s),
// max_speed (m/s, the best distance covered in any 5 s window / 5 s), fell, time, energy (J),
// steps_left, steps_right, effective_length (instructions run per control step), end
// (1 time, 2 fall, 3 energy, 4 slow progress, 5 blow-up), program_runs (Paper II: moves).

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "algorithms/lgp/vrm.hpp"
#include "algorithms/problem.hpp"
#include "sim/gait_recording.hpp"
#include "sim/robots/articulated_model.hpp"
#include "sim/problems/params/lgp.pb.h"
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

/// Why an evaluation ended (the `end` measure).
enum class LgpBipedEnd { kTime = 1, kFall = 2, kEnergy = 3, kSlowProgress = 4, kBlowUp = 5, kCoast = 6, kStall = 7, kRest = 8, kHeading = 9 };

/// An LGP biped problem; immutable once built, evaluate() is thread-safe.
class LgpBipedProblem final : public algorithms::Problem {
 public:
  /// @throws InvalidInput if the model's DOFs do not match the schema's io registers.
  LgpBipedProblem(std::string name, LgpBipedSettings settings);

  std::string name() const override { return name_; }
  /// Paper III: every individual is evaluated under identical conditions.
  bool seed_independent() const override { return true; }
  /// The genome's effective programs (lgp::effective_genome): every register is loaded
  /// before each program run, so genomes with the same effective programs evaluate alike.
  bool canonical(const proto::Genome& genome, proto::Genome& out) const override;
  proto::GenomeSchema schema() const override;
  algorithms::Evaluation evaluate(const proto::Genome& genome, std::uint64_t seed) const override;
  /// Writes <stem>.csv (per-step samples), <stem>.svg (stick figures and feet heights) and
  /// <stem>.json (fitness and measures).
  bool write_replay(const proto::Genome& genome, std::uint64_t seed,
                    const std::filesystem::path& out_dir, const std::string& stem) const override;

  /// Runs `genome` (and its push trials), recording the plain run into `recording` when it
  /// is not null.
  algorithms::Evaluation run(const proto::Genome& genome, std::uint64_t seed,
                             GaitRecording* recording) const;
  const LgpBipedSettings& settings() const { return settings_; }

 private:
  std::string name_;
  LgpBipedSettings settings_;
  algorithms::lgp::Vrm vrm_;
  std::vector<std::uint32_t> outputs_;  // the calculation registers
  // mirror: each DOF's partner across the sagittal plane (itself if unpaired), the sign that
  // maps an angle of the partner onto it, and whether it is a right DOF (takes the mirrored run).
  std::vector<std::size_t> mirror_dof_;
  std::vector<double> mirror_sign_;
  std::vector<char> mirror_right_;
  // start_angles: sets Paper II's `state` and the servo `targets` (num_dofs each) to the
  // start pose and steps `data` until the servos have held it for settle_time, then rebases
  // the start there. False if the robot fell or blew up on the way.
  bool take_start_pose(BipedData& data, std::vector<double>& state, std::vector<double>& targets) const;
  // mirror: fills mirror_dof_, mirror_sign_ and mirror_right_ from the model.
  // @throws InvalidInput naming the param if the model has no mirror symmetry.
  void build_mirror();
  // The step before which push trial k (1..push_trials) pushes the torso.
  long push_step(int push) const;
  // One simulation of the decoded `programs` (effective: introns removed); `push` 0 is the
  // plain run, k > 0 push trial k (LgpBipedSettings::push_trials).
  algorithms::Evaluation run_trial(const std::vector<algorithms::lgp::Program>& programs,
                                   const std::vector<algorithms::lgp::Program>& effective, int push,
                                   GaitRecording* recording) const;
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

/// Reads the parameters both problems share (model option, time_step, max_time, the
/// optional set-ups) into `settings`. @throws InvalidInput naming the parameter.
/// The parameter groups both LGP bipeds take (sim/problems/params/lgp.proto).
struct LgpBipedGroups {
  std::string path;   // "problem.lgp_biped26", for errors
  std::string model;  // the model file
  const proto::Physics& physics;
  const proto::Servos& servos;
  const proto::Joints& joints;
  const proto::StopRules& stop;
  const proto::Pushes& pushes;
  const proto::LgpLengths& lengths;
  const proto::StartPose& start_pose;
  const proto::LgpSetup& setup;
  double step_share;
};

/// The groups of either LGP biped's parameter message.
template <class Params>
LgpBipedGroups lgp_biped_groups(const Params& params, std::string path) {
  return {std::move(path), params.model(), params.physics(), params.servos(), params.joints(),
          params.stop(), params.pushes(), params.lengths(), params.start_pose(), params.setup(),
          params.step_share()};
}

/// Reads the groups into `settings`: the model, world, servos, held and welded joints, stop
/// rules, pushes, start pose and program lengths. @throws InvalidInput naming the field.
void read_common_lgp_biped_params(const LgpBipedGroups& groups, LgpBipedSettings& settings);

}  // namespace evo::sim::detail
