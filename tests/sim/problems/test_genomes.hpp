#pragma once
// Small builders shared by the problem tests.

#include <initializer_list>
#include <string>

#include "proto/evo.pb.h"

namespace evo::sim::test {

/// A real-vector genome holding `values`.
inline proto::Genome real_genome(std::initializer_list<double> values) {
  proto::Genome genome;
  for (const double v : values) genome.mutable_real()->add_values(v);
  return genome;
}

/// A real-vector genome of `n` copies of `value`.
inline proto::Genome filled_genome(int n, double value) {
  proto::Genome genome;
  for (int i = 0; i < n; ++i) genome.mutable_real()->add_values(value);
  return genome;
}

/// A ProblemSpec named `name` with no parameters.
inline proto::ProblemSpec spec_named(const std::string& name) {
  proto::ProblemSpec spec;
  spec.set_name(name);
  return spec;
}

}  // namespace evo::sim::test
