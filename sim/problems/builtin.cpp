#include "sim/problems/builtin.hpp"

namespace evo::sim {

void register_builtin_problems(algorithms::ProblemRegistry& registry) {
  register_bench_sinc(registry);
  register_bench_rastrigin(registry);
  register_bench_cost(registry);
  register_uf_toy(registry);
  register_uf_guard(registry);
  register_uf_apartment(registry);
  register_lgp_biped12(registry);
  register_lgp_biped26(registry);
  register_cpg_pilot(registry);
  register_cpg_biped14(registry);
  register_gait_kondo17(registry);
  register_es_gait(registry);
  register_external(registry);
}

const algorithms::ProblemRegistry& builtin_problems() {
  // A function-local static: initialised once, thread-safe, never mutated afterwards.
  static const algorithms::ProblemRegistry registry = [] {
    algorithms::ProblemRegistry built;
    register_builtin_problems(built);
    return built;
  }();
  return registry;
}

}  // namespace evo::sim
