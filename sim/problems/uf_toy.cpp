// uf.toy: Paper V's toy problem (§VI, Table II; see uf_toy.hpp) as an evolvable problem.
//
// Genome: a UTILITY genome with one polynomial U2(s) of one variable and degree D - 1
// (params "dimension" = D, default 4: Paper V's degree 3); U1 = 0 is fixed, as the paper
// allows "without restriction". Coefficients start in [-L, L] (params "range" = L, default 1).
// Fitness: the number of correct arbitration decisions, 0, 1 or 2: B1 must win at s = 0
// (U2(0) < 0, eq. (11)) and B2 at s = 1 (U2(1) > 0, eq. (12)); 2 means a correct solution.
// Measures: "correct" (1 or 0), "u2_at_0", "u2_at_1"; a genome with a non-finite coefficient
// scores 0 with "non_finite" = 1.
// Why a problem and not a Monte Carlo job: the fraction of random SUF genomes of uf.toy that
// score 2 is exactly I_D of Table II, so the same genome code that Papers IV and V evolve
// reproduces the table (tests/sim/problems/uf_toy_test.cpp), while a job can also evolve it.
// The fast direct estimate (no genomes) is estimate_toy_fraction().

#include "sim/problems/uf_toy.hpp"

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "algorithms/contracts.hpp"
#include "algorithms/problem.hpp"
#include "algorithms/rng.hpp"
#include "algorithms/uf/utility_set.hpp"
#include "sim/problems/builtin.hpp"
#include "sim/problems/params/uf.pb.h"
#include "sim/problems/detail/real_genome.hpp"

namespace evo::sim {
namespace {

// UfToyParams (sim/problems/params/uf.proto): dimension defaults to 4 (d = 3, the degree of
// Paper V's runs); Table II goes up to D = 214, and the degree D - 1 is bounded by the largest
// exponent a term may carry.
static_assert(algorithms::uf::kMaxExponent + 1 == 257, "uf.proto: UfToyParams.dimension's max");

class UfToy final : public algorithms::Problem {
 public:
  UfToy(std::uint32_t dimension, double range) : dimension_(dimension), range_(range) {}

  std::string name() const override { return "uf.toy"; }
  bool seed_independent() const override { return true; }

  proto::GenomeSchema schema() const override {
    proto::GenomeSchema schema;
    schema.set_kind(proto::GenomeSchema::UTILITY);
    schema.mutable_utility()->add_variables(1);
    schema.mutable_utility()->set_degree(dimension_ - 1);
    schema.mutable_utility()->set_coefficient_range(range_);
    return schema;
  }

  algorithms::Evaluation evaluate(const proto::Genome& genome,
                                  std::uint64_t /*seed*/) const override {
    if (!genome.has_utility()) {
      throw InvalidInput("uf.toy: genome: expected a utility genome");
    }
    const algorithms::uf::UtilitySet set(genome.utility(), {1});
    const proto::Polynomial& u2 = genome.utility().polynomials(0);
    for (int t = 0; t < u2.terms_size(); ++t) {
      if (u2.terms(t).exponents(0) >= dimension_) {
        throw InvalidInput("uf.toy: genome.utility.polynomials[0].terms[" + std::to_string(t) +
                           "].exponents: degree " + std::to_string(u2.terms(t).exponents(0)) +
                           " is above " + std::to_string(dimension_ - 1));
      }
    }
    algorithms::Evaluation result;
    if (!set.finite()) {
      result.measures["non_finite"] = 1.0;
      result.measures["correct"] = 0.0;
      return result;
    }
    const double zero = 0.0;
    const double one = 1.0;
    const double at_0 = set.evaluate(0, &zero);
    const double at_1 = set.evaluate(0, &one);
    // U1 = 0: B1 (navigate) must win where nothing is seen, B2 (turn) where something is.
    const int decisions = (at_0 < 0.0 ? 1 : 0) + (at_1 > 0.0 ? 1 : 0);
    result.fitness = decisions;
    result.measures["correct"] = decisions == 2 ? 1.0 : 0.0;
    result.measures["u2_at_0"] = at_0;
    result.measures["u2_at_1"] = at_1;
    return result;
  }

 private:
  std::uint32_t dimension_;
  double range_;
};

}  // namespace

bool toy_correct(const double* coefficients, std::size_t count) {
  if (count == 0) return false;
  double sum = 0.0;
  for (std::size_t i = 0; i < count; ++i) sum += coefficients[i];
  return coefficients[0] < 0.0 && sum > 0.0;
}

ToyEstimate estimate_toy_fraction(std::uint32_t dimension, std::uint64_t samples,
                                  std::uint64_t seed) {
  EVO_DEMAND(dimension >= 1);
  algorithms::Rng rng(seed);
  std::vector<double> a(dimension);
  ToyEstimate estimate;
  estimate.samples = samples;
  for (std::uint64_t k = 0; k < samples; ++k) {
    for (double& value : a) value = rng.uniform(-1.0, 1.0);
    if (toy_correct(a.data(), a.size())) ++estimate.correct;
  }
  return estimate;
}

void register_uf_toy(algorithms::ProblemRegistry& registry) {
  registry.add<proto::UfToyParams>(
      [](const proto::UfToyParams& params,
         const proto::ProblemSpec&) -> std::unique_ptr<const algorithms::Problem> {
        return std::make_unique<UfToy>(static_cast<std::uint32_t>(params.dimension()),
                                       params.coefficient_range());
      });
}

}  // namespace evo::sim
