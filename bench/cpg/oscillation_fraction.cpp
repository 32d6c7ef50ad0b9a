// cpg_oscillation_fraction: the pilot study of Paper VI (thesis §5.4.1): for each CPG model,
// N random genomes (default 1 000) drawn uniformly within the cpg.oscillation schema's
// bounds, each evaluated by cpg.oscillation; prints the fraction oscillating (peak-to-peak >
// 0.1 after settling), the same among the networks with at least one active output unit
// (the others are silent by construction), the fraction that diverged, the mean number of active units and the
// CPU time per evaluation, next to the thesis's reported fractions. Exit 0.
//
// Usage: cpg_oscillation_fraction [N | --quick] [SEED]   (--quick: N = 100)

#include <time.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "algorithms/representation.hpp"
#include "algorithms/rng.hpp"
#include "sim/problems/builtin.hpp"

namespace {

double cpu_seconds() {
  timespec now{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &now);
  return static_cast<double>(now.tv_sec) + 1e-9 * static_cast<double>(now.tv_nsec);
}

}  // namespace

int main(int argc, char** argv) {
  int n = 1000;
  std::uint64_t seed = 1;
  if (argc > 1) n = std::strcmp(argv[1], "--quick") == 0 ? 100 : std::atoi(argv[1]);
  if (argc > 2) seed = std::strtoull(argv[2], nullptr, 10);
  if (n <= 0) {
    std::fprintf(stderr, "usage: cpg_oscillation_fraction [N | --quick] [SEED]\n");
    return 2;
  }
  struct Row {
    const char* model;
    const char* thesis;
  };
  const Row rows[] = {{"OSCILLATOR", "> 90 %"}, {"MATSUOKA", "~ 30 %"}, {"CTRNN", "< 1 %"}, {"EKEBERG", "< 1 %"}};
  std::printf("%d random 5-unit networks per model, seed %llu (thesis §5.4.1)\n", n,
              static_cast<unsigned long long>(seed));
  std::printf("%-11s %12s %10s %18s %10s %12s %14s\n", "model", "oscillating", "thesis",
              "of those w/ output", "diverged", "mean units", "us/evaluation");
  for (const Row& row : rows) {
    evo::proto::ProblemSpec spec;
    spec.set_name("cpg.oscillation");
    evo::proto::CpgPilotNetwork::Model model = evo::proto::CpgPilotNetwork::MATSUOKA;
    evo::proto::CpgPilotNetwork::Model_Parse(row.model, &model);
    spec.mutable_cpg_oscillation()->mutable_network()->set_model(model);
    const auto problem = evo::sim::builtin_problems().make(spec);
    evo::proto::VariationSpec variation;
    variation.mutable_vector();
    const auto representation = evo::algorithms::make_representation(problem->schema(), variation);
    evo::algorithms::Rng rng(seed);
    int oscillating = 0;
    int diverged = 0;
    int with_output = 0;
    int oscillating_with_output = 0;
    double units = 0.0;
    double cpu = 0.0;
    for (int i = 0; i < n; ++i) {
      const auto genome = representation->random_genome(rng);
      const double t0 = cpu_seconds();
      const auto e = problem->evaluate(genome, static_cast<std::uint64_t>(i));
      cpu += cpu_seconds() - t0;
      oscillating += e.measures.at("oscillating") > 0.5 ? 1 : 0;
      diverged += e.measures.at("diverged") > 0.5 ? 1 : 0;
      if (e.measures.at("has_output") > 0.5) {
        ++with_output;
        oscillating_with_output += e.measures.at("oscillating") > 0.5 ? 1 : 0;
      }
      units += e.measures.at("units");
    }
    std::printf("%-11s %11.1f%% %10s %12.1f%% of %3d %9.1f%% %12.2f %14.1f\n", row.model,
                100.0 * oscillating / n, row.thesis,
                with_output > 0 ? 100.0 * oscillating_with_output / with_output : 0.0, with_output,
                100.0 * diverged / n, units / n, 1e6 * cpu / n);
  }
  return 0;
}
