// uf.apartment: Paper V's apartment explorer. A wheeled robot with five IR sensors explores
// a three-room apartment; three behaviours (B1 straight-line navigation, B2 obstacle
// avoidance, B3 battery charging, anywhere) are selected by utility functions
//   U1(s1..s5, p1), U2(s1..s5, p1, x1), U3(p1, x2)
// (s IR readings, p1 battery, x1 fear, x2 inverse satiation), complete polynomials of degree
// 3 by default: 84 + 120 + 10 = 214 terms. Fitness: time in B1, each stay counted beyond
// its first second; a collision or an empty battery ends the run; at most 100 s.
//
// Parameters (UfApartmentParams, sim/problems/params/uf.proto; defaults = the paper): degree 3,
// max_time 100 s, initial_energy 0.5 (half the capacity), time_step 0.05 s (ours),
// coefficient_range 1 (ours), arena (default uf/arenas/apartment.arena; uf_problem.hpp searches).

#include <memory>

#include "algorithms/problem.hpp"
#include "sim/arena.hpp"
#include "sim/problems/builtin.hpp"
#include "sim/problems/detail/uf_problem.hpp"
#include "sim/problems/params/uf.pb.h"

namespace evo::sim {

void register_uf_apartment(algorithms::ProblemRegistry& registry) {
  registry.add<proto::UfApartmentParams>(
      [](const proto::UfApartmentParams& params,
         const proto::ProblemSpec&) -> std::unique_ptr<const algorithms::Problem> {
        return std::make_unique<detail::UfRobotProblem>(
            "uf.apartment",
            detail::uf_episode_model(UfTask::kApartment, true, params.time_step(),
                                     params.max_time(), params.initial_energy(), params.arena(),
                                     "problem.uf_apartment"),
            static_cast<std::uint32_t>(params.degree()), params.coefficient_range());
      });
}

}  // namespace evo::sim
