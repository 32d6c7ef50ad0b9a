// lgp.biped26: Paper III's closed-loop LGP controller for the 26-DOF biped (docs/papers/lgp-bipeds.md).
// A 22-body biped (lgp-bipeds/models/biped26_adult.model; the child proportions in
// lgp-bipeds/models/biped26_child.model) is driven by a linear genetic program on a VRM of 67
// registers: r0-r25 io and r26-r51 calculation (both loaded with the joint angles every
// control step), r52-r54 the constants 0.001, 0.01, 0.1, r55-r66 the sensors (head IMU:
// 3 accelerations, 3 angular rates; a 3-axis accelerometer in each foot). The modified
// signum (kappa 0.12) of each calculation register picks its motor's direction. Fitness
// eq. 2: the sum over the 4000 steps (36 s) of both feet's forward displacements.
// Termination: time, a fall, the energy budget E_i, the slow-progress rule eq. 5.
//
// Parameters: LgpBiped26Params (sim/problems/params/lgp.proto; `evo problems lgp.biped26`),
// the paper's values where it gives them. Ours: eta 5 steps (45 ms, about 22 motor updates a
// second; the paper does not give eta); the energy budget E_i = 128 in units of 10 J, 1280 J
// (the paper's robot and its torques are not ours; see docs/papers/lgp-bipeds.md). The rules
// of ours against what the QuickStep world lets a gait cheat with (docs/papers/lgp-bipeds.md),
// all off by default: step_share, stop.coast, stop.stall_progress (eq. 2 pays a robot for
// standing with its feet ahead), stop.heading (a walk in a curve); mirror, a left-right
// symmetric controller (LgpBipedSettings); pushes (gaits that recover from a push win;
// measures plain_fitness, push_worst, push_falls); joints (Paper III's walkers "activated
// the hip joints primarily"), with EXACT physics and welds so that a held foot does not
// slide on solver noise and exact costs no more than QuickStep.
#include <memory>

#include "algorithms/lgp/paper_defaults.hpp"
#include "sim/problems/builtin.hpp"
#include "sim/problems/detail/lgp_biped.hpp"
#include "sim/problems/params/lgp.pb.h"

namespace evo::sim {
namespace {

namespace lgp = algorithms::lgp;

constexpr double kPaperSlowFc = 20.0;
constexpr double kPaperSlowIc = 1000.0;

}  // namespace

void register_lgp_biped26(algorithms::ProblemRegistry& registry) {
  registry.add<proto::LgpBiped26Params>(
      [](const proto::LgpBiped26Params& params,
         const proto::ProblemSpec&) -> std::unique_ptr<const algorithms::Problem> {
        detail::LgpBipedSettings settings;
        settings.controller = detail::LgpController::kClosedLoopSignum;
        auto& schema = settings.schema;
        schema.set_io_registers(lgp::kPaper3IoRegisters);
        schema.set_calculation_registers(lgp::kPaper3CalculationRegisters);
        for (const double c : lgp::kPaper3Constants) schema.add_constants(c);
        schema.set_sensor_registers(params.sensors() ? lgp::kPaper3SensorRegisters : 0);
        schema.set_programs(params.dual() ? lgp::kPaper3DualPrograms : 1);
        detail::read_common_lgp_biped_params(
            detail::lgp_biped_groups(params, "problem.lgp_biped26"), settings);
        settings.control_interval = params.control_interval();
        settings.kappa = params.kappa();
        settings.options.accelerometer_gravity = params.imu_gravity();
        settings.calculation_angles = params.calculation_angles();
        settings.slow_progress = params.slow_progress();
        settings.slow_fc = kPaperSlowFc;
        settings.slow_ic = kPaperSlowIc;
        settings.footstep_penalty = params.footstep_penalty();
        settings.mirror = params.mirror();
        settings.dual_switch_time = params.dual_switch_time();
        return std::make_unique<detail::LgpBipedProblem>("lgp.biped26", std::move(settings));
      });
}

}  // namespace evo::sim
