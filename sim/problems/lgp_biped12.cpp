// lgp.biped12: Paper II's open-loop LGP controller for a 12-DOF humanoid (docs/papers/lgp-bipeds.md).
// A 13-body humanoid with its mass in the servos, batteries and computer
// (lgp-bipeds/models/biped12.model) is driven by a linear genetic program on VRM(12, 12): 12 io
// registers (one per joint) and 12 calculation registers. The io and calculation registers
// hold the current target joint state; after the program the calculation registers are the
// next target state, which the servos approach: one program run = one move between two
// states (a move ends when every joint is within move_tolerance of its target, or after
// move_max_steps). Ops add, sub, mul, protected div, sin; no branches. Fitness eq. 1:
// W (1 - h_start / h_stop) + d_left + d_right (h the head height, d the feet's forward
// displacements). 2500 steps (20 s); a fall ends the evaluation.
//
// State units (servo_units, default 1): Paper II's registers are "a register state vector
// of k integers", the servo target positions, integers in [0, 255] on the real robot
// (thesis §5.1). So the state registers hold set values: the start pose is every servo at
// 128 (angle 0), 180 degrees over 255 units (ours, as elvina12), outputs rounded and
// clamped to the set values within the joint's limits (the servo's +-90 degrees narrow the
// knees to -5..90 and the hip pitches to -90..30 degrees). servo_units 0 is the earlier
// reading: target angles in rad, the start pose all 0, so add, sub, mul and sin of the
// start state give 0 and only a protected division by zero (1e8) moves a joint first.
// Measured (first 800 evaluations, seed 2): set values mean -7.05, best 0.18; radians mean
// -5.7, best 0.43 (a 0.13 m shuffle). The paper's text, not a measured gain, sets the
// default; docs/papers/lgp-bipeds.md has the runs.
//
// Eq. 1 in our set-up: the start pose has straight legs, so standing still scores 0, and
// a pose that raises the head (one foot tilted onto its edge, the other leg lifted) earns
// up to ~+0.5 with W = 10 (+5 %: the best of a 7 700-evaluation run does just that); a fall ends the run at head height 0.6 h_start
// (the model's head rule; a body part on the floor may stop it higher) and then costs
// W (1 / 0.6 - 1) = 6.7. Paper II reports ~1.5 for a standstill and 0.3-0.6 for falling
// ahead, so its scale is offset from ours (its start pose, units and fall rule are not
// given); "> 2.5" means d_left + d_right > 2.5 m here.
//
// Parameters: LgpBiped12Params (sim/problems/params/lgp.proto; `evo problems lgp.biped12`).
// Ours where the paper gives none: move_tolerance 0.02 rad and move_max_steps 63 (0.5 s).
// start_pose (ours, both LGP bipeds): a pose the servos take over its settle_time (2 s, the
// first half moving there evenly) before the evaluation starts, and from which it is measured
// (h_start, the feet's start, the fall rule, the energy); the state registers start at its
// set values. synchronised_moves (ours): the joints of a move arrive together, the farthest
// at its preset speed (a keyframe servo controller), instead of each servo at its full speed.
// Crouched (examples/lgp-bipeds/biped12_crouch.textproto: knees 90 degrees, head at 0.85) with
// synchronised moves, standing up scores 1.51 at W = 10, Paper II's "around 1.5 indicate a
// standstill"; each servo at full speed it falls over. rest_stop (ours): end an evaluation
// (end 8) at a fixed point of the state map once the robot has been at rest for 0.5 s; eq. 1
// is then what the full run would give. servo_zero (ours, 128): the set value of angle 0; 0
// gives signed set values in [-128, 127], where x - x is the straight pose (the crouched job
// file uses it). The physics is EXACT by default here. Measure state_period: the period of
// the target-state sequence at the end (1: a fixed point, the robot holds a pose once its move
// is done; k: a cycle of k states; 0: the last state had not come before). The sequence
// depends on the program alone (the registers hold targets, not measured angles), so a walk
// needs k >= 2.
#include <cmath>
#include <memory>
#include <numbers>

#include "algorithms/lgp/paper_defaults.hpp"
#include "sim/problems/builtin.hpp"
#include "sim/problems/detail/lgp_biped.hpp"
#include "sim/problems/params/lgp.pb.h"

namespace evo::sim {
namespace {

constexpr double kDefaultMoveTolerance = 0.02;  // rad, ours
constexpr int kDefaultMoveMaxSteps = 63;        // 0.5 s at 0.008 s, ours
// Paper II: "a register state vector Reg = [Reg1, ..., Regk] of k integers, each of the
// elements corresponding to one of the actuated joints"; the thesis (§5.1): each servo "is
// assigned a target position by addressing it an integer value within the interval
// [0, 255]". Ours: 128 is the start pose (angle 0), 180 degrees over 255 units (an RC
// servo's range, as elvina12).
constexpr double kPaperServoMaxValue = 255.0;
constexpr double kServoZero = 128.0;                           // ours: the default servo_zero
constexpr double kServoRadPerUnit = std::numbers::pi / 255.0;  // ours

}  // namespace

void register_lgp_biped12(algorithms::ProblemRegistry& registry) {
  registry.add<proto::LgpBiped12Params>(
      [](const proto::LgpBiped12Params& params,
         const proto::ProblemSpec&) -> std::unique_ptr<const algorithms::Problem> {
        detail::LgpBipedSettings settings;
        settings.controller = detail::LgpController::kOpenLoopStates;
        settings.schema = algorithms::lgp::paper2_schema();
        detail::read_common_lgp_biped_params(
            detail::lgp_biped_groups(params, "problem.lgp_biped12"), settings);
        settings.weight_w = params.w();
        settings.move_tolerance = kDefaultMoveTolerance;
        settings.move_max_steps = kDefaultMoveMaxSteps;
        settings.synchronised_moves = params.synchronised_moves();
        settings.rest_stop = params.rest_stop();
        settings.servo_units = params.servo_units();
        // The set value of angle 0, the 256 set values around it; 0 makes them signed,
        // [-128, 127], so that x - x is the straight pose as in radians.
        settings.servo_zero = params.servo_zero();
        settings.servo_min_value = settings.servo_zero - kServoZero;
        settings.servo_max_value = settings.servo_zero - kServoZero + kPaperServoMaxValue;
        settings.servo_rad_per_unit = kServoRadPerUnit;
        settings.slow_progress = false;
        return std::make_unique<detail::LgpBipedProblem>("lgp.biped12", std::move(settings));
      });
}

}  // namespace evo::sim
