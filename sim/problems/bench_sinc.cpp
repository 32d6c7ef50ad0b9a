// bench.sinc: the thesis's numerical example (§3.3, eq. 3.2),
//   maximise f(x, y) = sin x sin y / (x y)  on  x, y in [-half_width, half_width],
// whose global maximum is f(0, 0) = 1 (the limit) among many local maxima and minima.

#include <cmath>
#include <memory>
#include <string>

#include "algorithms/problem.hpp"
#include "sim/problems/builtin.hpp"
#include "sim/problems/params/bench.pb.h"
#include "sim/problems/detail/real_genome.hpp"

namespace evo::sim {
namespace {

// The thesis leaves the half width d "an arbitrary, positive real number" and draws f on
// x, y in [-20, 20] (Figure 3.6); that drawn domain is half_width's default (bench.proto).

// sin(t)/t with its limit 1 at t = 0. Below 1e-4 the Taylor series 1 - t^2/6 + t^4/120 is
// exact to double precision (the next term is below 2e-28), and avoids 0/0.
double sinc(double t) {
  if (std::abs(t) < 1e-4) {
    const double t2 = t * t;
    return 1.0 - t2 / 6.0 + t2 * t2 / 120.0;
  }
  return std::sin(t) / t;
}

class BenchSinc final : public algorithms::Problem {
 public:
  explicit BenchSinc(double half_width) : half_width_(half_width) {}

  std::string name() const override { return "bench.sinc"; }
  bool seed_independent() const override { return true; }

  proto::GenomeSchema schema() const override {
    return detail::real_schema(2, -half_width_, half_width_);
  }

  algorithms::Evaluation evaluate(const proto::Genome& genome,
                                  std::uint64_t /*seed*/) const override {
    const auto& genes = detail::real_genes(genome, 2, name());
    const double x = genes[0];
    const double y = genes[1];
    algorithms::Evaluation result;
    result.fitness = sinc(x) * sinc(y);
    // How far from the global maximum at the origin: a progress measure independent of f.
    result.measures["distance_to_optimum"] = std::hypot(x, y);
    return result;
  }

 private:
  double half_width_;
};

}  // namespace

void register_bench_sinc(algorithms::ProblemRegistry& registry) {
  registry.add<proto::BenchSincParams>(
      [](const proto::BenchSincParams& params,
         const proto::ProblemSpec&) -> std::unique_ptr<const algorithms::Problem> {
        return std::make_unique<BenchSinc>(params.half_width());
      });
}

}  // namespace evo::sim
