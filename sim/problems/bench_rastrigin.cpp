// bench.rastrigin: the n-dimensional Rastrigin function, negated so that it is maximised,
//   fitness = -(10 n + sum_i (x_i^2 - 10 cos(2 pi x_i)))  on  x_i in [-5.12, 5.12],
// with its global maximum 0 at the origin and a regular grid of local optima around it.

#include <cmath>
#include <memory>
#include <numbers>
#include <string>

#include "algorithms/problem.hpp"
#include "sim/problems/builtin.hpp"
#include "sim/problems/detail/real_genome.hpp"
#include "sim/problems/params/bench.pb.h"

namespace evo::sim {
namespace {

// The customary Rastrigin constants: A = 10 and the bounds +-5.12.
constexpr double kA = 10.0;
constexpr double kBound = 5.12;

class BenchRastrigin final : public algorithms::Problem {
 public:
  explicit BenchRastrigin(int dim) : dim_(dim) {}

  std::string name() const override { return "bench.rastrigin"; }
  bool seed_independent() const override { return true; }

  proto::GenomeSchema schema() const override {
    return detail::real_schema(static_cast<std::size_t>(dim_), -kBound, kBound);
  }

  algorithms::Evaluation evaluate(const proto::Genome& genome,
                                  std::uint64_t /*seed*/) const override {
    const auto& genes = detail::real_genes(genome, static_cast<std::size_t>(dim_), name());
    double sum = kA * dim_;
    double norm2 = 0.0;
    for (const double x : genes) {
      sum += x * x - kA * std::cos(2.0 * std::numbers::pi * x);
      norm2 += x * x;
    }
    algorithms::Evaluation result;
    result.fitness = -sum;
    result.measures["distance_to_optimum"] = std::sqrt(norm2);
    return result;
  }

 private:
  int dim_;
};

}  // namespace

void register_bench_rastrigin(algorithms::ProblemRegistry& registry) {
  registry.add<proto::BenchRastriginParams>(
      [](const proto::BenchRastriginParams& params,
         const proto::ProblemSpec&) -> std::unique_ptr<const algorithms::Problem> {
        return std::make_unique<BenchRastrigin>(params.dimension());
      });
}

}  // namespace evo::sim
