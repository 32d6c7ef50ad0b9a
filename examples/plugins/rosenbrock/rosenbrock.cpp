// A problem plugin: the n-dimensional Rosenbrock function, minimised (its job file says
// `minimize: true`), with its minimum 0 at (1, ..., 1). docs/plugins.md walks through it.
#include <evo/plugin.hpp>

class Rosenbrock final : public evo::Problem {
 public:
  explicit Rosenbrock(int dim) : dim_(dim) {}
  std::string name() const override { return "example.rosenbrock"; }
  bool seed_independent() const override { return true; }  // no noise: results may be reused
  evo::GenomeSchema schema() const override { return evo::real_schema(dim_, -5.0, 10.0); }

  evo::Evaluation evaluate(const evo::Genome& genome, std::uint64_t /*seed*/) const override {
    const auto& x = evo::real_genes(genome, dim_, name());  // throws InvalidInput if malformed
    double sum = 0.0;
    for (int i = 0; i + 1 < dim_; ++i) {
      sum += 100.0 * (x[i + 1] - x[i] * x[i]) * (x[i + 1] - x[i] * x[i]) + (1 - x[i]) * (1 - x[i]);
    }
    return {.fitness = sum, .measures = {{"x0", x[0]}}};
  }

 private:
  int dim_;
};

EVO_PROBLEM_PLUGIN(registry) {
  registry.add("example.rosenbrock", "the n-D Rosenbrock function (minimise), 0 at (1, ..., 1)",
               [](const evo::ProblemSpec& spec) -> std::unique_ptr<const evo::Problem> {
                 evo::reject_unknown_params(spec, {"dim"});
                 return std::make_unique<Rosenbrock>(evo::int_param_or(spec, "dim", 10, 2, 1000));
               });
}
