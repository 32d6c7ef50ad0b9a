#pragma once
// The problems every evo process has built in, registered by name (docs/problems.md).

#include "algorithms/problem.hpp"

namespace evo::sim {

/// Registers every built-in problem (bench.sinc, bench.rastrigin, bench.cost, ...) in
/// `registry`. @pre none of their names is registered in `registry` yet.
void register_builtin_problems(algorithms::ProblemRegistry& registry);

/// A process-wide registry holding every built-in problem, built on first use (thread-safe).
const algorithms::ProblemRegistry& builtin_problems();

/// Registers `bench.sinc`: maximise sin x sin y / (x y) on [-d, d]^2 (thesis eq. 3.2).
void register_bench_sinc(algorithms::ProblemRegistry& registry);
/// Registers `bench.rastrigin`: the negated n-D Rastrigin function on [-5.12, 5.12]^n.
void register_bench_rastrigin(algorithms::ProblemRegistry& registry);
/// Registers `bench.cost`: a negated sphere that burns `millis` ms of CPU per evaluation.
void register_bench_cost(algorithms::ProblemRegistry& registry);
/// Registers `uf.toy`: Paper V's toy problem (Table II), U2(s) of degree D - 1 vs U1 = 0.
void register_uf_toy(algorithms::ProblemRegistry& registry);
/// Registers `uf.guard`: Paper IV's guard robot, UF behaviour selection (param p = degree).
void register_uf_guard(algorithms::ProblemRegistry& registry);
/// Registers `uf.apartment`: Paper V's apartment explorer, UF behaviour selection.
void register_uf_apartment(algorithms::ProblemRegistry& registry);
/// Registers `lgp.biped12`: Paper II's open-loop LGP gait for a 12-DOF humanoid.
void register_lgp_biped12(algorithms::ProblemRegistry& registry);
/// Registers `lgp.biped26`: Paper III's closed-loop LGP gait for a 26-DOF biped.
void register_lgp_biped26(algorithms::ProblemRegistry& registry);
void register_cpg_pilot(algorithms::ProblemRegistry& registry);
void register_cpg_biped14(algorithms::ProblemRegistry& registry);
/// Paper VII: gait.kondo17 (sim/problems/gait_kondo17.cpp).
void register_gait_kondo17(algorithms::ProblemRegistry& registry);
void register_es_gait(algorithms::ProblemRegistry& registry);
/// Registers `external`: the user's evaluator program over a JSON line protocol
/// (sim/problems/external.cpp, docs/external-evaluators.md).
void register_external(algorithms::ProblemRegistry& registry);

}  // namespace evo::sim
