// gait_bench: the cost of gait.kondo17 evaluations (Paper VII), measured in one run on one
// core (thread CPU time, so other load on the machine does not count).
//
// Rows: the standard gait (SG), and mutated copies of it as generation 0 of a run draws
// them (the gait representation's seeded random genomes: some fall early, most walk the
// course). For each: ODE steps per CPU second, evaluations per CPU second, mean simulated
// seconds per evaluation. Then the projected wall time of the 900-evaluation experiment on
// this machine's cores (evaluations spread evenly, no dispatch overhead), and the same
// stepping with QuickStep at 20 iterations for comparison (the robot does not stay up with
// it: see gait_kondo17.cpp). Ratios only, no assertions; exit 0.
//
// Usage: gait_bench [--quick] (default 30 mutated gaits, --quick 6).

#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <thread>
#include <vector>

#include "algorithms/representation.hpp"
#include "algorithms/rng.hpp"
#include "sim/problems/detail/gait_problem.hpp"
#include "sim/problems/detail/gait_walk.hpp"
#include "sim/robots/kondo17.hpp"

namespace {

double thread_cpu_seconds() {
  timespec now{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &now);
  return static_cast<double>(now.tv_sec) + 1e-9 * static_cast<double>(now.tv_nsec);
}

struct Row {
  double cpu{0.0};
  double steps{0.0};
  double simulated{0.0};
  int evaluations{0};
};

Row walk_all(const evo::sim::ArticulatedModel& model, const evo::sim::ServoMapping& mapping,
             const std::vector<evo::proto::Genome>& genomes,
             const evo::sim::detail::GaitWalkSettings& settings) {
  Row row;
  const double start = thread_cpu_seconds();
  for (const auto& genome : genomes) {
    const auto walk = evo::sim::detail::walk_gait(model, mapping, genome.gait(), settings, 1);
    row.steps += static_cast<double>(walk.steps);
    row.simulated += walk.time;
    ++row.evaluations;
  }
  row.cpu = thread_cpu_seconds() - start;
  return row;
}

void print(const char* label, const Row& row) {
  std::printf("%-34s %6d evals %9.0f steps/s %7.2f evals/s %6.1f s simulated/eval %7.1f ms/eval\n",
              label, row.evaluations, row.steps / row.cpu, row.evaluations / row.cpu,
              row.simulated / row.evaluations, 1000.0 * row.cpu / row.evaluations);
}

}  // namespace

