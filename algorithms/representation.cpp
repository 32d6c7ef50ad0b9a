#include "algorithms/representation.hpp"

#include <string>

#include "algorithms/contracts.hpp"
#include "algorithms/representations/gait.hpp"
#include "algorithms/representations/lgp.hpp"
#include "algorithms/representations/utility.hpp"
#include "algorithms/representations/vector.hpp"

namespace evo::algorithms {

std::shared_ptr<const Representation> make_representation(const proto::GenomeSchema& schema,
                                                          const proto::VariationSpec& variation) {
  const bool utility_schema = schema.kind() == proto::GenomeSchema::UTILITY;
  const bool lgp_schema = schema.kind() == proto::GenomeSchema::LGP;
  const bool gait_schema = schema.kind() == proto::GenomeSchema::GAIT;
  if (gait_schema) {
    // GAIT genomes take only a gait variation (unset: Paper VII's operators).
    if (variation.kind_case() != proto::VariationSpec::kGait &&
        variation.kind_case() != proto::VariationSpec::KIND_NOT_SET) {
      throw InvalidInput("demes.variation: only a gait variation (demes.variation.gait) can vary "
                         "the problem's GAIT genomes");
    }
    return std::make_shared<const GaitRepresentation>(schema, variation.gait());
  }
  switch (variation.kind_case()) {
    case proto::VariationSpec::kVector:
      if (utility_schema || lgp_schema) {
        throw InvalidInput("demes.variation: a vector variation cannot vary the problem's " +
                           proto::GenomeSchema::Kind_Name(schema.kind()) + " genomes (use " +
                           (lgp_schema ? "demes.variation.lgp" : "demes.variation.utility") +
                           ")");
      }
      return std::make_shared<const VectorRepresentation>(schema, variation.vector());
    case proto::VariationSpec::kUtility:
      if (!utility_schema) {
        throw InvalidInput("demes.variation: a utility variation cannot vary the problem's " +
                           proto::GenomeSchema::Kind_Name(schema.kind()) + " genomes (use " +
                           (lgp_schema ? "demes.variation.lgp" : "demes.variation.vector") +
                           ")");
      }
      return std::make_shared<const UtilityRepresentation>(schema, variation.utility());
    case proto::VariationSpec::kLgp:
      if (!lgp_schema) {
        throw InvalidInput("demes.variation: an lgp variation cannot vary the problem's " +
                           proto::GenomeSchema::Kind_Name(schema.kind()) + " genomes (use " +
                           (utility_schema ? "demes.variation.utility" : "demes.variation.vector") +
                           ")");
      }
      return std::make_shared<const LgpRepresentation>(schema, variation.lgp());
    case proto::VariationSpec::kGait:
      throw InvalidInput("demes.variation: a gait variation cannot vary the problem's " +
                         proto::GenomeSchema::Kind_Name(schema.kind()) + " genomes");
    case proto::VariationSpec::KIND_NOT_SET:
      // Unset: the default of the schema's kind (SUF; Paper I's DIFFERENCE and CREEP; LGP:
      // the proto defaults, all crossovers non-homologous, one instruction per mutation).
      if (utility_schema) {
        return std::make_shared<const UtilityRepresentation>(schema, variation.utility());
      }
      if (lgp_schema) return std::make_shared<const LgpRepresentation>(schema, variation.lgp());
      return std::make_shared<const VectorRepresentation>(schema, variation.vector());
  }
  throw InvalidInput("demes.variation: unknown variation kind " +
                     std::to_string(static_cast<int>(variation.kind_case())));
}

}  // namespace evo::algorithms
