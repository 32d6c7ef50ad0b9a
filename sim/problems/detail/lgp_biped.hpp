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
// (EpisodeEnd: 1 time, 2 fall, 3 energy, 4 slow progress, 5 blow-up, 6 coast, 7 stall, 8 rest,
// 9 heading), program_runs (Paper II: moves); the rest in BipedEpisodeMeasures.
//
// An episode is a composition of parts (LgpBipedProblem::run_trial): the world and robot
// with the start pose, the controller (lgp_controller.hpp: lgp_open_loop.hpp for Paper II,
// lgp_closed_loop.hpp for Paper III), the stop rules (sim/episode/stop_rules.hpp), the
// measures (sim/episode/biped_measures.hpp), the fitness (eq. 1 or eq. 2) and the recorder.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "algorithms/lgp/vrm.hpp"
#include "algorithms/problem.hpp"
#include "sim/episode/biped_measures.hpp"
#include "sim/episode/stop_rules.hpp"
#include "sim/gait_recording.hpp"
#include "sim/problems/detail/lgp_biped_settings.hpp"
#include "sim/problems/detail/lgp_closed_loop.hpp"
#include "sim/problems/params/lgp.pb.h"
#include "sim/robots/biped.hpp"

namespace evo::sim::detail {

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
  SagittalMirror mirror_;  // mirror only
  StopRules stop_rules_;   // a copy runs each episode
  // start_angles: sets Paper II's `state` and the servo `targets` (num_dofs each) to the
  // start pose and steps `data` until the servos have held it for settle_time, then rebases
  // the start there. False if the robot fell or blew up on the way.
  bool take_start_pose(BipedData& data, std::vector<double>& state, std::vector<double>& targets) const;
  // The step before which push trial k (1..push_trials) pushes the torso.
  long push_step(int push) const;
  // One episode of the decoded `programs` (effective: introns removed); `push` 0 is the
  // plain run, k > 0 push trial k (LgpBipedSettings::push_trials).
  algorithms::Evaluation run_trial(const std::vector<algorithms::lgp::Program>& programs,
                                   const std::vector<algorithms::lgp::Program>& effective, int push,
                                   GaitRecording* recording) const;
  // The fitness of an episode that did not blow up: eq. 2 (closed loop) or eq. 1 (open
  // loop), with the step_share factor and the footstep penalty.
  double fitness(const BipedEpisodeMeasures& measures, const BipedData& data) const;
};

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
