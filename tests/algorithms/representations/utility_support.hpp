#pragma once
// UtilityRepresentation's test helpers: schemas, variation specs and polynomial measures.

#include "algorithms/representations/utility.hpp"

#include <optional>
#include <set>
#include <vector>

#include "algorithms/uf/utility_set.hpp"

namespace evo::algorithms {
namespace {

using Method = proto::UtilityVariationSpec::Method;

inline proto::GenomeSchema utility_schema(const std::vector<std::uint32_t>& variables,
                                          std::uint32_t degree, std::optional<double> range = std::nullopt) {
  proto::GenomeSchema schema;
  schema.set_kind(proto::GenomeSchema::UTILITY);
  for (const std::uint32_t n : variables) schema.mutable_utility()->add_variables(n);
  schema.mutable_utility()->set_degree(degree);
  if (range) schema.mutable_utility()->set_coefficient_range(*range);
  return schema;
}

inline proto::UtilityVariationSpec method(Method m) {
  proto::UtilityVariationSpec spec;
  spec.set_method(m);
  return spec;
}

// Paper V's three utilities U1(s1..s5, p1), U2(s1..s5, p1, x1), U3(p1, x2), degree 3.
inline const std::vector<std::uint32_t> kPaper5Variables = {6, 7, 2};

inline uf::Exponents exponents_of(const proto::PolynomialTerm& term) {
  return {term.exponents().begin(), term.exponents().end()};
}

inline std::multiset<uf::Exponents> exponent_multiset(const proto::Polynomial& polynomial) {
  std::multiset<uf::Exponents> out;
  for (const auto& term : polynomial.terms()) out.insert(exponents_of(term));
  return out;
}

inline bool has_duplicates(const proto::Polynomial& polynomial) {
  const auto all = exponent_multiset(polynomial);
  return std::set<uf::Exponents>(all.begin(), all.end()).size() != all.size();
}

inline std::size_t total_terms(const proto::Genome& genome) {
  std::size_t n = 0;
  for (const auto& polynomial : genome.utility().polynomials()) {
    n += static_cast<std::size_t>(polynomial.terms_size());
  }
  return n;
}

inline const std::vector<Method> kAllMethods = {
    proto::UtilityVariationSpec::SUF, proto::UtilityVariationSpec::M1,
    proto::UtilityVariationSpec::M2,  proto::UtilityVariationSpec::M3,
    proto::UtilityVariationSpec::M4,  proto::UtilityVariationSpec::M5,
    proto::UtilityVariationSpec::M6};

}  // namespace
}  // namespace evo::algorithms