int main(int argc, char** argv) {
  const bool quick = argc > 1 && std::strcmp(argv[1], "--quick") == 0;
  const int mutants = quick ? 6 : 30;
  evo::proto::ProblemSpec spec;
  spec.set_name("gait.kondo17");
  evo::sim::ArticulatedModel model = evo::sim::load_articulated_model("models/kondo17.model");
  const evo::sim::ServoMapping mapping = evo::sim::kondo17::servo_mapping(model);
  evo::sim::detail::GaitWalkSettings settings;
  settings.world = evo::sim::biped_world_config(0.01, evo::sim::StepMethod::kStandard);
  settings.timing.ramp_base = 0.1;
  settings.timing.ramp_step = 0.2;
  settings.timing.start_step_time = 2.0;
  settings.gate_half_width = 0.15;
  const evo::sim::detail::GaitKondo17Problem problem(model, settings);
  std::printf("gait.kondo17: T_SG %.2f s simulated (Paper VII robot: 36.4 s)\n", problem.t_sg());

  const auto representation = evo::algorithms::make_representation(problem.schema(), {});
  evo::algorithms::Rng rng(42);
  std::vector<evo::proto::Genome> sg(1);
  *sg[0].mutable_gait() = evo::sim::kondo17::standard_gait();
  std::vector<evo::proto::Genome> generation0;
  for (int i = 0; i < mutants; ++i) generation0.push_back(representation->random_genome(rng));

  const Row sg_row = walk_all(model, mapping, sg, settings);
  print("standard gait, dWorldStep", sg_row);
  const Row g0 = walk_all(model, mapping, generation0, settings);
  print("generation 0 (SG mutated once)", g0);
  auto quick_settings = settings;
  quick_settings.world = evo::sim::biped_world_config(0.01, evo::sim::StepMethod::kQuick, 20);
  const Row q = walk_all(model, mapping, generation0, quick_settings);
  print("generation 0, QuickStep 20 iter.", q);
  // A 20 ms step with the servo gain halved (gain x step stays 0.6, no overshoot): the same
  // gaits' fitness under both, each with its own T_SG, as evidence it models the same walk.
  auto coarse_settings = settings;
  coarse_settings.world = evo::sim::biped_world_config(0.02, evo::sim::StepMethod::kStandard);
  coarse_settings.options.servo_gain = 30.0;
  const Row c = walk_all(model, mapping, generation0, coarse_settings);
  print("generation 0, dWorldStep 20 ms", c);
  {
    const evo::sim::detail::GaitKondo17Problem coarse(model, coarse_settings);
    int same_outcome = 0;
    double largest = 0.0;
    double sum_difference = 0.0;
    for (const auto& genome : generation0) {
      const auto fine_eval = problem.evaluate(genome, 1);
      const auto coarse_eval = coarse.evaluate(genome, 1);
      // 0 fell, 1 missed the gate (or stopped short), 2 crossed inside it.
      const auto outcome = [](const evo::algorithms::Evaluation& e) {
        if (e.measures.at("fell") != 0.0) return 0;
        return e.measures.at("in_gate") != 0.0 && e.measures.at("crossed") != 0.0 ? 2 : 1;
      };
      same_outcome += outcome(fine_eval) == outcome(coarse_eval) ? 1 : 0;
      const double difference = std::abs(fine_eval.fitness - coarse_eval.fitness);
      largest = std::max(largest, difference);
      sum_difference += difference;
    }
    std::printf("20 ms vs 10 ms: T_SG %.2f s vs %.2f s; same outcome (fell / missed / "
                "crossed) for %d of %d gaits; |fitness difference| mean %.3f, largest %.3f\n",
                coarse.t_sg(), problem.t_sg(), same_outcome, mutants,
                sum_difference / mutants, largest);
    std::printf("dWorldStep 20 ms vs 10 ms CPU per evaluation: %.2fx faster\n",
                (g0.cpu / g0.evaluations) / (c.cpu / c.evaluations));
  }

  // The evaluation-noise model: the standard gait under slip 0.3 and 2 degrees of backlash,
  // one walk per seed.
  auto noisy = settings;
  noisy.slip = 0.3;
  noisy.backlash = 2.0;
  const int seeds = quick ? 4 : 10;
  int fell = 0;
  int missed = 0;
  double sum = 0.0;
  double sum2 = 0.0;
  for (int seed = 1; seed <= seeds; ++seed) {
    const auto walk = evo::sim::detail::walk_gait(model, mapping, sg[0].gait(), noisy,
                                                  static_cast<std::uint64_t>(seed));
    const double f = walk.fell ? 0.0 : (walk.crossed && walk.in_gate ? problem.t_sg() / walk.time : 0.1);
    fell += walk.fell ? 1 : 0;
    missed += !walk.fell && !(walk.crossed && walk.in_gate) ? 1 : 0;
    sum += f;
    sum2 += f * f;
  }
  const double mean = sum / seeds;
  std::printf("standard gait under noise (slip 0.3, backlash 2 deg), %d seeds: fitness %.3f +- %.3f "
              "(sd), %d fell, %d missed the gate\n",
              seeds, mean, std::sqrt(std::max(0.0, sum2 / seeds - mean * mean)), fell, missed);

  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  const double per_eval = g0.cpu / g0.evaluations;
  std::printf("dWorldStep vs QuickStep CPU per step: %.2fx\n",
              (g0.cpu / g0.steps) / (q.cpu / q.steps));
  std::printf("Paper VII's 900 evaluations at generation 0's cost: %.0f s on 1 core, %.0f s on %u "
              "cores (target: under 120 s)\n",
              900 * per_eval, 900 * per_eval / cores, cores);
  return 0;
}
