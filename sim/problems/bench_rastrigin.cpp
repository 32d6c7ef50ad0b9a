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

namespace evo::sim {
namespace {

// The customary Rastrigin constants: A = 10 and the bounds +-5.12.
constexpr double kA = 10.0;
constexpr double kBound = 5.12;
constexpr int kDefaultDim = 10;
constexpr int kMaxDim = 100000;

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
  int dim_{kDefaultDim};
};

}  // namespace

void register_bench_rastrigin(algorithms::ProblemRegistry& registry) {
  registry.add("bench.rastrigin", "negated n-D Rastrigin on [-5.12, 5.12]^dim, maximum 0 at 0",
               [](const proto::ProblemSpec& spec) -> std::unique_ptr<const algorithms::Problem> {
                 algorithms::reject_unknown_params(spec, {"dim"});
                 const int dim = detail::int_param_or(spec, "dim", kDefaultDim, 1, kMaxDim);
                 return std::make_unique<BenchRastrigin>(dim);
               });
}

}  // namespace evo::sim
