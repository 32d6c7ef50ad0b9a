// gait.kondo17: Paper VII's structural + parametric gait optimisation of the 17-servo Kondo
// humanoid (docs/papers/gaits.md), in ODE: GAIT genomes (algorithms/representations/gait.hpp) seeded with
// Table I's standard gait, walked over L = 0.53 m (sim/problems/detail/gait_problem.hpp).
//
// Parameters: GaitKondo17Params (sim/problems/params/gait.proto; `evo problems gait.kondo17`).
// Ours where the paper gives none: the gate's half width (the simulated standard gait ends
// 0.06 m to the side, its largest excursion 0.12 m; Paper VII's robot 0.08 m); the ramp
// timing, a transition from a state with ramp R lasting 0.1 + 0.2 R s, so that the standard
// gait's cycle lasts 5.4 s (Paper VII's 36.4 s for about 16 steps is 4.6 s per cycle;
// ramp_step 1/6 gives that cycle and a T_SG of 36.50 s, but runs from it end lower, +50 %
// against +76 % on seeds 17-20, docs/papers/gaits.md, and at 0.13 the standard gait walks
// out of the gate); dWorldStep at 20 ms with servo gain 50 /s (QuickStep at up to 150
// iterations could not hold the 40 g servos under the 1.2 kg robot; gain x step = 1 makes
// each servo command the speed that reaches its target in one step, within its speed and
// torque limits. The walks are not converged in the step: the standard gait ends 0.06 m to
// the side at 10 ms and outside the gate at 5 ms, so no step is the "true" walk; 20 ms with
// gain 50 agrees with 10 ms with gain 60 on 23 of 24 mutated gaits' outcomes, mean |fitness
// difference| 0.045, and costs half: bench/gait). With noise, the fitness is the mean of
// `trials` walks, each with its own noise drawn from the evaluation's seed (trial_seed in
// gait_walk.hpp). The robot is saved and put back from the copy every 10 steps (part of the
// physics: a run with walk_cache 0 is the same run), and walk_cache checkpoints are kept for
// later walks to resume from (sim/problems/detail/gait_problem.hpp).
#include <memory>

#include "sim/problems/builtin.hpp"
#include "sim/problems/detail/gait_problem.hpp"
#include "sim/problems/detail/robot_params.hpp"
#include "sim/problems/params/gait.pb.h"

namespace evo::sim {
namespace {

constexpr int kCheckpointSteps = 10;  // ours: 0.2 s at the default step

}  // namespace

void register_gait_kondo17(algorithms::ProblemRegistry& registry) {
  registry.add<proto::GaitKondo17Params>(
      [](const proto::GaitKondo17Params& params,
         const proto::ProblemSpec&) -> std::unique_ptr<const algorithms::Problem> {
        ArticulatedModel model = load_articulated_model(params.model());
        detail::GaitWalkSettings settings;
        settings.world = detail::robot_world(params.physics());
        detail::apply_robot_options(params.physics(), params.servos(), settings.options);
        settings.distance = params.distance();
        settings.gate_half_width = params.gate_half_width();
        settings.timing.max_states = params.max_states();
        settings.timing.ramp_base = params.ramp_base();
        settings.timing.ramp_step = params.ramp_step();
        settings.timing.start_step_time = params.start_step_time();
        settings.settle_time = params.settle_time();
        detail::apply_walk_noise(params.noise(), settings);
        settings.checkpoint_steps = kCheckpointSteps;
        return std::make_unique<detail::GaitKondo17Problem>(
            std::move(model), std::move(settings), static_cast<std::size_t>(params.walk_cache()));
      });
}

}  // namespace evo::sim
