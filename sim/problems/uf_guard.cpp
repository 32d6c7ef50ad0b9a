// uf.guard: Paper IV's guard robot. A wheeled robot patrols an arena with pillars and three
// charging stations (IR beacons) in its corners; five behaviours in a hierarchy — B1
// straight-line navigation, B2 obstacle avoidance, B3 energy maintenance with B3.1 corner
// seeking and B3.2 battery charging (only on a station) — are selected by utility functions
// of 4, 3, 3, 2 and 1 variables (which ones: sim/controllers/utility.hpp), complete
// polynomials of degree p: n_c = C(4+p,4) + 2 C(3+p,3) + C(2+p,2) + C(1+p,1) = 18, 44, 89,
// 160 for p = 1..4. Fitness: time in B1, each stay counted beyond its first second; a
// collision or an empty battery ends the run; at most 100 s; no noise.
//
// Parameters (UfGuardParams, sim/problems/params/uf.proto): degree p (1..4, default 2),
// max_time 100 s (paper), initial_energy 0.5 (ours, as Paper V: Paper IV does not say),
// time_step 0.05 s (ours), coefficient_range 1 (ours), arena (default uf/arenas/guard.arena).

#include <memory>

#include "algorithms/problem.hpp"
#include "sim/arena.hpp"
#include "sim/problems/builtin.hpp"
#include "sim/problems/detail/uf_problem.hpp"
#include "sim/problems/params/uf.pb.h"

namespace evo::sim {

void register_uf_guard(algorithms::ProblemRegistry& registry) {
  registry.add<proto::UfGuardParams>(
      [](const proto::UfGuardParams& params,
         const proto::ProblemSpec&) -> std::unique_ptr<const algorithms::Problem> {
        return std::make_unique<detail::UfRobotProblem>(
            "uf.guard",
            detail::uf_episode_model(UfTask::kGuard, false, params.time_step(), params.max_time(),
                                     params.initial_energy(), params.arena(), "problem.uf_guard"),
            static_cast<std::uint32_t>(params.degree()), params.coefficient_range());
      });
}

}  // namespace evo::sim
