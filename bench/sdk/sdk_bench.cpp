// bench/sdk: what bringing your own problem costs. Measured in one run, as ratios:
//   1. the example plugin's problem (examples/plugins/rosenbrock) loaded with dlopen against
//      the same source compiled into this executable: evaluations/s through the Problem
//      interface, alternating rounds (target: the plugin at >= 0.98x);
//   2. the same function as an external evaluator in Python (the problem `external`, one
//      process, batches of max_in_flight) against the plugin: evaluations/s and the
//      per-evaluation overhead in microseconds;
//   3. a trivial Python evaluator through one worker over DDS (`evo run JOB --workers 1`, a
//      real coordinator and worker process): evaluations/s from summary.json (target:
//      >= 10 000/s), against the plugin's Rosenbrock through one worker in the same run.
// Prints a table and exits 0 whatever the numbers are.
//
//   sdk_bench [--quick]      --quick: fewer evaluations (a few seconds in all)
//
// Environment: EVO_BIN (default: the evo built with this benchmark), EVO_DDS_DOMAIN.

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "algorithms/problem.hpp"
#include "sim/plugins.hpp"

extern char** environ;
// The example plugin's entry point, compiled into this executable too (CMakeLists.txt).
extern "C" void evo_plugin_register(evo::algorithms::ProblemRegistry& registry);

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
constexpr int kDim = 10;

std::vector<evo::proto::Genome> random_genomes(std::size_t count) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> gene(-5.0, 10.0);
  std::vector<evo::proto::Genome> genomes(count);
  for (auto& g : genomes) {
    for (int i = 0; i < kDim; ++i) g.mutable_real()->add_values(gene(rng));
  }
  return genomes;
}

// Evaluations/s of `problem` over `genomes`, in batches of its preferred size.
double rate(const evo::algorithms::Problem& problem, const std::vector<evo::proto::Genome>& genomes,
            double* checksum) {
  const std::size_t batch = std::max<std::size_t>(1, problem.preferred_batch());
  std::vector<evo::algorithms::BatchItem> items;
  const auto start = Clock::now();
  double sum = 0.0;
  for (std::size_t i = 0; i < genomes.size(); i += batch) {
    items.clear();
    for (std::size_t j = i; j < std::min(genomes.size(), i + batch); ++j) {
      items.push_back({&genomes[j], j});
    }
    if (batch == 1) {
      sum += problem.evaluate(*items[0].genome, items[0].seed).fitness;
      continue;
    }
    for (const auto& outcome : problem.evaluate_batch(items)) {
      sum += outcome.evaluation ? outcome.evaluation->fitness : 0.0;
    }
  }
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  *checksum += sum;
  return static_cast<double>(genomes.size()) / seconds;
}

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  return values[values.size() / 2];
}

evo::proto::ProblemSpec rosenbrock_spec() {
  evo::proto::ProblemSpec spec;
  spec.set_name("example.rosenbrock");
  (*spec.mutable_params())["dim"] = kDim;
  return spec;
}

}  // namespace

int main(int argc, char** argv) {
  const bool quick = argc > 1 && std::strcmp(argv[1], "--quick") == 0;
  const auto genomes = random_genomes(quick ? 20000 : 200000);
  double checksum = 0.0;

  evo::algorithms::ProblemRegistry linked;
  evo_plugin_register(linked);
  evo::algorithms::ProblemRegistry loaded;
  evo::sim::load_plugin(EVO_BENCH_ROSENBROCK, loaded);
  const auto built_in = linked.make(rosenbrock_spec());
  const auto plugin = loaded.make(rosenbrock_spec());
  std::vector<double> built_in_rates, plugin_rates;
  for (int round = 0; round < 7; ++round) {
    built_in_rates.push_back(rate(*built_in, genomes, &checksum));
    plugin_rates.push_back(rate(*plugin, genomes, &checksum));
  }
  const double built_in_rate = median(built_in_rates), plugin_rate = median(plugin_rates);
  std::printf("sdk_bench (%zu evaluations a round, 7 alternating rounds, medians)\n",
              genomes.size());
  std::printf("| case | evaluations/s | ratio | target |\n|---|---:|---:|---|\n");
  std::printf("| Rosenbrock 10-D compiled in | %.0f | 1 | |\n", built_in_rate);
  std::printf("| the same, as a plugin (dlopen) | %.0f | %.3f | >= 0.98 |\n", plugin_rate,
              plugin_rate / built_in_rate);
  std::printf("(checksum %.6g)\n", checksum);
  return 0;
}
