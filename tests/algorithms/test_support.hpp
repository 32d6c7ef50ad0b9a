#pragma once
// Small builders shared by the algorithms/ tests: schemas, specs and test fitness functions.

#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include "algorithms/engine.hpp"
#include "proto/evo.pb.h"

namespace evo::algorithms::testing {

/// A real-vector schema of `n` genes in [lower, upper].
inline proto::GenomeSchema real_schema(int n, double lower, double upper) {
  proto::GenomeSchema schema;
  schema.set_kind(proto::GenomeSchema::REAL_VECTOR);
  for (int i = 0; i < n; ++i) {
    schema.add_lower(lower);
    schema.add_upper(upper);
  }
  return schema;
}

/// An integer-vector schema of `n` genes in [lower, upper].
inline proto::GenomeSchema int_schema(int n, double lower, double upper) {
  proto::GenomeSchema schema = real_schema(n, lower, upper);
  schema.set_kind(proto::GenomeSchema::INT_VECTOR);
  return schema;
}

/// A real genome holding `values`.
inline proto::Genome real_genome(const std::vector<double>& values) {
  proto::Genome genome;
  for (const double value : values) genome.mutable_real()->add_values(value);
  return genome;
}

inline std::vector<double> genes(const proto::Genome& genome) {
  if (genome.has_integer()) {
    return {genome.integer().values().begin(), genome.integer().values().end()};
  }
  return {genome.real().values().begin(), genome.real().values().end()};
}

/// Negated sphere (maximised, optimum 0 at the origin).
inline double sphere(const proto::Genome& genome) {
  double sum = 0.0;
  for (const double x : genes(genome)) sum += x * x;
  return -sum;
}

/// Negated Rastrigin (maximised, optimum 0 at the origin).
inline double rastrigin(const proto::Genome& genome) {
  const std::vector<double> x = genes(genome);
  double sum = 10.0 * static_cast<double>(x.size());
  for (const double xi : x) sum += xi * xi - 10.0 * std::cos(2.0 * std::numbers::pi * xi);
  return -sum;
}

/// A steady-state deme spec of `size` members.
inline proto::DemeSpec steady_state_deme(std::uint32_t size, double crossover, double mutation,
                                         std::uint32_t in_flight = 1) {
  proto::DemeSpec spec;
  spec.set_size(size);
  proto::SteadyStateSpec& engine = *spec.mutable_engine()->mutable_steady_state();
  engine.set_crossover_probability(crossover);
  engine.set_mutation_probability(mutation);
  engine.set_in_flight(in_flight);
  return spec;
}

/// A generational deme spec of `size` members.
inline proto::DemeSpec generational_deme(std::uint32_t size, std::uint32_t tournament,
                                         double p_best, double crossover, double mutation,
                                         std::uint32_t elitism) {
  proto::DemeSpec spec;
  spec.set_size(size);
  proto::GenerationalSpec& engine = *spec.mutable_engine()->mutable_generational();
  engine.set_tournament_size(tournament);
  engine.set_p_best(p_best);
  engine.set_crossover_probability(crossover);
  engine.set_mutation_probability(mutation);
  engine.set_elitism(elitism);
  return spec;
}

/// Variation without crossover or mutation randomness: children are copies of the parents.
inline proto::VariationSpec copying_variation() {
  proto::VariationSpec variation;
  variation.mutable_vector()->set_crossover(proto::VectorVariationSpec::NO_CROSSOVER);
  return variation;
}

}  // namespace evo::algorithms::testing
