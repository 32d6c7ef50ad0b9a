#pragma once
// Heritage fitness (thesis §6.2 future work: "fitness inherited from ancestors with a
// discount factor" instead of re-evaluations), shared by the engines.
//
// With discount gamma, every individual carries a fitness estimate F and a weight W (the
// discounted number of evaluations behind F). An initial individual: F = f, W = 1. A child
// of parents with mean estimate F_p and mean weight W_p, evaluated once with f:
//   W = 1 + gamma W_p,  F = (f + gamma W_p F_p) / W,
// i.e. the mean of its own and its ancestors' evaluations, an ancestor k generations back
// weighted gamma^k (with one parent per generation exactly; with two, their mean). gamma = 0
// is plain single evaluation. Parents whose fitness is not finite (failed evaluations) are
// left out; with none left the child has no prior.

#include <cmath>
#include <initializer_list>

#include "algorithms/contracts.hpp"
#include "algorithms/detail/checks.hpp"
#include "algorithms/engine.hpp"

namespace evo::algorithms::detail {

/// Returns DemeSpec.heritage if it lies in [0, 1); else throws InvalidInput naming the field.
inline double checked_heritage(double value) {
  if (!std::isfinite(value) || value < 0.0 || value >= 1.0) {
    std::ostringstream message;
    message << "demes.heritage: " << value << " is outside [0, 1)";
    throw InvalidInput(message.str());
  }
  return value;
}

/// Stores the parents' discounted weight and mean estimate in `child` (before it is told).
inline void set_heritage_prior(Individual& child, double gamma,
                               std::initializer_list<const Individual*> parents) {
  child.heritage_weight = 0.0;
  child.heritage_prior = 0.0;
  if (gamma <= 0.0) return;
  double weight = 0.0;
  double estimate = 0.0;
  int count = 0;
  for (const Individual* parent : parents) {
    if (!std::isfinite(parent->fitness)) continue;
    weight += parent->heritage_weight > 1.0 ? parent->heritage_weight : 1.0;
    estimate += parent->fitness;
    ++count;
  }
  if (count == 0) return;
  child.heritage_weight = gamma * weight / count;
  child.heritage_prior = estimate / count;
}

/// Tells `individual` its own evaluation: blends it with the stored prior (file comment).
inline void tell_heritage(Individual& individual, double evaluation) {
  const double prior_weight = individual.heritage_weight;
  if (prior_weight > 0.0 && std::isfinite(evaluation)) {
    individual.fitness =
        (evaluation + prior_weight * individual.heritage_prior) / (1.0 + prior_weight);
    individual.heritage_weight = 1.0 + prior_weight;
  } else {
    individual.fitness = evaluation;
    individual.heritage_weight = 1.0;
  }
}

/// Writes an individual's fitness and heritage fields into a snapshot entry.
template <typename State>
void save_individual(const Individual& individual, bool evaluated, State& saved) {
  *saved.mutable_genome() = individual.genome;
  saved.set_fitness(individual.fitness);
  saved.set_evaluated(evaluated);
  saved.set_heritage_weight(individual.heritage_weight);
  saved.set_heritage_prior(individual.heritage_prior);
}

/// Reads an individual back from a snapshot entry (the genome validated by the caller).
template <typename State>
Individual load_individual(const State& saved) {
  return {saved.genome(), saved.fitness(), saved.heritage_weight(), saved.heritage_prior()};
}

}  // namespace evo::algorithms::detail
