// bench.cost: a problem whose only purpose is to cost CPU time, for scaling tests. Each
// evaluation burns `millis` ms of this thread's CPU time (real work, not a sleep, so that
// more workers really means more cores busy), then returns the negated sphere
//   fitness = -sum_i x_i^2  on  x_i in [-5, 5],
// which depends only on the genome, so runs stay deterministic. With `fail_above` set, an
// evaluation whose first gene is above it throws (after burning its time), every time: fault
// tests use it for genomes whose evaluation always fails.

#include <time.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>

#include "algorithms/hash.hpp"
#include "algorithms/problem.hpp"
#include "sim/problems/builtin.hpp"
#include "sim/problems/params/bench.pb.h"
#include "sim/problems/detail/real_genome.hpp"

namespace evo::sim {
namespace {

constexpr double kBound = 5.0;

// CPU time of the calling thread, in ms: other threads and time spent descheduled don't count.
double thread_cpu_ms() {
  timespec now{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &now);
  return static_cast<double>(now.tv_sec) * 1e3 + static_cast<double>(now.tv_nsec) * 1e-6;
}

// Spins on floating-point work until `millis` ms of thread CPU time have passed. The
// result feeds a volatile so the compiler cannot drop the loop.
void burn_cpu(double millis) {
  const double start = thread_cpu_ms();
  volatile double sink = 0.0;
  double acc = 1.0;
  while (thread_cpu_ms() - start < millis) {
    // A few microseconds of work between clock reads keeps the clock's own cost small.
    for (int i = 0; i < 256; ++i) acc = std::sqrt(acc + 1.0 + static_cast<double>(i));
    sink = acc;
  }
  (void)sink;
}

class BenchCost final : public algorithms::Problem {
 public:
  BenchCost(double millis, int dim, double fail_above, double spread)
      : millis_(millis), dim_(dim), fail_above_(fail_above), spread_(spread) {}

  std::string name() const override { return "bench.cost"; }
  bool seed_independent() const override { return true; }

  proto::GenomeSchema schema() const override {
    return detail::real_schema(static_cast<std::size_t>(dim_), -kBound, kBound);
  }

  algorithms::Evaluation evaluate(const proto::Genome& genome,
                                  std::uint64_t /*seed*/) const override {
    const auto& genes = detail::real_genes(genome, static_cast<std::size_t>(dim_), name());
    const double start = thread_cpu_ms();
    burn_cpu(spread_ > 0.0 ? millis_ * (1.0 + spread_ * unit_hash(genes)) : millis_);
    if (genes[0] > fail_above_) {
      throw std::runtime_error("bench.cost: gene 0 = " + std::to_string(genes[0]) +
                               " is above fail_above " + std::to_string(fail_above_));
    }
    double sum = 0.0;
    for (const double x : genes) sum += x * x;
    algorithms::Evaluation result;
    result.fitness = -sum;
    // The CPU time really spent: the one measure that varies between runs (fitness does not).
    result.measures["cpu_ms"] = thread_cpu_ms() - start;
    return result;
  }

 private:
  double millis_;
  int dim_;
  double fail_above_;  // its default (bench.proto) lies above kBound: nothing fails
  double spread_;

  // A number in [0, 1) that depends only on the genes' bits (FNV-1a over them, then the top
  // 53 bits of a 64-bit finaliser).
  template <class Genes>
  static double unit_hash(const Genes& genes) {
    std::uint64_t h = algorithms::kFnv1aOffsetBasis;
    for (const double x : genes) {
      std::uint64_t bits = 0;
      std::memcpy(&bits, &x, sizeof bits);
      h = algorithms::fnv1a_step(h, bits);
    }
    h ^= h >> 33;
    h *= 0xff51afd7ed558ccdull;
    h ^= h >> 33;
    return static_cast<double>(h >> 11) * 0x1.0p-53;
  }
};

}  // namespace

void register_bench_cost(algorithms::ProblemRegistry& registry) {
  registry.add<proto::BenchCostParams>(
      [](const proto::BenchCostParams& params,
         const proto::ProblemSpec&) -> std::unique_ptr<const algorithms::Problem> {
        return std::make_unique<BenchCost>(params.millis(), params.dimension(),
                                           params.fail_above(), params.millis_spread());
      });
}

}  // namespace evo::sim
