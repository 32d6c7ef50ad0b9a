// gait.kondo17: Paper VII's structural + parametric gait optimisation of the 17-servo Kondo
// humanoid (SPEC §3), in ODE: GAIT genomes (algorithms/representations/gait.hpp) seeded with
// Table I's standard gait, walked over L = 0.53 m (sim/problems/detail/gait_problem.hpp).
//
// Parameters (paper values; ours where the paper gives none):
//   distance 0.53 m (L), gate_half_width 0.15 m (ours: the simulated standard gait ends
//   0.06 m to the side, its largest excursion 0.12 m; Paper VII's robot 0.08 m),
//   max_states 100 executed states (the RCB-1 limit), ramp_base 0.1 s and ramp_step 0.2 s
//   per unit of R (ours: the transition time from a state with ramp R is 0.1 + 0.2 R s, so
//   the standard gait's cycle lasts 5.4 s: Paper VII's 36.4 s for about 16 steps, i.e. 8
//   cycles, is 4.6 s per cycle; ramp_step 1/6 gives that cycle and a T_SG of 36.50 s, but
//   runs from it end lower, +50 % against +76 % on seeds 17-20 (docs/papers/gaits.md), and at
//   ramp_step 0.13 the standard gait walks out of the gate),
//   start_step_time 2 s (ours: the fixed first step into state 1), settle_time 0.5 s,
//   time_step 0.02 s with ODE's dWorldStep and servo_gain 50 /s (ours: QuickStep at up to
//   150 iterations could not hold the 40 g servos under the 1.2 kg robot; gain x step = 1
//   makes each servo command the speed that reaches its target in one step, within its
//   speed and torque limits. The walks are not converged in the step: the standard gait
//   ends 0.06 m to the side at 10 ms and outside the gate at 5 ms, so no step is the
//   "true" walk; 20 ms with gain 50 agrees with 10 ms with gain 60 on 23 of 24 mutated
//   gaits' outcomes, mean |fitness difference| 0.045, and costs half: bench/gait), friction 1,
//   slip 0, backlash 0, deadband 0 and jitter 0 (the evaluation-noise model; see
//   gait_walk.hpp), trials 1 (with noise: the fitness is the mean of that many walks, each
//   with its own noise drawn from the evaluation's seed, trial_seed in gait_walk.hpp).
//   Walk cache (ours, sim/problems/detail/gait_problem.hpp): the robot is saved and put back
//   from the copy every 10 steps (part of the physics: a run with walk_cache 0 is the same
//   run), and walk_cache 2048 checkpoints (about 17 MB) are kept for later walks to resume
//   from; 0 keeps none.
// Option model: a model file (default models/kondo17.model).
#include <memory>

#include "sim/problems/builtin.hpp"
#include "sim/problems/detail/gait_problem.hpp"
#include "sim/problems/detail/real_genome.hpp"

namespace evo::sim {
namespace {

constexpr double kPaper7MaxExecutedStates = 100;
constexpr double kDefaultGateHalfWidth = 0.15;  // m, ours
constexpr double kDefaultRampBase = 0.1;        // s, ours
constexpr double kDefaultRampStep = 0.2;        // s per unit of R, ours
constexpr double kDefaultStartStepTime = 2.0;   // s, ours
constexpr double kDefaultSettleTime = 0.5;      // s, ours
constexpr double kDefaultTimeStep = 0.02;       // s, ours
constexpr double kDefaultServoGain = 50.0;      // 1/s, ours: 1 / time_step
constexpr int kCheckpointSteps = 10;            // ours: 0.2 s at the default step
constexpr int kDefaultWalkCache = 2048;         // checkpoints kept, ours: about 17 MB

}  // namespace

void register_gait_kondo17(algorithms::ProblemRegistry& registry) {
  registry.add(
      "gait.kondo17",
      "Paper VII: structural + parametric evolution of a 17-servo humanoid's state-sequence gait "
      "from the standard gait (fitness T_SG / T over 0.53 m)",
      [](const proto::ProblemSpec& spec) -> std::unique_ptr<const algorithms::Problem> {
        algorithms::reject_unknown_params(
            spec, {"model", "distance", "gate_half_width", "max_states", "ramp_base", "ramp_step",
                   "start_step_time", "settle_time", "time_step", "friction", "servo_gain", "slip",
                   "backlash", "deadband", "jitter", "trials", "lazy_motor_bounds",
                   "walk_cache"});
        const auto option = spec.options().find("model");
        ArticulatedModel model = load_articulated_model(
            option == spec.options().end() ? "models/kondo17.model" : option->second);
        detail::GaitWalkSettings settings;
        settings.world = biped_world_config(
            algorithms::param_or(spec, "time_step", kDefaultTimeStep, 1e-4, 0.05),
            StepMethod::kStandard);
        settings.world.contact.friction = algorithms::param_or(spec, "friction", 1.0, 0.01, 100.0);
        settings.options.servo_gain =
            algorithms::param_or(spec, "servo_gain", kDefaultServoGain, 0.1, 1e4);
        settings.options.lazy_motor_bounds =
            detail::int_param_or(spec, "lazy_motor_bounds", 1, 0, 1) == 1;
        settings.distance =
            algorithms::param_or(spec, "distance", detail::kPaper7Distance, 0.01, 100.0);
        settings.gate_half_width =
            algorithms::param_or(spec, "gate_half_width", kDefaultGateHalfWidth, 0.0, 100.0);
        settings.timing.max_states = detail::int_param_or(
            spec, "max_states", static_cast<int>(kPaper7MaxExecutedStates), 1, 100000);
        settings.timing.ramp_base =
            algorithms::param_or(spec, "ramp_base", kDefaultRampBase, 0.0, 100.0);
        settings.timing.ramp_step =
            algorithms::param_or(spec, "ramp_step", kDefaultRampStep, 0.0, 100.0);
        settings.timing.start_step_time =
            algorithms::param_or(spec, "start_step_time", kDefaultStartStepTime, 0.0, 100.0);
        settings.settle_time =
            algorithms::param_or(spec, "settle_time", kDefaultSettleTime, 0.0, 100.0);
        settings.slip = algorithms::param_or(spec, "slip", 0.0, 0.0, 1.0);
        settings.backlash = algorithms::param_or(spec, "backlash", 0.0, 0.0, 45.0);
        settings.deadband = algorithms::param_or(spec, "deadband", 0.0, 0.0, 45.0);
        settings.jitter = algorithms::param_or(spec, "jitter", 0.0, 0.0, 0.5);
        settings.trials = detail::int_param_or(spec, "trials", 1, 1, 100);
        settings.checkpoint_steps = kCheckpointSteps;
        const int walk_cache =
            detail::int_param_or(spec, "walk_cache", kDefaultWalkCache, 0, 1 << 20);
        return std::make_unique<detail::GaitKondo17Problem>(
            std::move(model), std::move(settings), static_cast<std::size_t>(walk_cache));
      });
}

}  // namespace evo::sim
