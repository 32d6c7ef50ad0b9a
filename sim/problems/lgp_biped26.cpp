// lgp.biped26: Paper III's closed-loop LGP controller for the 26-DOF biped (SPEC §5).
// A 22-body biped (models/biped26_adult.model; the child proportions in
// models/biped26_child.model) is driven by a linear genetic program on a VRM of 67
// registers: r0-r25 io and r26-r51 calculation (both loaded with the joint angles every
// control step), r52-r54 the constants 0.001, 0.01, 0.1, r55-r66 the sensors (head IMU:
// 3 accelerations, 3 angular rates; a 3-axis accelerometer in each foot). The modified
// signum (kappa 0.12) of each calculation register picks its motor's direction. Fitness
// eq. 2: the sum over the 4000 steps (36 s) of both feet's forward displacements.
// Termination: time, a fall, the energy budget E_i, the slow-progress rule eq. 5.
//
// Parameters (paper defaults; ours where the paper gives none):
//   time_step 0.009 s (4000 steps = 36 s), max_time 36 s, eta 5 steps (ours: the paper
//   does not give eta; 45 ms, about 22 motor updates a second), kappa 0.12,
//   energy_budget 128 (E_i; 0 = none) in units of energy_unit = 10 J (ours: the paper's
//   robot and its torques are not ours; see docs/papers/lgp-bipeds.md), slow_progress 1 (F_c 20,
//   i_c 1000),
//   footstep_penalty 0 (eq. 6 when 1), dual 0 (1: programs B1 for the first
//   dual_switch_time = 3 s, B2 after), sensors 1 (0: no sensor registers),
//   initial_length_mean 128 in [32, 512], max_length 1024, obstacle_height_fraction 0,
//   lift_spring_constant 0 N/m, min_swing_time 0.05 s, quick_step_iterations 20,
//   motor_speed_scale 1 (multiplies the model file's preset joint speeds),
//   calculation_angles 1 (the paper: the calculation registers start each control step
//   with the joint angles; 0 starts them at 0, so an unwritten register holds its joint),
//   imu_gravity 1 (the accelerometers read the specific force, 9.81 m/s^2 up at rest; 0:
//   the kinematic acceleration alone, 0 at rest), friction 1 (the floor's Coulomb mu, ours).
// Option model: a model file (default models/biped26_adult.model). Option active_joints
// (ours): a comma-separated list of the model's joints that the program drives; every other
// DOF holds its start angle (e.g. "left_hip,right_hip": Paper III's walkers "activated the
// hip joints primarily"). Unset: every joint.
// Params exact (ours, 0: QuickStep, the default; 1: dWorldStep, ODE's exact LCP, in which a
// held foot does not slide on solver noise) and weld_held (ours, 0; 1 needs active_joints:
// every DOF it leaves out is welded, its links merged into one rigid body, instead of held
// by a motor: a stiffer robot with fewer bodies for the solver, so exact costs no more than
// QuickStep); option weld_joints (ours): a comma-separated list of joints not driven that are
// welded all the same, the other held DOFs staying servo-held (e.g. the upper body). Rules of ours against what that world lets a gait cheat with (the manual (docs/), "LGP
// bipeds"), all off by default: step_share s, eq. 2 times 1 - s + s q, q the share of the
// feet's forward travel made in swings (measure swing_share; a foot dragged along the floor
// makes none); coast_stop 1, end 6 when the feet move over 1 cm in a 0.5 s window in which
// the joints turned under 1 mrad in all (measure coast_travel: a rigid robot travelling is
// the solver's artefact); stall_progress p (m), end 7 when the feet midpoint advanced less
// than p over the last 5 s (eq. 2 pays a robot for standing with its feet ahead);
// heading_stop a (degrees), end 9 once the torso has turned more than a from its start
// heading (measures heading, degrees to the left, and lateral, m: a walk in a curve).
// Param mirror (ours, 0): 1 runs the program a second time on the mirror image of the inputs
// and drives the right DOFs from it, a left-right symmetric controller (LgpBipedSettings).
// Params push_trials K and push_impulse J (ours, 0: off): the fitness is the mean of the plain
// run and K runs with one horizontal push of J N s at the torso (trial k at max_time k/(K+1);
// left, right, front, back in turn): gaits that recover from a push win (measures
// plain_fitness, push_worst, push_falls).
#include <memory>

#include "algorithms/lgp/paper_defaults.hpp"
#include "sim/problems/builtin.hpp"
#include "sim/problems/detail/lgp_biped.hpp"
#include "sim/problems/detail/real_genome.hpp"

