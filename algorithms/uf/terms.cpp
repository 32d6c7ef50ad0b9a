#include "algorithms/uf/terms.hpp"

#include <map>
#include <utility>

#include "algorithms/contracts.hpp"

namespace evo::algorithms::uf {
namespace {

// Appends every exponent vector whose entries from `position` on sum to exactly `remaining`,
// the entry at `position` descending from `remaining` to 0.
void append_of_degree(std::size_t position, std::uint32_t remaining, Exponents& current,
                      std::vector<Exponents>& out) {
  if (position + 1 == current.size()) {
    current[position] = remaining;
    out.push_back(current);
    return;
  }
  for (std::uint32_t e = remaining + 1; e-- > 0;) {
    current[position] = e;
    append_of_degree(position + 1, remaining - e, current, out);
  }
}

}  // namespace

std::vector<Exponents> complete_exponents(std::uint32_t variables, std::uint32_t degree) {
  std::vector<Exponents> out;
  if (variables == 0) {
    out.emplace_back();  // the constant term is the only one
    return out;
  }
  Exponents current(variables, 0);
  for (std::uint32_t d = 0; d <= degree; ++d) append_of_degree(0, d, current, out);
  return out;
}

std::uint64_t total_degree(const proto::PolynomialTerm& term) {
  std::uint64_t sum = 0;
  for (const std::uint32_t e : term.exponents()) sum += e;
  return sum;
}

proto::PolynomialTerm make_term(const Exponents& exponents, double range, Rng& rng) {
  proto::PolynomialTerm term;
  term.set_coefficient(rng.uniform(-range, range));
  term.mutable_exponents()->Add(exponents.begin(), exponents.end());
  return term;
}

proto::PolynomialTerm random_term(const std::vector<Exponents>& complete, double range,
                                  Rng& rng) {
  EVO_DEMAND(!complete.empty());
  // The exponents are drawn first, then the coefficient: a fixed order keeps the stream
  // reproducible across refactors.
  const Exponents& exponents = complete[static_cast<std::size_t>(rng.below(complete.size()))];
  return make_term(exponents, range, rng);
}

std::size_t fuse_duplicates(proto::Polynomial& polynomial) {
  auto& terms = *polynomial.mutable_terms();
  std::map<Exponents, int> first_of;  // exponent vector -> index of its surviving term
  int kept = 0;
  for (int t = 0; t < terms.size(); ++t) {
    Exponents key(terms[t].exponents().begin(), terms[t].exponents().end());
    const auto [where, inserted] = first_of.emplace(std::move(key), kept);
    if (inserted) {
      if (kept != t) terms[kept] = terms[t];
      ++kept;
    } else {
      proto::PolynomialTerm& survivor = terms[where->second];
      survivor.set_coefficient(survivor.coefficient() + terms[t].coefficient());
    }
  }
  const auto removed = static_cast<std::size_t>(terms.size() - kept);
  while (terms.size() > kept) terms.RemoveLast();
  return removed;
}

}  // namespace evo::algorithms::uf
