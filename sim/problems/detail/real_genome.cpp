#include "sim/problems/detail/real_genome.hpp"

#include <cmath>
#include <sstream>

#include "algorithms/contracts.hpp"
#include "algorithms/problem.hpp"

namespace evo::sim::detail {

const google::protobuf::RepeatedField<double>& real_genes(const proto::Genome& genome,
                                                          std::size_t expected,
                                                          const std::string& problem) {
  if (genome.kind_case() != proto::Genome::kReal) {
    throw InvalidInput("genome: problem " + problem + " needs a real vector genome, got " +
                       (genome.kind_case() == proto::Genome::kInteger ? "an integer vector"
                                                                      : "no genome"));
  }
  const auto& values = genome.real().values();
  if (static_cast<std::size_t>(values.size()) != expected) {
    std::ostringstream msg;
    msg << "genome.real.values: problem " << problem << " needs " << expected
        << " genes, got " << values.size();
    throw InvalidInput(msg.str());
  }
  for (int i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i])) {
      std::ostringstream msg;
      msg << "genome.real.values[" << i << "]: " << values[i] << " is not finite (problem "
          << problem << ")";
      throw InvalidInput(msg.str());
    }
  }
  return values;
}

proto::GenomeSchema real_schema(std::size_t genes, double lower, double upper) {
  proto::GenomeSchema schema;
  schema.set_kind(proto::GenomeSchema::REAL_VECTOR);
  for (std::size_t i = 0; i < genes; ++i) {
    schema.add_lower(lower);
    schema.add_upper(upper);
  }
  return schema;
}

}  // namespace evo::sim::detail
