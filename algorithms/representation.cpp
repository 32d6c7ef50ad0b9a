#include "algorithms/representation.hpp"

#include "algorithms/contracts.hpp"
#include "algorithms/representations/vector.hpp"

namespace evo::algorithms {

std::shared_ptr<const Representation> make_representation(const proto::GenomeSchema& schema,
                                                          const proto::VariationSpec& variation) {
  switch (variation.kind_case()) {
    case proto::VariationSpec::kVector:
    case proto::VariationSpec::KIND_NOT_SET:
      return std::make_shared<const VectorRepresentation>(schema, variation.vector());
  }
  throw InvalidInput("demes.variation: unknown variation kind " +
                     std::to_string(static_cast<int>(variation.kind_case())));
}

}  // namespace evo::algorithms
