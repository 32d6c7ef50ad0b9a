// lgp_biped_bench: the cost of an lgp.biped26 evaluation (Paper III), measured in one run.
//
// Evaluates random Paper III genomes (the first population of a run) and a genome that
// holds the robot still for the whole 36 s (the slow-progress rule and the energy budget
// off), timing each evaluation's thread CPU. The controller's share is measured by running
// each genome's effective program, on the registers of a standing robot, as many times as
// the evaluation ran it (time / (eta x time step)), timed the same way; the physics is the
// rest. Prints CPU per evaluation and per step, evaluations/s per core, how the evaluations
// ended (time, fall, energy, slow progress) with their mean and best fitness, the controller's
// share (issue target <= 5 %), the step cost (target <= 70 us) and the projected wall time
// of Paper III's 25 000 tournaments (50 000 evaluations) on this machine's cores at the
// measured mean cost. Ratios only, no assertions; exit 0.
//
//   lgp_biped_bench [--quick]

#include <time.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstring>
#include <thread>
#include <vector>

#include "algorithms/lgp/vrm.hpp"
#include "algorithms/representation.hpp"
#include "algorithms/rng.hpp"
#include "sim/problems/builtin.hpp"

namespace {

namespace lgp = evo::algorithms::lgp;

double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

struct Cost {
  double eval_seconds{0.0};
  double controller_seconds{0.0};
  double simulated_steps{0.0};
  int evaluations{0};
  std::array<int, 10> ends{};  // by EpisodeEnd (sim/episode/stop_rules.hpp): 1 time, 2 fall, 3 energy, 4 slow, 5 blow-up, 6-9 ours
  double fitness{0.0};
  double best{-1e300};
};

Cost measure(const evo::algorithms::Problem& problem, const std::vector<evo::proto::Genome>& genomes,
             double time_step, int eta) {
  const lgp::Vrm vrm = lgp::Vrm::from_schema(problem.schema().lgp());
  const auto outputs = vrm.registers().calculation_registers();
  Cost cost;
  double sink = 0.0;
  for (const auto& genome : genomes) {
    const double t0 = thread_cpu_seconds();
    const auto evaluation = problem.evaluate(genome, 0);
    cost.eval_seconds += thread_cpu_seconds() - t0;
    const double steps = evaluation.measures.at("time") / time_step;
    cost.simulated_steps += steps;
    ++cost.evaluations;
    const auto end = static_cast<std::size_t>(evaluation.measures.at("end"));
    if (end < cost.ends.size()) ++cost.ends[end];
    cost.fitness += evaluation.fitness;
    cost.best = std::max(cost.best, evaluation.fitness);
    // The controller alone: the same program, the same number of runs.
    const auto programs = vrm.decode(genome);
    const lgp::Program effective = lgp::remove_introns(programs[0], outputs);
    std::vector<double> registers = vrm.registers().make_registers();
    const auto runs = static_cast<long>(steps / eta) + 1;
    const double t1 = thread_cpu_seconds();
    for (long r = 0; r < runs; ++r) {
      for (std::uint32_t j = 0; j < vrm.registers().io_count(); ++j) {
        registers[j] = 0.01 * static_cast<double>(j);
        registers[vrm.registers().calculation_begin() + j] = 0.01 * static_cast<double>(j);
      }
      lgp::run(effective, registers.data());
      sink += registers[vrm.registers().calculation_begin()];
    }
    cost.controller_seconds += thread_cpu_seconds() - t1;
  }
  if (sink == 12345.678) std::printf(" ");
  return cost;
}

void report(const char* label, const Cost& c) {
  const double per_eval = c.eval_seconds / c.evaluations;
  std::printf("%-34s %5d evals  %8.2f ms CPU/eval  %7.1f evals/s/core  %6.1f us/step  "
              "controller %5.2f %%  (%.0f steps/eval)\n",
              label, c.evaluations, 1e3 * per_eval, 1.0 / per_eval,
              1e6 * c.eval_seconds / c.simulated_steps,
              100.0 * c.controller_seconds / c.eval_seconds, c.simulated_steps / c.evaluations);
  std::printf("%-34s ended by time %d, fall %d, energy %d, slow progress %d, blow-up %d, our rules %d; "
              "fitness mean %.1f, best %.1f\n",
              "", c.ends[1], c.ends[2], c.ends[3], c.ends[4], c.ends[5], c.ends[6] + c.ends[7] + c.ends[8] + c.ends[9],
              c.fitness / c.evaluations, c.best);
}

}  // namespace

int main(int argc, char** argv) {
  const bool quick = argc > 1 && std::strcmp(argv[1], "--quick") == 0;
  const int count = quick ? 16 : 128;
  evo::proto::ProblemSpec spec;
  spec.set_name("lgp.biped26");
  const auto problem = evo::sim::builtin_problems().make(spec);
  evo::proto::VariationSpec variation;
  variation.mutable_lgp();
  const auto representation = evo::algorithms::make_representation(problem->schema(), variation);
  evo::algorithms::Rng rng(17);
  std::vector<evo::proto::Genome> random;
  for (int i = 0; i < count; ++i) random.push_back(representation->random_genome(rng));

  constexpr double kStep = 0.009;
  constexpr int kEta = 5;
  std::printf("lgp_biped_bench%s: lgp.biped26 (adult), %d random Paper III genomes; %u cores\n",
              quick ? " (--quick)" : "", count, std::thread::hardware_concurrency());
  const Cost first = measure(*problem, random, kStep, kEta);
  report("random genomes (first population)", first);

  // A whole 36 s: every motor held (r26 = r0 + r0 stays inside the dead zone).
  evo::proto::ProblemSpec full = spec;
  full.mutable_lgp_biped26()->set_slow_progress(false);
  full.mutable_lgp_biped26()->mutable_stop()->set_energy_budget(0);
  const auto full_problem = evo::sim::builtin_problems().make(full);
  std::vector<evo::proto::Genome> hold(quick ? 2 : 8);
  for (auto& g : hold) {
    auto* program = g.mutable_lgp()->add_programs();
    for (const std::uint32_t x : {0u, 0u, 1u, 26u}) program->add_code(x);
  }
  const Cost whole = measure(*full_problem, hold, kStep, kEta);
  report("held robot, full 36 s (no rules)", whole);

  const double cores = std::max(1u, std::thread::hardware_concurrency());
  const double hours = 50000.0 * (first.eval_seconds / first.evaluations) / cores / 3600.0;
  std::printf("\nPaper III's 25 000 tournaments (50 000 evaluations) at the first population's "
              "cost on %.0f cores: %.2f h (target <= 3 h; evolved gaits run longer than random "
              "ones; every evaluation a full 36 s: %.2f h)\n",
              cores, hours, 50000.0 * (whole.eval_seconds / whole.evaluations) / cores / 3600.0);
  return 0;
}
