#pragma once
// UtilitySet: the utility functions of the UF method (Papers IV and V) decoded from a
// genome for fast evaluation in a control loop. Each polynomial U_j is a sum of terms
// c * x_1^e_1 * ... * x_n^e_n over that polynomial's own variables; at every time step the
// behaviour with the highest utility wins (arbitration is the caller's).
//
// Thread-safety: const after construction; evaluate() allocates nothing.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "proto/evo.pb.h"

namespace evo::algorithms::uf {

/// Terms of a complete polynomial of `variables` variables and degree <= `degree`:
/// C(variables + degree, degree) (Paper IV: 18, 44, 89, 160 coefficients for p = 1..4).
std::uint64_t complete_term_count(std::uint32_t variables, std::uint32_t degree);

/// A set of utility polynomials decoded once per evaluation.
class UtilitySet {
 public:
  // Values: a decoded copy of a genome.
  /// Decodes `genome`; `variables[j]` is the number of variables of polynomial j.
  /// @throws InvalidInput if the genome has the wrong number of polynomials or a term has
  /// the wrong number of exponents (it comes from the network).
  UtilitySet(const proto::UtilityGenome& genome, const std::vector<std::uint32_t>& variables);

  std::size_t size() const;
  std::size_t variables(std::size_t polynomial) const;
  /// U_j at `values` (that polynomial's variables, in order). @pre polynomial < size().
  double evaluate(std::size_t polynomial, const double* values) const;
  /// True if every coefficient is finite (NaN coefficients: the caller scores 0 and warns).
  bool finite() const;
  /// Terms of polynomial j.
  std::size_t terms(std::size_t polynomial) const;
};

}  // namespace evo::algorithms::uf
