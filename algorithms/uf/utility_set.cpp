#include "algorithms/uf/utility_set.hpp"

#include <cmath>
#include <limits>
#include <string>

#include "algorithms/contracts.hpp"

namespace evo::algorithms::uf {

std::uint64_t complete_term_count(std::uint32_t variables, std::uint32_t degree) {
  // C(n + d, d) = prod_{i=1..d} (n + i) / i; every partial product is itself a binomial
  // coefficient, so each division is exact. Saturates at the largest uint64 on overflow.
  __extension__ using Wide = unsigned __int128;
  Wide result = 1;
  for (std::uint32_t i = 1; i <= degree; ++i) {
    result = result * (static_cast<Wide>(variables) + i) / i;
    if (result > std::numeric_limits<std::uint64_t>::max()) {
      return std::numeric_limits<std::uint64_t>::max();
    }
  }
  return static_cast<std::uint64_t>(result);
}

UtilitySet::UtilitySet(const proto::UtilityGenome& genome,
                       const std::vector<std::uint32_t>& variables)
    : variables_(variables) {
  if (static_cast<std::size_t>(genome.polynomials_size()) != variables.size()) {
    throw InvalidInput("genome.utility: has " + std::to_string(genome.polynomials_size()) +
                       " polynomials, expected " + std::to_string(variables.size()));
  }
  std::size_t total_terms = 0;
  std::size_t total_exponents = 0;
  for (std::size_t j = 0; j < variables.size(); ++j) {
    const auto count = static_cast<std::size_t>(genome.polynomials(static_cast<int>(j)).terms_size());
    total_terms += count;
    total_exponents += count * variables[j];
  }
  term_begin_.reserve(variables.size() + 1);
  coefficients_.reserve(total_terms);
  exponent_begin_.reserve(total_terms);
  exponents_.reserve(total_exponents);
  term_begin_.push_back(0);
  for (std::size_t j = 0; j < variables.size(); ++j) {
    const proto::Polynomial& polynomial = genome.polynomials(static_cast<int>(j));
    for (int t = 0; t < polynomial.terms_size(); ++t) {
      const proto::PolynomialTerm& term = polynomial.terms(t);
      if (static_cast<std::size_t>(term.exponents_size()) != variables[j]) {
        throw InvalidInput("genome.utility: polynomial " + std::to_string(j) + " term " +
                           std::to_string(t) + " has " + std::to_string(term.exponents_size()) +
                           " exponents, expected " + std::to_string(variables[j]));
      }
      exponent_begin_.push_back(exponents_.size());
      for (int k = 0; k < term.exponents_size(); ++k) {
        if (term.exponents(k) > kMaxExponent) {
          throw InvalidInput("genome.utility: polynomial " + std::to_string(j) + " term " +
                             std::to_string(t) + " exponent " + std::to_string(k) + " is " +
                             std::to_string(term.exponents(k)) + ", above " +
                             std::to_string(kMaxExponent));
        }
        exponents_.push_back(term.exponents(k));
      }
      coefficients_.push_back(term.coefficient());
      if (!std::isfinite(term.coefficient())) finite_ = false;
    }
    term_begin_.push_back(coefficients_.size());
  }
}

std::size_t UtilitySet::size() const { return variables_.size(); }

std::size_t UtilitySet::variables(std::size_t polynomial) const {
  EVO_DEMAND(polynomial < variables_.size());
  return variables_[polynomial];
}

std::size_t UtilitySet::terms(std::size_t polynomial) const {
  EVO_DEMAND(polynomial < variables_.size());
  return term_begin_[polynomial + 1] - term_begin_[polynomial];
}

bool UtilitySet::finite() const { return finite_; }

double UtilitySet::evaluate(std::size_t polynomial, const double* values) const {
  EVO_DEMAND(polynomial < variables_.size());
  const std::size_t n = variables_[polynomial];
  double sum = 0.0;
  for (std::size_t t = term_begin_[polynomial]; t < term_begin_[polynomial + 1]; ++t) {
    // Exponents are small (the papers use degree <= 4), so repeated multiplication beats
    // std::pow and is exact for integer-valued inputs.
    double product = coefficients_[t];
    const std::uint32_t* exponent = exponents_.data() + exponent_begin_[t];
    for (std::size_t k = 0; k < n; ++k) {
      for (std::uint32_t e = 0; e < exponent[k]; ++e) product *= values[k];
    }
    sum += product;
  }
  return sum;
}

}  // namespace evo::algorithms::uf
