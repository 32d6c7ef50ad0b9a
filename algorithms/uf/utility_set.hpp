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

/// The largest exponent a decoded term may carry: evaluate() multiplies once per unit of
/// exponent, so a network genome must not ask for billions of multiplications. 256 covers
/// Paper V's toy problem up to D = 214 (degree 213); the robots use degree <= 4.
inline constexpr std::uint32_t kMaxExponent = 256;

/// A set of utility polynomials decoded once per evaluation.
class UtilitySet {
 public:
  // Values: a decoded copy of a genome.
  /// Decodes `genome`; `variables[j]` is the number of variables of polynomial j.
  /// @throws InvalidInput if the genome has the wrong number of polynomials or a term has
  /// the wrong number of exponents or an exponent above kMaxExponent (it comes from the
  /// network). Non-finite coefficients are kept (see finite()).
  UtilitySet(const proto::UtilityGenome& genome, const std::vector<std::uint32_t>& variables);

  std::size_t size() const;
  std::size_t variables(std::size_t polynomial) const;
  /// U_j at `values` (that polynomial's variables, in order). @pre polynomial < size().
  double evaluate(std::size_t polynomial, const double* values) const;
  /// True if every coefficient is finite (NaN coefficients: the caller scores 0 and warns).
  bool finite() const;
  /// Terms of polynomial j.
  std::size_t terms(std::size_t polynomial) const;

 private:
  // Flat, structure-of-arrays layout: the terms of polynomial j are
  // [term_begin_[j], term_begin_[j + 1]); term t's exponents start at exponent_begin_[t] and
  // there are variables_[j] of them.
  std::vector<std::uint32_t> variables_;       // (polynomials)
  std::vector<std::size_t> term_begin_;        // (polynomials + 1)
  std::vector<double> coefficients_;           // (total terms)
  std::vector<std::size_t> exponent_begin_;    // (total terms)
  std::vector<std::uint32_t> exponents_;       // (sum over terms of their variables)
  bool finite_{true};
};

}  // namespace evo::algorithms::uf
