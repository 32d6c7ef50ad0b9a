// es.gait: Paper I's on-line ES optimisation of a hand-coded gait (docs/papers/gaits.md), in simulation:
// the 126-gene state-vector gait of an ELVINA-like 12-servo humanoid
// (sim/robots/elvina12.hpp), scored by the range-sensor and heading fitness
// (sim/problems/detail/es_gait_problem.hpp). Use it with INT_VECTOR variation (DIFFERENCE
// recombination, CREEP mutation with the per-gene creep pattern of examples/gaits/paper1_es_gait.textproto).
//
// Parameters: EsGaitParams (sim/problems/params/gait.proto; `evo problems es.gait`). Ours
// where the paper gives none: 2 gait cycles per trial (the paper: "a fixed number of gait
// cycles"; with 3 the better gaits reached the sensor's 0.10 m minimum and the score
// saturated); the range sensor's 0.04-0.80 m (the distances of the raw readings 10 and 150;
// with 0.10 m the best gaits reached the minimum within the trial); theta_max 90 degrees; the
// per-type search radii around the hand-coded genes (Paper I set them "from experience" so
// that enough of the initial population performs well: with servo genes +-8 every one of 30
// initial gaits fell, with +-4 the initial mean score was 0.59, with +-2 1.44, the hand-coded
// gait's 1.92 at 3 cycles); dWorldStep at 10 ms with servo gain 60 /s.
#include <memory>

#include "sim/problems/builtin.hpp"
#include "sim/problems/detail/es_gait_problem.hpp"
#include "sim/problems/detail/robot_params.hpp"
#include "sim/problems/params/gait.pb.h"

namespace evo::sim {

void register_es_gait(algorithms::ProblemRegistry& registry) {
  registry.add<proto::EsGaitParams>(
      [](const proto::EsGaitParams& params,
         const proto::ProblemSpec&) -> std::unique_ptr<const algorithms::Problem> {
        ArticulatedModel model = load_articulated_model(params.model());
        detail::EsGaitSettings settings;
        auto& walk = settings.walk;
        walk.world = detail::robot_world(params.physics());
        detail::apply_robot_options(params.physics(), params.servos(), walk.options);
        walk.timing.start_step_time = params.start_step_time();
        walk.settle_time = params.settle_time();
        detail::apply_walk_noise(params.noise(), walk);
        settings.cycles = params.cycles();
        auto& sensors = settings.sensors;
        sensors.wall_distance = params.wall_distance();
        sensors.range_min = params.range_min();
        sensors.range_max = params.range_max();
        if (sensors.range_max <= sensors.range_min) {
          throw InvalidInput("problem.es_gait.range_max: must exceed range_min");
        }
        sensors.theta_max = params.theta_max();
        settings.servo_radius = params.servo_radius();
        settings.speed_radius = params.speed_radius();
        settings.delay_radius = params.delay_radius();
        return std::make_unique<detail::EsGaitProblem>(std::move(model), std::move(settings));
      });
}

}  // namespace evo::sim
