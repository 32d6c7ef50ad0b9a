// uf.guard: Paper IV's guard robot. A wheeled robot patrols an arena with pillars and three
// charging stations (IR beacons) in its corners; five behaviours in a hierarchy — B1
// straight-line navigation, B2 obstacle avoidance, B3 energy maintenance with B3.1 corner
// seeking and B3.2 battery charging (only on a station) — are selected by utility functions
// of 4, 3, 3, 2 and 1 variables (which ones: sim/controllers/utility.hpp), complete
// polynomials of degree p: n_c = C(4+p,4) + 2 C(3+p,3) + C(2+p,2) + C(1+p,1) = 18, 44, 89,
// 160 for p = 1..4. Fitness: time in B1, each stay counted beyond its first second; a
// collision or an empty battery ends the run; at most 100 s; no noise.
//
// Parameters: p (degree, 1..4, default 2), max_time 100 s (paper), initial_energy 0.5 (ours,
// as Paper V: Paper IV does not say), time_step 0.05 s (ours), coefficient_range 1 (ours).
// Option arena: an arena file (default arenas/guard.arena, see uf_problem.hpp).

#include <memory>

#include "algorithms/problem.hpp"
#include "sim/arena.hpp"
#include "sim/problems/builtin.hpp"
#include "sim/problems/detail/real_genome.hpp"
#include "sim/problems/detail/uf_problem.hpp"

namespace evo::sim {
namespace {

constexpr int kDefaultDegree = 2;
constexpr int kMaxPaperDegree = 4;  // Paper IV studied p = 1..4
constexpr double kDefaultInitialEnergy = 0.5;
constexpr double kDefaultCoefficientRange = 1.0;

}  // namespace

void register_uf_guard(algorithms::ProblemRegistry& registry) {
  registry.add(
      "uf.guard",
      "Paper IV: UF behaviour selection (B1, B2, B3 > B3.1, B3.2) for a guard robot with chargers",
      [](const proto::ProblemSpec& spec) -> std::unique_ptr<const algorithms::Problem> {
        algorithms::reject_unknown_params(spec, {"p", "time_step", "max_time", "initial_energy",
                                                 "coefficient_range", "arena"});
        detail::UfEpisodeModel model;
        model.task = UfTask::kGuard;
        model.charge_anywhere = false;
        model.initial_energy = kDefaultInitialEnergy;
        const std::string arena = detail::read_common_uf_params(spec, model, "arenas/guard.arena");
        model.arena = load_arena(detail::find_arena_file(arena));
        const int degree = detail::int_param_or(spec, "p", kDefaultDegree, 1, kMaxPaperDegree);
        const double range = algorithms::param_or(spec, "coefficient_range",
                                                  kDefaultCoefficientRange, 1e-6, 1e6);
        return std::make_unique<detail::UfRobotProblem>(
            "uf.guard", std::move(model), static_cast<std::uint32_t>(degree), range);
      });
}

}  // namespace evo::sim
