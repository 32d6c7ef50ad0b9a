// cpg_biped14_bench: the cost of Paper VI's evaluations on one core, measured in one run:
//  - ODE steps/s of biped14 (Biped14::step with servo targets, four-point support so the
//    robot stays up for the whole run: the worst case for contacts);
//  - the CPG part of a control step alone (Paper VI's 28-neuron network: feedback + one RK4
//    step) and its share of a whole control step (CPG + ODE);
//  - CPU seconds of one 40 s cpg.biped14 evaluation with that support, and evaluations/s.
// Issue targets: CPG integration <= 10 % of a step; a 40 s evaluation in <= 0.2 s CPU.
// Usage: cpg_biped14_bench [--quick]   (--quick: 10 s evaluations instead of 40 s)

#include <time.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>

#include "algorithms/cpg/paper6_network.hpp"
#include "algorithms/rng.hpp"
#include "sim/problems/builtin.hpp"
#include "sim/robots/biped14.hpp"

namespace {

double cpu_seconds() {
  timespec now{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &now);
  return static_cast<double>(now.tv_sec) + 1e-9 * static_cast<double>(now.tv_nsec);
}

}  // namespace

int main(int argc, char** argv) {
  namespace cpg = evo::algorithms::cpg;
  using namespace evo::sim;
  const bool quick = argc > 1 && std::strcmp(argv[1], "--quick") == 0;
  const double seconds = quick ? 10.0 : 40.0;
  const ArticulatedModel model = load_articulated_model("models/biped14.model");
  const WorldConfig world = biped14_world_config();
  const long steps = static_cast<long>(seconds / world.time_step);

  evo::algorithms::Rng rng(5);
  std::vector<double> genes(cpg::kPaper6Genes);
  const auto lo = cpg::Paper6Network::lower();
  const auto hi = cpg::Paper6Network::upper();
  for (std::size_t i = 0; i < genes.size(); ++i) genes[i] = rng.uniform(lo[i], hi[i]);
  // Keep the network bounded for the timing: no contralateral excitation loop.
  for (int c = 20; c < 24; ++c) genes[static_cast<std::size_t>(c)] = 0.0;
  const cpg::Paper6Network net(genes, true);

  // CPG alone.
  cpg::Rk4Integrator rk4(net.network(), world.time_step);
  std::vector<double> external(28, 0.0);
  cpg::Paper6Sensors sensors;
  sensors.thigh = {0.1, -0.1};
  sensors.contact = {true, false};
  double sink = 0.0;
  const double c0 = cpu_seconds();
  for (long t = 0; t < steps; ++t) {
    sensors.torso = 1e-6 * static_cast<double>(t % 7);
    net.feedback(sensors, external.data());
    rk4.step(external.data());
    for (int j = 0; j < cpg::kPaper6Joints; ++j) sink += cpg::Paper6Network::joint_output(rk4, j);
  }
  const double cpg_seconds = cpu_seconds() - c0;

  // ODE alone (robot held up by a four-point support, joints servoed to a swinging target).
  SupportConfig support;
  support.kind = SupportKind::kFourPoint;
  support.height = 0.02;
  support.distance = 2.0;
  Biped14 robot(model, world, support, 1);
  std::vector<double> targets(model.num_dofs(), 0.0);
  const double o0 = cpu_seconds();
  for (long t = 0; t < steps; ++t) {
    for (std::size_t d = 0; d < targets.size(); ++d) targets[d] = 0.2 * std::sin(0.01 * static_cast<double>(t) + static_cast<double>(d));
    robot.set_targets(targets);
    robot.step();
  }
  const double ode_seconds = cpu_seconds() - o0;

  // A whole evaluation.
  evo::proto::ProblemSpec spec;
  spec.set_name("cpg.biped14");
  (*spec.mutable_options())["support"] = "four";
  (*spec.mutable_params())["support_height"] = 0.02;
  (*spec.mutable_params())["support_distance"] = 2.0;
  (*spec.mutable_params())["duration"] = seconds;
  const auto problem = builtin_problems().make(spec);
  evo::proto::Genome genome;
  for (const double g : genes) genome.mutable_real()->add_values(g);
  const double e0 = cpu_seconds();
  const auto e = problem->evaluate(genome, 1);
  const double eval_seconds = cpu_seconds() - e0;

  std::printf("biped14, %.0f s runs, time step %.3f s (%ld steps)%s\n", seconds, world.time_step, steps,
              sink == 12345.0 ? " " : "");
  std::printf("ODE steps/s (Biped14::step)          %10.0f  (%.1f us/step)\n", steps / ode_seconds, 1e6 * ode_seconds / steps);
  std::printf("CPG control steps/s (feedback + RK4) %10.0f  (%.2f us/step)\n", steps / cpg_seconds, 1e6 * cpg_seconds / steps);
  std::printf("CPG share of a control step          %9.1f %%\n", 100.0 * cpg_seconds / (cpg_seconds + ode_seconds));
  std::printf("one cpg.biped14 evaluation: %.3f s CPU for %.1f s simulated (fell %g), %.2f evaluations/s per core\n",
              eval_seconds, e.measures.at("time"), e.measures.at("fell"), 1.0 / eval_seconds);
  return 0;
}
