// A problem plugin: the n-dimensional Rosenbrock function, minimised (its job file says
// `minimize: true`), with its minimum 0 at (1, ..., 1). docs/plugins.md walks through it.
#include <evo/plugin.hpp>

#include "rosenbrock.pb.h"  // RosenbrockParams, from rosenbrock.proto

class Rosenbrock final : public evo::Problem {
 public:
  explicit Rosenbrock(int dimension) : n_(dimension) {}
  std::string name() const override { return "example.rosenbrock"; }
  bool seed_independent() const override { return true; }  // no noise: results may be reused
  evo::GenomeSchema schema() const override { return evo::real_schema(n_, -5.0, 10.0); }

  evo::Evaluation evaluate(const evo::Genome& genome, std::uint64_t /*seed*/) const override {
    const auto& x = evo::real_genes(genome, n_, name());  // throws InvalidInput if malformed
    double sum = 0.0;
    for (int i = 0; i + 1 < n_; ++i) {
      sum += 100.0 * (x[i + 1] - x[i] * x[i]) * (x[i + 1] - x[i] * x[i]) + (1 - x[i]) * (1 - x[i]);
    }
    return {.fitness = sum, .measures = {{"x0", x[0]}}};
  }

 private:
  int n_;
};

// Name, summary, defaults and bounds come from RosenbrockParams' declaration.
EVO_PROBLEM_PLUGIN(registry) {
  registry.add<example::RosenbrockParams>(
      [](const example::RosenbrockParams& params, const evo::ProblemSpec&) {
        return std::make_unique<const Rosenbrock>(params.dimension());
      });
}
