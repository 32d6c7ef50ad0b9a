// uf.apartment: Paper V's apartment explorer. A wheeled robot with five IR sensors explores
// a three-room apartment; three behaviours (B1 straight-line navigation, B2 obstacle
// avoidance, B3 battery charging, anywhere) are selected by utility functions
//   U1(s1..s5, p1), U2(s1..s5, p1, x1), U3(p1, x2)
// (s IR readings, p1 battery, x1 fear, x2 inverse satiation), complete polynomials of degree
// 3 by default: 84 + 120 + 10 = 214 terms. Fitness: time in B1, each stay counted beyond
// its first second; a collision or an empty battery ends the run; at most 100 s.
//
// Parameters (defaults = the paper): degree 3, max_time 100 s, initial_energy 0.5 (half the
// capacity), time_step 0.05 s (ours), coefficient_range 1 (ours). Option arena: an arena
// file (default arenas/apartment.arena, see uf_problem.hpp for the search).

#include <memory>

#include "algorithms/problem.hpp"
#include "sim/arena.hpp"
#include "sim/problems/builtin.hpp"
#include "sim/problems/detail/real_genome.hpp"
#include "sim/problems/detail/uf_problem.hpp"

namespace evo::sim {
namespace {

constexpr int kPaperDegree = 3;           // Paper V: "a fixed polynomial degree of 3"
constexpr double kPaperInitialEnergy = 0.5;  // "half the battery's capacity"
constexpr double kDefaultCoefficientRange = 1.0;

}  // namespace

void register_uf_apartment(algorithms::ProblemRegistry& registry) {
  registry.add(
      "uf.apartment",
      "Paper V: UF behaviour selection (B1-B3) for a wheeled robot exploring a 3-room apartment",
      [](const proto::ProblemSpec& spec) -> std::unique_ptr<const algorithms::Problem> {
        algorithms::reject_unknown_params(spec, {"degree", "time_step", "max_time",
                                                 "initial_energy", "coefficient_range", "arena"});
        detail::UfEpisodeModel model;
        model.task = UfTask::kApartment;
        model.charge_anywhere = true;
        model.initial_energy = kPaperInitialEnergy;
        const std::string arena =
            detail::read_common_uf_params(spec, model, "arenas/apartment.arena");
        model.arena = load_arena(detail::find_arena_file(arena));
        const int degree = detail::int_param_or(spec, "degree", kPaperDegree, 1, 6);
        const double range = algorithms::param_or(spec, "coefficient_range",
                                                  kDefaultCoefficientRange, 1e-6, 1e6);
        return std::make_unique<detail::UfRobotProblem>(
            "uf.apartment", std::move(model), static_cast<std::uint32_t>(degree), range);
      });
}

}  // namespace evo::sim
