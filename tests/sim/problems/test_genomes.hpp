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

/// A ProblemSpec named `name` with no parameters. `external` cannot do without a program:
/// it gets a seed-independent negated sphere in Python over 3 genes in [-2, 2].
inline proto::ProblemSpec spec_named(const std::string& name) {
  proto::ProblemSpec spec;
  spec.set_name(name);
  if (name == "external") {
    proto::ExternalSpec& external = *spec.mutable_external();
    for (const char* arg : {"/usr/bin/python3", "-c",
                            "from evo_evaluator import serve\n"
                            "serve(lambda g, s: -sum(x * x for x in g))\n"}) {
      external.add_command(arg);
    }
    external.mutable_genome()->set_dimension(3);
    external.mutable_genome()->add_lower(-2);
    external.mutable_genome()->add_upper(2);
    external.set_seed_independent(true);
  }
  return spec;
}

}  // namespace evo::sim::test
