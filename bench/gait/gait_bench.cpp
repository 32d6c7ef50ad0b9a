// gait_bench: the cost of gait.kondo17 evaluations (Paper VII), measured in one run on one
// core (thread CPU time, so other load on the machine does not count).
//
// Rows: the standard gait (SG), and mutated copies of it as generation 0 of a run draws
// them (the gait representation's seeded random genomes: some fall early, most walk the
// course), at the problem's defaults (dWorldStep, 20 ms, servo gain 50 /s) and at the finer
// set-up the problem had before (10 ms, gain 60 /s); the best gait of a 900-evaluation run
// (examples/gaits/genomes/kondo17_best.textproto) stands for the faster gaits of later
// generations. For each: ODE steps per CPU second, evaluations per CPU
// second, mean simulated seconds per evaluation. Then how far the step size moves outcomes
// (fell / missed the gate / crossed inside it) against the 10 ms walk, for 20 ms and for
// 5 ms, the same stepping with QuickStep for comparison (the robot does not stay up with it:
// see gait_kondo17.cpp), the default lazy motor bounds against bounding every motor
// (BipedOptions::lazy_motor_bounds: the same physics, fewer LCP pivots), Paper VII's own
// 4.6 s gait cycle (ramp_step 1/6) against the default 5.4 s, the walk cache against
// none (generation 0 and children of it, as a run walks them), the noise model on
// the SG, and the projected CPU time of the
// 900-evaluation experiment on this machine's cores. Ratios only, no assertions; exit 0.
//
// Usage: gait_bench [--quick] (default 30 mutated gaits, --quick 6).

#include <google/protobuf/text_format.h>
#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <thread>
#include <vector>

#include "algorithms/representation.hpp"
#include "algorithms/rng.hpp"
#include "proto/evo.pb.h"
#include "sim/data_files.hpp"
#include "sim/problems/builtin.hpp"
#include "sim/problems/detail/gait_problem.hpp"
#include "sim/problems/detail/gait_walk.hpp"
#include "sim/robots/kondo17.hpp"

namespace {

using evo::sim::detail::GaitWalkResult;
using evo::sim::detail::GaitWalkSettings;

double thread_cpu_seconds() {
  timespec now{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &now);
  return static_cast<double>(now.tv_sec) + 1e-9 * static_cast<double>(now.tv_nsec);
}

struct Row {
  double cpu{0.0};
  double steps{0.0};
  double retaken{0.0};  // steps taken again (lazy motor bounds)
  double simulated{0.0};
  int evaluations{0};
  std::vector<GaitWalkResult> walks;
};

Row walk_all(const evo::sim::ArticulatedModel& model, const evo::sim::ServoMapping& mapping,
             const std::vector<evo::proto::Genome>& genomes, const GaitWalkSettings& settings,
             evo::sim::detail::GaitWalkCache* cache = nullptr) {
  Row row;
  const double start = thread_cpu_seconds();
  for (const auto& genome : genomes) {
    row.walks.push_back(
        evo::sim::detail::walk_gait(model, mapping, genome.gait(), settings, 1, {}, cache));
    row.steps += static_cast<double>(row.walks.back().steps);
    row.retaken += static_cast<double>(row.walks.back().retaken_steps);
    row.simulated += row.walks.back().time;
    ++row.evaluations;
  }
  row.cpu = thread_cpu_seconds() - start;
  return row;
}

void print(const char* label, const Row& row) {
  std::printf("%-38s %4d evals %7.0f steps/s %6.2f evals/s %5.1f s simulated/eval %6.1f ms/eval\n",
              label, row.evaluations, row.steps / row.cpu, row.evaluations / row.cpu,
              row.simulated / row.evaluations, 1000.0 * row.cpu / row.evaluations);
}

double ms_per_eval(const Row& row) { return 1000.0 * row.cpu / row.evaluations; }

// 0 fell, 1 missed the gate (or stopped short), 2 crossed inside it.
int outcome(const GaitWalkResult& walk) {
  if (walk.fell || walk.blown_up) return 0;
  return walk.crossed && walk.in_gate ? 2 : 1;
}

// Fitness as the problem scores it, with `t_sg` the standard gait's time in that set-up.
double fitness(const GaitWalkResult& walk, double t_sg) {
  const int o = outcome(walk);
  return o == 0 ? 0.0 : (o == 1 ? evo::sim::detail::kPaper7MissedGateFitness : t_sg / walk.time);
}

GaitWalkSettings with_step(GaitWalkSettings settings, double time_step, double servo_gain,
                           evo::sim::StepMethod method = evo::sim::StepMethod::kStandard) {
  settings.world.time_step = time_step;
  settings.world.method = method;
  settings.options.servo_gain = servo_gain;
  return settings;
}

int same_outcomes(const Row& first, const Row& second) {
  int same = 0;
  for (std::size_t i = 0; i < first.walks.size(); ++i) {
    same += outcome(first.walks[i]) == outcome(second.walks[i]) ? 1 : 0;
  }
  return same;
}

// How `other`'s walks of the same gaits compare with `reference`'s.
void compare(const char* label, const Row& other, double other_t_sg, const Row& reference,
             double reference_t_sg) {
  const int same = same_outcomes(other, reference);
  double sum = 0.0;
  double largest = 0.0;
  for (std::size_t i = 0; i < reference.walks.size(); ++i) {
    const double difference =
        std::abs(fitness(other.walks[i], other_t_sg) - fitness(reference.walks[i], reference_t_sg));
    sum += difference;
    largest = std::max(largest, difference);
  }
  std::printf(
      "%s vs 10 ms: same outcome (fell / missed / crossed) for %d of %zu gaits; "
      "|fitness difference| mean %.3f, largest %.3f\n",
      label, same, reference.walks.size(), sum / static_cast<double>(reference.walks.size()),
      largest);
}

}  // namespace

