#pragma once
// Polynomial terms of the UF method (Papers IV and V): the complete set of exponent
// vectors, random terms, and the fusing of duplicate terms (Paper V's M3/M4 simplification).
//
// Order of the complete set: graded by total degree (0, 1, ..., d); within one degree, the
// exponent vectors descend lexicographically, which is the order of Paper IV's eq. (1):
// a00, a10, a01, a20, a11, a02 for U(s1, x1) of degree 2.
// Thread-safety: free functions; randomness only from the Rng passed in.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "algorithms/rng.hpp"
#include "proto/evo.pb.h"

namespace evo::algorithms::uf {

/// One exponent per variable.
using Exponents = std::vector<std::uint32_t>;

/// Every exponent vector of `variables` variables with total degree <= `degree`, in the
/// graded order above; complete_term_count(variables, degree) of them.
/// @pre complete_term_count(variables, degree) fits in memory (callers bound it).
std::vector<Exponents> complete_exponents(std::uint32_t variables, std::uint32_t degree);

/// The total degree of `term` (the sum of its exponents).
std::uint64_t total_degree(const proto::PolynomialTerm& term);

/// A term with the exponents of `exponents` and a coefficient uniform in [-range, range).
proto::PolynomialTerm make_term(const Exponents& exponents, double range, Rng& rng);

/// A term drawn uniformly from `complete` (a complete_exponents() set) with a coefficient
/// uniform in [-range, range). @pre `complete` is not empty.
proto::PolynomialTerm random_term(const std::vector<Exponents>& complete, double range,
                                  Rng& rng);

/// Merges terms with identical exponent vectors into the first of them, whose coefficient
/// becomes the sum (c = c1 + c2 + ...); the survivors keep their order. Returns the number of
/// terms removed.
std::size_t fuse_duplicates(proto::Polynomial& polynomial);

}  // namespace evo::algorithms::uf
