#include "algorithms/representations/utility.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "algorithms/contracts.hpp"
#include "algorithms/detail/checks.hpp"
#include "algorithms/uf/utility_set.hpp"

namespace evo::algorithms {
namespace {

constexpr const char* kVariationPath = "demes.variation.utility.";
// Redraws of a two-point crossover that would leave a polynomial without terms, before the
// pair is copied unchanged (the chance of an empty child is at most 1/2 per draw).
constexpr int kCrossoverAttempts = 64;

std::string format_number(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

std::string term_path(std::size_t polynomial, int term) {
  return "genome.utility.polynomials[" + std::to_string(polynomial) + "].terms[" +
         std::to_string(term) + "]";
}

// Two sorted cut points in [0, n].
std::pair<int, int> segment(int n, Rng& rng) {
  auto a = static_cast<int>(rng.uniform_int(0, n));
  auto b = static_cast<int>(rng.uniform_int(0, n));
  if (a > b) std::swap(a, b);
  return {a, b};
}

// `head` [0, cut_a) + `middle` [m_begin, m_end) + `head` [cut_b, end).
void splice(const proto::Polynomial& head, int cut_a, int cut_b, const proto::Polynomial& middle,
            int m_begin, int m_end, proto::Polynomial& out) {
  auto& terms = *out.mutable_terms();
  terms.Clear();
  terms.Reserve(cut_a + (m_end - m_begin) + (head.terms_size() - cut_b));
  for (int t = 0; t < cut_a; ++t) *terms.Add() = head.terms(t);
  for (int t = m_begin; t < m_end; ++t) *terms.Add() = middle.terms(t);
  for (int t = cut_b; t < head.terms_size(); ++t) *terms.Add() = head.terms(t);
}

}  // namespace

UtilityRepresentation::UtilityRepresentation(const proto::GenomeSchema& schema,
                                             const proto::UtilityVariationSpec& variation)
    : method_(variation.method()) {
  if (schema.kind() != proto::GenomeSchema::UTILITY) {
    throw InvalidInput("schema.kind: " + proto::GenomeSchema::Kind_Name(schema.kind()) +
                       " is not UTILITY (a utility variation needs UTILITY genomes)");
  }
  const proto::UtilitySchema& utility = schema.utility();
  if (utility.variables_size() == 0) {
    throw InvalidInput("schema.utility.variables: a utility genome needs polynomials");
  }
  if (utility.degree() > uf::kMaxExponent) {
    throw InvalidInput("schema.utility.degree: " + std::to_string(utility.degree()) +
                       " is above " + std::to_string(uf::kMaxExponent));
  }
  degree_ = utility.degree();
  range_ = detail::set_or(utility.has_coefficient_range(), utility.coefficient_range(), kDefaultCoefficientRange,
                          {0.0, kMaxCoefficientRange, true}, "schema.utility.coefficient_range", "1");
  for (int j = 0; j < utility.variables_size(); ++j) {
    const std::uint32_t n = utility.variables(j);
    if (n > kMaxUtilityVariables) {
      throw InvalidInput("schema.utility.variables: polynomial " + std::to_string(j) + " has " +
                         std::to_string(n) + " variables, above " +
                         std::to_string(kMaxUtilityVariables));
    }
    const std::uint64_t count = uf::complete_term_count(n, degree_);
    if (count > kMaxCompleteTerms || complete_terms_ + count > kMaxCompleteTerms) {
      throw InvalidInput("schema.utility: the complete genome has more than " +
                         std::to_string(kMaxCompleteTerms) + " terms (polynomial " +
                         std::to_string(j) + ": " + std::to_string(n) + " variables, degree " +
                         std::to_string(degree_) + ")");
    }
    complete_terms_ += count;
    variables_.push_back(n);
  }
  if (!proto::UtilityVariationSpec::Method_IsValid(method_)) {
    throw InvalidInput(std::string(kVariationPath) + "method: unknown value " +
                       std::to_string(method_));
  }
  const bool suf = method_ == proto::UtilityVariationSpec::SUF;
  scale_ = detail::set_or(variation.has_mutation_scale(), variation.mutation_scale(),
                          suf ? kSufMutationScale : kModifiedMutationScale, {0.0, kMaxMutationScale},
                          std::string(kVariationPath) + "mutation_scale",
                          suf ? "SUF's 3" : "the M-methods' 1");
  sigma_ = detail::set_or(variation.has_coefficient_sigma(), variation.coefficient_sigma(),
                          kDefaultCoefficientSigma, {0.0, kMaxCoefficientSigma, true},
                          std::string(kVariationPath) + "coefficient_sigma", "0.3");
  if (!proto::UtilityVariationSpec::Cuts_IsValid(variation.crossover_cuts())) {
    throw InvalidInput(std::string(kVariationPath) + "crossover_cuts: unknown value " +
                       std::to_string(variation.crossover_cuts()));
  }
  cuts_ = variation.crossover_cuts();
  if (!proto::UtilityVariationSpec::Redraw_IsValid(variation.redraw())) {
    throw InvalidInput(std::string(kVariationPath) + "redraw: unknown value " +
                       std::to_string(variation.redraw()));
  }
  redraw_mode_ = variation.redraw();
  complete_.reserve(variables_.size());
  position_.resize(variables_.size());
  for (std::size_t j = 0; j < variables_.size(); ++j) {
    complete_.push_back(uf::complete_exponents(variables_[j], degree_));
    for (std::size_t k = 0; k < complete_[j].size(); ++k) position_[j].emplace(complete_[j][k], k);
  }
}

bool UtilityRepresentation::starts_complete() const {
  return method_ == proto::UtilityVariationSpec::SUF || method_ == proto::UtilityVariationSpec::M1 ||
         method_ == proto::UtilityVariationSpec::M3 || method_ == proto::UtilityVariationSpec::M5;
}

bool UtilityRepresentation::fuses() const {
  return method_ == proto::UtilityVariationSpec::M3 || method_ == proto::UtilityVariationSpec::M4;
}

bool UtilityRepresentation::redraws() const {
  return method_ == proto::UtilityVariationSpec::M5 || method_ == proto::UtilityVariationSpec::M6;
}

std::int64_t UtilityRepresentation::complete_index(std::size_t polynomial,
                                                   const proto::PolynomialTerm& term) const {
  const uf::Exponents key(term.exponents().begin(), term.exponents().end());
  const auto found = position_[polynomial].find(key);
  return found == position_[polynomial].end() ? -1 : static_cast<std::int64_t>(found->second);
}

std::uint64_t UtilityRepresentation::term_count(const proto::Genome& genome) const {
  std::uint64_t count = 0;
  for (const proto::Polynomial& polynomial : genome.utility().polynomials()) {
    count += static_cast<std::uint64_t>(polynomial.terms_size());
  }
  return count;
}

double UtilityRepresentation::coefficient_rate(const proto::Genome& genome) const {
  const std::uint64_t n = method_ == proto::UtilityVariationSpec::SUF ? complete_terms_
                                                                       : term_count(genome);
  return n == 0 ? 0.0 : std::min(1.0, scale_ / static_cast<double>(n));
}

double UtilityRepresentation::redraw_rate(const proto::Genome& genome) const {
  if (!redraws()) return 0.0;
  const std::uint64_t n = term_count(genome);
  return n == 0 ? 0.0 : 1.0 / (kRedrawRateDivisor * static_cast<double>(n));
}

proto::Genome UtilityRepresentation::random_genome(Rng& rng) const {
  proto::Genome genome;
  proto::UtilityGenome& utility = *genome.mutable_utility();
  for (std::size_t j = 0; j < variables_.size(); ++j) {
    const std::vector<uf::Exponents>& complete = complete_[j];
    auto& terms = *utility.add_polynomials()->mutable_terms();
    if (starts_complete()) {
      std::vector<std::size_t> order(complete.size());
      for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
      if (method_ != proto::UtilityVariationSpec::SUF) {
        // Fisher-Yates: M1's "N_t random terms" that happen to form the complete set.
        for (std::size_t k = order.size(); k > 1; --k) {
          std::swap(order[k - 1], order[static_cast<std::size_t>(rng.below(k))]);
        }
      }
      terms.Reserve(static_cast<int>(order.size()));
      for (const std::size_t k : order) *terms.Add() = uf::make_term(complete[k], range_, rng);
    } else {
      const auto count = static_cast<int>(
          rng.uniform_int(1, static_cast<std::int64_t>(complete.size())));
      terms.Reserve(count);
      for (int t = 0; t < count; ++t) *terms.Add() = uf::random_term(complete, range_, rng);
    }
  }
  return genome;
}

std::pair<proto::Genome, proto::Genome> UtilityRepresentation::crossover(
    const proto::Genome& first, const proto::Genome& second, Rng& rng) const {
  EVO_DEMAND(first.has_utility() && second.has_utility());
  const int polynomials = first.utility().polynomials_size();
  EVO_DEMAND(polynomials == second.utility().polynomials_size());
  std::pair<proto::Genome, proto::Genome> children{first, second};
  if (method_ == proto::UtilityVariationSpec::SUF) {
    if (polynomials < 2) return children;
    const auto cut = static_cast<int>(rng.uniform_int(1, polynomials - 1));
    auto& a = *children.first.mutable_utility()->mutable_polynomials();
    auto& b = *children.second.mutable_utility()->mutable_polynomials();
    for (int j = cut; j < polynomials; ++j) a[j].Swap(&b[j]);
    return children;
  }
  for (int j = 0; j < polynomials; ++j) {
    const proto::Polynomial& pa = first.utility().polynomials(j);
    const proto::Polynomial& pb = second.utility().polynomials(j);
    const int na = pa.terms_size();
    const int nb = pb.terms_size();
    if (cuts_ == proto::UtilityVariationSpec::ALIGNED) {
      // Both parents have terms (validate), so neither child can be empty.
      const auto [c1, c2] = segment(std::min(na, nb), rng);
      splice(pa, c1, c2, pb, c1, c2, *children.first.mutable_utility()->mutable_polynomials(j));
      splice(pb, c1, c2, pa, c1, c2, *children.second.mutable_utility()->mutable_polynomials(j));
      continue;
    }
    for (int attempt = 0; attempt < kCrossoverAttempts; ++attempt) {
      const auto [a1, a2] = segment(na, rng);
      const auto [b1, b2] = segment(nb, rng);
      const int length_a = na - (a2 - a1) + (b2 - b1);
      const int length_b = nb - (b2 - b1) + (a2 - a1);
      if (length_a == 0 || length_b == 0) continue;
      splice(pa, a1, a2, pb, b1, b2, *children.first.mutable_utility()->mutable_polynomials(j));
      splice(pb, b1, b2, pa, a1, a2, *children.second.mutable_utility()->mutable_polynomials(j));
      break;
    }
  }
  if (fuses()) {
    for (proto::Genome* child : {&children.first, &children.second}) {
      for (proto::Polynomial& polynomial : *child->mutable_utility()->mutable_polynomials()) {
        uf::fuse_duplicates(polynomial);
      }
    }
  }
  return children;
}

void UtilityRepresentation::mutate(proto::Genome& genome, Rng& rng) const {
  EVO_DEMAND(genome.has_utility());
  // Both rates use the term count before this mutation (a redraw keeps the count anyway).
  const double coefficient_probability = coefficient_rate(genome);
  const double redraw_probability = redraw_rate(genome);
  const bool per_term =
      redraw_probability > 0.0 && redraw_mode_ == proto::UtilityVariationSpec::PER_TERM;
  const double step = sigma_ * range_;
  auto& polynomials = *genome.mutable_utility()->mutable_polynomials();
  for (int j = 0; j < polynomials.size(); ++j) {
    const auto polynomial = static_cast<std::size_t>(j);
    for (proto::PolynomialTerm& term : *polynomials[j].mutable_terms()) {
      if (rng.bernoulli(coefficient_probability)) {
        term.set_coefficient(term.coefficient() + rng.normal(0.0, step));
      }
      if (per_term && rng.bernoulli(redraw_probability)) redraw_term(polynomial, term, rng);
    }
  }
  if (redraw_mode_ == proto::UtilityVariationSpec::ONE_TERM_RARELY && redraw_probability > 0.0 &&
      rng.bernoulli(redraw_probability)) {
    // One term of the whole genome, uniform over all its terms.
    std::uint64_t pick = rng.below(term_count(genome));
    for (int j = 0; j < polynomials.size(); ++j) {
      const auto size = static_cast<std::uint64_t>(polynomials[j].terms_size());
      if (pick < size) {
        redraw_term(static_cast<std::size_t>(j),
                    *polynomials[j].mutable_terms(static_cast<int>(pick)), rng);
        break;
      }
      pick -= size;
    }
  }
}

void UtilityRepresentation::redraw_term(std::size_t polynomial, proto::PolynomialTerm& term,
                                        Rng& rng) const {
  const std::vector<uf::Exponents>& complete = complete_[polynomial];
  const std::int64_t current = complete_index(polynomial, term);
  std::size_t pick = 0;
  if (current >= 0 && complete.size() > 1) {
    // Uniform among the other exponent vectors: the redraw always changes the term.
    pick = static_cast<std::size_t>(rng.below(complete.size() - 1));
    if (pick >= static_cast<std::size_t>(current)) ++pick;
  } else {
    pick = static_cast<std::size_t>(rng.below(complete.size()));
  }
  term = uf::make_term(complete[pick], range_, rng);
}

void UtilityRepresentation::validate(const proto::Genome& genome) const {
  if (!genome.has_utility()) throw InvalidInput("genome: expected a utility genome");
  const proto::UtilityGenome& utility = genome.utility();
  if (static_cast<std::size_t>(utility.polynomials_size()) != variables_.size()) {
    throw InvalidInput("genome.utility.polynomials: has " +
                       std::to_string(utility.polynomials_size()) + " polynomials, the schema " +
                       std::to_string(variables_.size()));
  }
  // SUF polynomials are complete, M3's stay unique (complete start, fusing, no redraws).
  const bool complete = method_ == proto::UtilityVariationSpec::SUF;
  const bool unique = complete || method_ == proto::UtilityVariationSpec::M3;
  for (std::size_t j = 0; j < variables_.size(); ++j) {
    const proto::Polynomial& polynomial = utility.polynomials(static_cast<int>(j));
    const std::string polynomial_path = "genome.utility.polynomials[" + std::to_string(j) + "]";
    if (polynomial.terms_size() == 0) throw InvalidInput(polynomial_path + ": has no terms");
    if (complete && static_cast<std::size_t>(polynomial.terms_size()) != complete_[j].size()) {
      throw InvalidInput(polynomial_path + ": has " + std::to_string(polynomial.terms_size()) +
                         " terms, a complete polynomial (SUF) " +
                         std::to_string(complete_[j].size()));
    }
    std::vector<int> seen(unique ? complete_[j].size() : 0, -1);
    for (int t = 0; t < polynomial.terms_size(); ++t) {
      const proto::PolynomialTerm& term = polynomial.terms(t);
      if (static_cast<std::size_t>(term.exponents_size()) != variables_[j]) {
        throw InvalidInput(term_path(j, t) + ".exponents: has " +
                           std::to_string(term.exponents_size()) + " exponents, the polynomial " +
                           std::to_string(variables_[j]) + " variables");
      }
      const std::uint64_t degree = uf::total_degree(term);
      if (degree > degree_) {
        throw InvalidInput(term_path(j, t) + ".exponents: total degree " +
                           std::to_string(degree) + " is above the schema's " +
                           std::to_string(degree_));
      }
      if (!std::isfinite(term.coefficient())) {
        throw InvalidInput(term_path(j, t) + ".coefficient: " +
                           format_number(term.coefficient()) + " is not finite");
      }
      if (unique) {
        const std::int64_t position = complete_index(j, term);
        EVO_DEMAND(position >= 0);  // every exponent vector within the degree is listed
        int& previous = seen[static_cast<std::size_t>(position)];
        if (previous >= 0) {
          throw InvalidInput(term_path(j, t) + ".exponents: repeat those of term " +
                             std::to_string(previous) + " (" +
                             proto::UtilityVariationSpec::Method_Name(method_) +
                             " polynomials have unique terms)");
        }
        previous = t;
      }
    }
  }
}

double UtilityRepresentation::diversity(const std::vector<const proto::Genome*>& genomes) const {
  if (genomes.size() < 2) return 0.0;
  std::vector<std::size_t> offset(variables_.size(), 0);
  for (std::size_t j = 1; j < variables_.size(); ++j) {
    offset[j] = offset[j - 1] + complete_[j - 1].size();
  }
  const auto positions = static_cast<std::size_t>(complete_terms_);
  std::vector<double> sum(positions, 0.0);
  std::vector<double> sum_squares(positions, 0.0);
  std::vector<double> effective(positions, 0.0);
  for (const proto::Genome* genome : genomes) {
    EVO_DEMAND(genome->has_utility());
    std::fill(effective.begin(), effective.end(), 0.0);
    const auto& polynomials = genome->utility().polynomials();
    EVO_DEMAND(static_cast<std::size_t>(polynomials.size()) == variables_.size());
    for (std::size_t j = 0; j < variables_.size(); ++j) {
      for (const proto::PolynomialTerm& term : polynomials[static_cast<int>(j)].terms()) {
        const std::int64_t position = complete_index(j, term);
        if (position >= 0) effective[offset[j] + static_cast<std::size_t>(position)] +=
            term.coefficient();
      }
    }
    for (std::size_t k = 0; k < positions; ++k) {
      sum[k] += effective[k];
      sum_squares[k] += effective[k] * effective[k];
    }
  }
  const auto count = static_cast<double>(genomes.size());
  double total = 0.0;
  for (std::size_t k = 0; k < positions; ++k) {
    const double mean = sum[k] / count;
    const double variance = std::max(0.0, sum_squares[k] / count - mean * mean);
    total += std::sqrt(variance) / (2.0 * range_);
  }
  return std::min(1.0, total / static_cast<double>(positions));
}

}  // namespace evo::algorithms