int main(int argc, char** argv) {
  const bool quick = argc > 1 && std::strcmp(argv[1], "--quick") == 0;
  const int mutants = quick ? 6 : 30;
  evo::proto::ProblemSpec spec;
  spec.set_name("gait.kondo17");
  const auto built = evo::sim::builtin_problems().make(spec);
  const auto& problem = dynamic_cast<const evo::sim::detail::GaitKondo17Problem&>(*built);
  const evo::sim::ArticulatedModel& model = problem.model();
  const evo::sim::ServoMapping mapping = evo::sim::kondo17::servo_mapping(model);
  const GaitWalkSettings& settings = problem.settings();
  std::printf(
      "gait.kondo17 defaults: %.0f ms step, servo gain %.0f /s; T_SG %.2f s simulated "
      "(Paper VII robot: 36.4 s)\n",
      1000.0 * settings.world.time_step, settings.options.servo_gain, problem.t_sg());

  const auto representation = evo::algorithms::make_representation(problem.schema(), {});
  evo::algorithms::Rng rng(42);
  std::vector<evo::proto::Genome> sg(1);
  *sg[0].mutable_gait() = evo::sim::kondo17::standard_gait();
  std::vector<evo::proto::Genome> best(1);
  {
    std::ifstream in(
        evo::sim::find_data_file("gaits/genomes/kondo17_best.textproto", "genome file"));
    std::stringstream text;
    text << in.rdbuf();
    evo::proto::BestIndividual saved;
    if (!google::protobuf::TextFormat::ParseFromString(text.str(), &saved)) {
      std::fprintf(stderr, "gait_bench: gaits/genomes/kondo17_best.textproto does not parse\n");
      return 1;
    }
    best[0] = saved.genome();
  }
  std::vector<evo::proto::Genome> generation0;
  for (int i = 0; i < mutants; ++i) generation0.push_back(representation->random_genome(rng));

  const GaitWalkSettings fine = with_step(settings, 0.01, 60.0);
  const GaitWalkSettings finer = with_step(settings, 0.005, 60.0);
  const Row sg_row = walk_all(model, mapping, sg, settings);
  print("standard gait, defaults", sg_row);
  const Row sg_fine = walk_all(model, mapping, sg, fine);
  print("standard gait, 10 ms", sg_fine);
  const Row sg_finer = walk_all(model, mapping, sg, finer);
  const Row g0 = walk_all(model, mapping, generation0, settings);
  print("generation 0 (SG mutated once), defaults", g0);
  const Row g0_fine = walk_all(model, mapping, generation0, fine);
  print("generation 0, 10 ms", g0_fine);
  const Row g0_finer = walk_all(model, mapping, generation0, finer);
  print("generation 0, 5 ms", g0_finer);
  const Row best_row = walk_all(model, mapping, best, settings);
  print("an evolved gait (run's best), defaults", best_row);
  // Lazy against bounded motors: the CPU per step varies from minute to minute on this
  // machine, so both alternate for three rounds and the least CPU of each counts.
  GaitWalkSettings bounded = settings;
  bounded.options.lazy_motor_bounds = false;
  Row g0_bounded = walk_all(model, mapping, generation0, bounded);
  double lazy_cpu = g0.cpu;
  for (int round = 1; round < 3; ++round) {
    lazy_cpu = std::min(lazy_cpu, walk_all(model, mapping, generation0, settings).cpu);
    g0_bounded.cpu = std::min(g0_bounded.cpu, walk_all(model, mapping, generation0, bounded).cpu);
  }
  Row g0_least = g0;
  g0_least.cpu = lazy_cpu;
  print("generation 0, defaults, least of 3", g0_least);
  print("generation 0, every motor bounded, least", g0_bounded);
  const Row q = walk_all(model, mapping, generation0,
                         with_step(settings, 0.01, 60.0, evo::sim::StepMethod::kQuick));
  print("generation 0, QuickStep 20 iter. 10 ms", q);
  // Paper VII's own cycle: its robot walked the SG's 8 cycles in 36.4 s, 4.6 s a cycle,
  // which is a ramp step of 1/6 s per unit of R.
  GaitWalkSettings paper_cycle = settings;
  paper_cycle.timing.ramp_step = 1.0 / 6.0;
  const Row sg_paper = walk_all(model, mapping, sg, paper_cycle);
  print("standard gait, Paper VII's 4.6 s cycle", sg_paper);
  const Row g0_paper = walk_all(model, mapping, generation0, paper_cycle);
  print("generation 0, Paper VII's 4.6 s cycle", g0_paper);

  // The walk cache (the default): generation 0 and then as many children of its gaits, in
  // order, through one cache that the standard gait's walk filled first (as the problem's
  // T_SG walk does), against no cache; the least CPU of 3 alternating rounds each.
  std::vector<evo::proto::Genome> lineage = generation0;
  for (int i = 0; i < mutants; ++i) {
    evo::proto::Genome child = generation0[static_cast<std::size_t>(
        rng.uniform_int(0, static_cast<int>(generation0.size()) - 1))];
    representation->mutate(child, rng);
    lineage.push_back(child);
  }
  Row uncached;
  Row cached;
  evo::sim::detail::GaitWalkCache::Counts cache_counts;
  for (int round = 0; round < 3; ++round) {
    evo::sim::detail::GaitWalkCache cache(2048);
    walk_all(model, mapping, sg, settings, &cache);
    Row with = walk_all(model, mapping, lineage, settings, &cache);
    Row without = walk_all(model, mapping, lineage, settings);
    if (round == 0 || with.cpu < cached.cpu) cached = with;
    if (round == 0 || without.cpu < uncached.cpu) uncached = without;
    cache_counts = cache.counts();
  }
  int identical = 0;
  for (std::size_t i = 0; i < lineage.size(); ++i) {
    const GaitWalkResult& a = cached.walks[i];
    const GaitWalkResult& b = uncached.walks[i];
    identical += a.time == b.time && a.forward == b.forward && a.lateral == b.lateral &&
                         a.max_lateral == b.max_lateral && a.steps == b.steps &&
                         a.fell == b.fell && a.crossed == b.crossed
                     ? 1
                     : 0;
  }
  print("generation 0 + children, walk cache", cached);
  print("generation 0 + children, no cache", uncached);

  std::printf("defaults vs 10 ms CPU per evaluation of generation 0: %.2fx faster\n",
              ms_per_eval(g0_fine) / ms_per_eval(g0));
  std::printf(
      "lazy motor bounds (the default) vs every motor bounded, least CPU per step of "
      "generation 0 in 3 alternating rounds: %.2fx faster (%.1f %% of the steps taken twice); same "
      "outcome for %d of "
      "%zu gaits\n",
      (g0_bounded.cpu / g0_bounded.steps) / (lazy_cpu / g0.steps), 100.0 * g0.retaken / g0.steps,
      same_outcomes(g0, g0_bounded), g0.walks.size());
  std::printf(
      "walk cache (the default) vs none, generation 0 and %d children of it, least CPU of 3 "
      "alternating rounds: %.2fx faster; %llu of %llu walks resumed from a checkpoint, %.1f %% of "
      "the steps not taken (the standard gait's walk included); the same walk, bit for bit, "
      "for %d of %zu\n",
      mutants, uncached.cpu / cached.cpu,
      static_cast<unsigned long long>(cache_counts.resumed),
      static_cast<unsigned long long>(cache_counts.walks),
      100.0 * static_cast<double>(cache_counts.skipped_steps) /
          static_cast<double>(cache_counts.steps),
      identical, lineage.size());
  const double t_sg_fine = sg_fine.walks[0].time;
  compare("defaults (20 ms)", g0, problem.t_sg(), g0_fine, t_sg_fine);
  compare("5 ms", g0_finer, sg_finer.walks[0].time, g0_fine, t_sg_fine);
  std::printf(
      "standard gait's end, sideways: %.3f m at the defaults, %.3f m at 10 ms, %.3f m at "
      "5 ms (gate half-width %.2f m; %s at 5 ms)\n",
      sg_row.walks[0].lateral, sg_fine.walks[0].lateral, sg_finer.walks[0].lateral,
      settings.gate_half_width, outcome(sg_finer.walks[0]) == 2 ? "inside" : "outside the gate");

  // The evaluation-noise model: the standard gait under slip 0.3 and 2 degrees of backlash,
  // one walk per seed.
  GaitWalkSettings noisy = settings;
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
    const double f = fitness(walk, problem.t_sg());
    fell += outcome(walk) == 0 ? 1 : 0;
    missed += outcome(walk) == 1 ? 1 : 0;
    sum += f;
    sum2 += f * f;
  }
  const double mean = sum / seeds;
  std::printf(
      "standard gait under noise (slip 0.3, backlash 2 deg), %d seeds: fitness %.3f +- %.3f "
      "(sd), %d fell, %d missed the gate\n",
      seeds, mean, std::sqrt(std::max(0.0, sum2 / seeds - mean * mean)), fell, missed);

  std::printf(
      "Paper VII's 4.6 s cycle vs the default 5.4 s: T_SG %.2f s vs %.2f s; generation 0 takes "
      "%.2fx fewer steps per evaluation (CPU %.2fx, one round each: the machine's speed drifts); "
      "same outcome for %d of %zu gaits\n",
      sg_paper.walks[0].time, problem.t_sg(), g0.steps / g0_paper.steps,
      ms_per_eval(g0) / ms_per_eval(g0_paper), same_outcomes(g0, g0_paper), g0.walks.size());

  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  std::printf("dWorldStep vs QuickStep CPU per step (10 ms): %.2fx\n",
              (g0_fine.cpu / g0_fine.steps) / (q.cpu / q.steps));
  for (const auto& [label, row] : {std::pair<const char*, const Row*>{"generation 0's", &g0},
                                   {"the evolved gait's", &best_row}}) {
    const double per_eval = row->cpu / row->evaluations;
    std::printf(
        "Paper VII's 900 evaluations at %s cost: %.0f s CPU, %.0f s on %u cores "
        "(target: under 120 s)\n",
        label, 900 * per_eval, 900 * per_eval / cores, cores);
  }
  return 0;
}
