// es.gait: Paper I's on-line ES optimisation of a hand-coded gait (SPEC §2), in simulation:
// the 126-gene state-vector gait of an ELVINA-like 12-servo humanoid
// (sim/robots/elvina12.hpp), scored by the range-sensor and heading fitness
// (sim/problems/detail/es_gait_problem.hpp). Use it with INT_VECTOR variation (DIFFERENCE
// recombination, CREEP mutation with the per-gene creep pattern of examples/es_gait.textproto).
//
// Parameters (paper values; ours where the paper gives none):
//   cycles 2 gait cycles per trial (ours; the paper: "a fixed number of gait cycles"; with
//   3 the better gaits reached the sensor's 0.10 m minimum and the score saturated),
//   wall_distance 0.40 m (Paper I: "about 40cm from the wall"), range_min 0.04 m and
//   range_max 0.80 m (ours: the distances of the raw readings 10 and 150; with 0.10 m the
//   best gaits reached the minimum within the trial and the score saturated), theta_max 90
//   degrees (ours: f(theta) = 0 from there), servo_radius 3, speed_radius 10, delay_radius 5
//   (ours: the per-type search ranges around the hand-coded genes; Paper I set them "from
//   experience" so that enough of the initial population performs well: with servo genes
//   +-8 every one of 30 initial gaits fell, with +-4 the initial mean score was 0.59, with +-2
//   1.44, the hand-coded gait's 1.92 at 3 cycles), start_step_time 2 s and settle_time
//   0.5 s, time_step 0.01 s with dWorldStep,
//   friction 1 and servo_gain 60 /s (as gait.kondo17), slip, backlash, deadband and jitter 0
//   (evaluation noise, see gait_walk.hpp), trials 1 (the score is the mean of that many noisy
//   trials, as gait.kondo17's).
// Option model: a model file (default models/elvina12.model).
#include <memory>

#include "sim/problems/builtin.hpp"
#include "sim/problems/detail/es_gait_problem.hpp"
#include "sim/problems/detail/real_genome.hpp"

namespace evo::sim {

void register_es_gait(algorithms::ProblemRegistry& registry) {
  registry.add(
      "es.gait",
      "Paper I: ES optimisation of a hand-coded 126-gene state-vector gait of a 12-servo "
      "ELVINA-like humanoid (score = v(d0, df, t) s(theta, df) from a range sensor and heading)",
      [](const proto::ProblemSpec& spec) -> std::unique_ptr<const algorithms::Problem> {
        algorithms::reject_unknown_params(
            spec, {"model", "cycles", "wall_distance", "range_min", "range_max", "theta_max",
                   "servo_radius", "speed_radius", "delay_radius", "start_step_time", "settle_time",
                   "time_step", "friction", "servo_gain", "slip", "backlash", "deadband", "jitter",
                   "trials"});
        const auto option = spec.options().find("model");
        ArticulatedModel model = load_articulated_model(
            option == spec.options().end() ? "models/elvina12.model" : option->second);
        detail::EsGaitSettings settings;
        auto& walk = settings.walk;
        walk.world = biped_world_config(algorithms::param_or(spec, "time_step", 0.01, 1e-4, 0.05),
                                        StepMethod::kStandard);
        walk.world.contact.friction = algorithms::param_or(spec, "friction", 1.0, 0.01, 100.0);
        walk.options.servo_gain = algorithms::param_or(spec, "servo_gain", 60.0, 0.1, 1e4);
        walk.timing.start_step_time =
            algorithms::param_or(spec, "start_step_time", 2.0, 0.0, 100.0);
        walk.settle_time = algorithms::param_or(spec, "settle_time", 0.5, 0.0, 100.0);
        walk.slip = algorithms::param_or(spec, "slip", 0.0, 0.0, 1.0);
        walk.backlash = algorithms::param_or(spec, "backlash", 0.0, 0.0, 45.0);
        walk.deadband = algorithms::param_or(spec, "deadband", 0.0, 0.0, 45.0);
        walk.jitter = algorithms::param_or(spec, "jitter", 0.0, 0.0, 0.5);
        walk.trials = detail::int_param_or(spec, "trials", 1, 1, 100);
        settings.cycles = detail::int_param_or(spec, "cycles", 2, 1, 1000);
        auto& sensors = settings.sensors;
        sensors.wall_distance =
            algorithms::param_or(spec, "wall_distance", detail::kPaper1WallDistance, 0.01, 100.0);
        sensors.range_min = algorithms::param_or(spec, "range_min", 0.04, 0.0, 100.0);
        sensors.range_max = algorithms::param_or(spec, "range_max", 0.80, 0.0, 100.0);
        if (sensors.range_max <= sensors.range_min) {
          throw InvalidInput("problem.params.range_max: must exceed range_min");
        }
        sensors.theta_max = algorithms::param_or(spec, "theta_max", 90.0, 1.0, 180.0);
        settings.servo_radius = detail::int_param_or(spec, "servo_radius", 3, 0, 255);
        settings.speed_radius = detail::int_param_or(spec, "speed_radius", 10, 0, 255);
        settings.delay_radius = detail::int_param_or(spec, "delay_radius", 5, 0, 255);
        return std::make_unique<detail::EsGaitProblem>(std::move(model), std::move(settings));
      });
}

}  // namespace evo::sim