namespace evo::sim {
namespace {

namespace lgp = algorithms::lgp;

constexpr double kPaperMaxTime = 36.0;       // s: N = 4000 steps
constexpr int kDefaultEta = 5;               // ours
constexpr double kPaperKappa = 0.12;
constexpr double kPaperEnergyBudget = 128;   // E_i
constexpr double kDefaultEnergyUnit = 10.0;  // J per unit of E_i, ours
constexpr double kPaperSwitchTime = 3.0;     // s, dual controllers
constexpr double kPaperSlowFc = 20.0;
constexpr double kPaperSlowIc = 1000.0;

}  // namespace

void register_lgp_biped26(algorithms::ProblemRegistry& registry) {
  registry.add(
      "lgp.biped26",
      "Paper III: closed-loop LGP gait for a 26-DOF biped in ODE (fitness: feet progress summed)",
      [](const proto::ProblemSpec& spec) -> std::unique_ptr<const algorithms::Problem> {
        algorithms::reject_unknown_params(
            spec, {"model", "time_step", "max_time", "eta", "kappa", "energy_budget",
                   "energy_unit", "slow_progress", "footstep_penalty", "dual", "dual_switch_time", "sensors",
                   "initial_length_mean", "initial_length_min", "initial_length_max",
                   "max_length", "obstacle_height_fraction", "lift_spring_constant",
                   "min_swing_time", "motor_speed_scale", "calculation_angles", "imu_gravity",
                   "quick_step_iterations", "friction", "active_joints", "stop_margin", "exact",
                   "weld_held", "weld_joints", "step_share", "coast_stop", "stall_progress", "heading_stop", "start_pose", "settle_time",
                   "push_trials", "push_impulse", "mirror"});
        detail::LgpBipedSettings settings;
        settings.controller = detail::LgpController::kClosedLoopSignum;
        settings.world = paper3_world_config();
        settings.max_time = kPaperMaxTime;
        const bool sensors = detail::int_param_or(spec, "sensors", 1, 0, 1) == 1;
        const bool dual = detail::int_param_or(spec, "dual", 0, 0, 1) == 1;
        auto& schema = settings.schema;
        schema.set_io_registers(lgp::kPaper3IoRegisters);
        schema.set_calculation_registers(lgp::kPaper3CalculationRegisters);
        for (const double c : lgp::kPaper3Constants) schema.add_constants(c);
        schema.set_sensor_registers(sensors ? lgp::kPaper3SensorRegisters : 0);
        schema.set_programs(dual ? lgp::kPaper3DualPrograms : 1);
        schema.set_initial_length_mean(lgp::kPaper3InitialLengthMean);
        schema.set_initial_length_min(lgp::kPaper3InitialLengthMin);
        schema.set_initial_length_max(lgp::kPaper3InitialLengthMax);
        schema.set_max_length(lgp::kPaper3MaxLength);
        detail::read_common_lgp_biped_params(spec, settings, "models/biped26_adult.model");
        settings.control_interval = detail::int_param_or(spec, "eta", kDefaultEta, 1, 10000);
        settings.kappa = algorithms::param_or(spec, "kappa", kPaperKappa, 0.0, 1e6);
        settings.options.accelerometer_gravity =
            detail::int_param_or(spec, "imu_gravity", 1, 0, 1) == 1;
        settings.calculation_angles =
            detail::int_param_or(spec, "calculation_angles", 1, 0, 1) == 1;
        settings.energy_budget =
            algorithms::param_or(spec, "energy_budget", kPaperEnergyBudget, 0.0, 1e12) *
            algorithms::param_or(spec, "energy_unit", kDefaultEnergyUnit, 1e-9, 1e9);
        settings.slow_progress = detail::int_param_or(spec, "slow_progress", 1, 0, 1) == 1;
        settings.slow_fc = kPaperSlowFc;
        settings.slow_ic = kPaperSlowIc;
        settings.footstep_penalty = detail::int_param_or(spec, "footstep_penalty", 0, 0, 1) == 1;
        settings.mirror = detail::int_param_or(spec, "mirror", 0, 0, 1) == 1;
        settings.dual_switch_time =
            algorithms::param_or(spec, "dual_switch_time", kPaperSwitchTime, 0.0, 1e6);
        return std::make_unique<detail::LgpBipedProblem>("lgp.biped26", std::move(settings));
      });
}

}  // namespace evo::sim
