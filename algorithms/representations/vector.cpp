#include "algorithms/representations/vector.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "algorithms/contracts.hpp"

namespace evo::algorithms {
namespace {

constexpr const char* kVariationPath = "demes.variation.vector.";

std::string format_number(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

// A fraction the job may set (`has`), else `fallback`.
double fraction_or(bool has, double value, double fallback, const char* field) {
  if (!has) return fallback;
  if (!std::isfinite(value) || value < 0.0 || value > 1.0) {
    throw InvalidInput(std::string(kVariationPath) + field + ": " + format_number(value) +
                       " is outside [0, 1]");
  }
  return value;
}

}  // namespace

VectorRepresentation::VectorRepresentation(const proto::GenomeSchema& schema,
                                           const proto::VectorVariationSpec& variation)
    : integer_(schema.kind() == proto::GenomeSchema::INT_VECTOR),
      crossover_(variation.crossover()),
      mutation_(variation.mutation()) {
  if (schema.kind() != proto::GenomeSchema::REAL_VECTOR &&
      schema.kind() != proto::GenomeSchema::INT_VECTOR) {
    throw InvalidInput("schema.kind: " + std::to_string(schema.kind()) +
                       " is not a vector kind (vector variation needs REAL_VECTOR or INT_VECTOR)");
  }
  if (schema.lower_size() == 0) throw InvalidInput("schema.lower: a vector genome needs genes");
  if (schema.lower_size() != schema.upper_size()) {
    throw InvalidInput("schema.upper: has " + std::to_string(schema.upper_size()) +
                       " bounds but schema.lower has " + std::to_string(schema.lower_size()));
  }
  const auto n = static_cast<std::size_t>(schema.lower_size());
  lower_.resize(n);
  upper_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    double lo = schema.lower(static_cast<int>(i));
    double hi = schema.upper(static_cast<int>(i));
    if (!std::isfinite(lo) || !std::isfinite(hi) || lo > hi) {
      throw InvalidInput("schema.lower: gene " + std::to_string(i) + " has bounds [" +
                         format_number(lo) + ", " + format_number(hi) + "]");
    }
    if (integer_) {
      lo = std::ceil(lo);
      hi = std::floor(hi);
      if (lo > hi) {
        throw InvalidInput("schema.lower: integer gene " + std::to_string(i) +
                           " has no integer in its bounds");
      }
    }
    lower_[i] = lo;
    upper_[i] = hi;
  }
  if (!proto::VectorVariationSpec::Crossover_IsValid(crossover_)) {
    throw InvalidInput(std::string(kVariationPath) + "crossover: unknown value " +
                       std::to_string(crossover_));
  }
  if (!proto::VectorVariationSpec::Mutation_IsValid(mutation_)) {
    throw InvalidInput(std::string(kVariationPath) + "mutation: unknown value " +
                       std::to_string(mutation_));
  }
  gene_fraction_ = fraction_or(variation.has_gene_fraction(), variation.gene_fraction(),
                               kPaper1GeneFraction, "gene_fraction");
  creep_range_ = fraction_or(variation.has_creep_range(), variation.creep_range(), kPaper1CreepRange,
                             "creep_range");
  if (!std::isfinite(variation.gaussian_sigma()) || variation.gaussian_sigma() < 0.0) {
    throw InvalidInput(std::string(kVariationPath) + "gaussian_sigma: " +
                       format_number(variation.gaussian_sigma()) + " is negative");
  }
  gaussian_sigma_ = variation.has_gaussian_sigma() ? variation.gaussian_sigma() : kDefaultGaussianSigma;
  if (const int period = variation.creep_range_pattern_size(); period > 0) {
    if (n % static_cast<std::size_t>(period) != 0) {
      throw InvalidInput(std::string(kVariationPath) + "creep_range_pattern: has " +
                         std::to_string(period) + " values, which does not divide the " +
                         std::to_string(n) + " genes");
    }
    for (int k = 0; k < period; ++k) {
      const double value = variation.creep_range_pattern(k);
      if (!std::isfinite(value) || value <= 0.0 || value > 1.0) {
        throw InvalidInput(std::string(kVariationPath) + "creep_range_pattern: value " +
                           std::to_string(k) + " is " + format_number(value) +
                           ", outside (0, 1]");
      }
    }
    creep_ranges_.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const auto slot = static_cast<int>(i % static_cast<std::size_t>(period));
      creep_ranges_[i] = variation.creep_range_pattern(slot);
    }
  }
  gene_probability_ = fraction_or(variation.has_gene_probability(), variation.gene_probability(),
                                  1.0 / static_cast<double>(n), "gene_probability");
}

std::string VectorRepresentation::name() const {
  return integer_ ? "int_vector" : "real_vector";
}

double VectorRepresentation::clamp_gene(std::size_t gene, double value) const {
  if (integer_) value = std::round(value);
  return std::clamp(value, lower_[gene], upper_[gene]);
}

std::vector<double> VectorRepresentation::values(const proto::Genome& genome) const {
  if (integer_) {
    EVO_DEMAND(genome.has_integer());
    const auto& source = genome.integer().values();
    std::vector<double> out(source.begin(), source.end());
    return out;
  }
  EVO_DEMAND(genome.has_real());
  const auto& source = genome.real().values();
  return std::vector<double>(source.begin(), source.end());
}

proto::Genome VectorRepresentation::make_genome(const std::vector<double>& values) const {
  EVO_DEMAND(values.size() == length());
  proto::Genome genome;
  if (integer_) {
    auto* out = genome.mutable_integer()->mutable_values();
    out->Reserve(static_cast<int>(values.size()));
    for (std::size_t i = 0; i < values.size(); ++i) {
      out->Add(static_cast<std::int64_t>(clamp_gene(i, values[i])));
    }
  } else {
    auto* out = genome.mutable_real()->mutable_values();
    out->Reserve(static_cast<int>(values.size()));
    for (std::size_t i = 0; i < values.size(); ++i) out->Add(clamp_gene(i, values[i]));
  }
  return genome;
}

proto::Genome VectorRepresentation::random_genome(Rng& rng) const {
  std::vector<double> genes(length());
  for (std::size_t i = 0; i < genes.size(); ++i) {
    genes[i] = integer_ ? static_cast<double>(rng.uniform_int(static_cast<std::int64_t>(lower_[i]),
                                                              static_cast<std::int64_t>(upper_[i])))
                        : rng.uniform(lower_[i], upper_[i]);
  }
  return make_genome(genes);
}

std::pair<proto::Genome, proto::Genome> VectorRepresentation::crossover(
    const proto::Genome& first, const proto::Genome& second, Rng& rng) const {
  std::vector<double> a = values(first);
  std::vector<double> b = values(second);
  const std::size_t n = a.size();
  const auto last = static_cast<std::int64_t>(n) - 1;
  switch (crossover_) {
    case proto::VectorVariationSpec::DIFFERENCE: {
      std::vector<double> child_a(n);
      std::vector<double> child_b(n);
      for (std::size_t i = 0; i < n; ++i) {
        const double difference = a[i] - b[i];
        child_a[i] = a[i] + (rng.bernoulli(0.5) ? difference : -difference);
        child_b[i] = b[i] + (rng.bernoulli(0.5) ? difference : -difference);
      }
      return {make_genome(child_a), make_genome(child_b)};
    }
    case proto::VectorVariationSpec::ONE_POINT: {
      if (n >= 2) {
        const auto cut = static_cast<std::size_t>(rng.uniform_int(1, last));
        for (std::size_t i = cut; i < n; ++i) std::swap(a[i], b[i]);
      }
      break;
    }
    case proto::VectorVariationSpec::TWO_POINT: {
      const auto begin = static_cast<std::size_t>(rng.uniform_int(0, last));
      const auto end = static_cast<std::size_t>(
          rng.uniform_int(static_cast<std::int64_t>(begin) + 1, last + 1));
      for (std::size_t i = begin; i < end; ++i) std::swap(a[i], b[i]);
      break;
    }
    case proto::VectorVariationSpec::UNIFORM:
      for (std::size_t i = 0; i < n; ++i) {
        if (rng.bernoulli(0.5)) std::swap(a[i], b[i]);
      }
      break;
    default:  // NO_CROSSOVER
      break;
  }
  return {make_genome(a), make_genome(b)};
}

void VectorRepresentation::mutate(proto::Genome& genome, Rng& rng) const {
  std::vector<double> genes = values(genome);
  const std::size_t n = genes.size();
  switch (mutation_) {
    case proto::VectorVariationSpec::CREEP: {
      const auto count = std::max<std::size_t>(
          1, static_cast<std::size_t>(std::lround(gene_fraction_ * static_cast<double>(n))));
      for (std::size_t k = 0; k < count; ++k) {
        const auto gene = static_cast<std::size_t>(rng.below(n));
        const double step = rng.uniform(0.0, creep_range(gene) * (upper_[gene] - lower_[gene]));
        genes[gene] = clamp_gene(gene, genes[gene] + (rng.bernoulli(0.5) ? step : -step));
      }
      break;
    }
    case proto::VectorVariationSpec::GAUSSIAN:
      for (std::size_t i = 0; i < n; ++i) {
        if (rng.bernoulli(gene_probability_)) {
          genes[i] += rng.normal(0.0, gaussian_sigma_ * (upper_[i] - lower_[i]));
        }
      }
      break;
    default:  // UNIFORM_RESET
      for (std::size_t i = 0; i < n; ++i) {
        if (rng.bernoulli(gene_probability_)) {
          genes[i] = integer_ ? static_cast<double>(rng.uniform_int(
                                    static_cast<std::int64_t>(lower_[i]),
                                    static_cast<std::int64_t>(upper_[i])))
                              : rng.uniform(lower_[i], upper_[i]);
        }
      }
      break;
  }
  genome = make_genome(genes);
}

void VectorRepresentation::validate(const proto::Genome& genome) const {
  if (integer_ ? !genome.has_integer() : !genome.has_real()) {
    throw InvalidInput(std::string("genome: expected a ") + (integer_ ? "integer" : "real") +
                       " vector");
  }
  const std::vector<double> genes = values(genome);
  if (genes.size() != length()) {
    throw InvalidInput("genome: has " + std::to_string(genes.size()) + " genes, the schema " +
                       std::to_string(length()));
  }
  for (std::size_t i = 0; i < genes.size(); ++i) {
    if (!std::isfinite(genes[i])) {
      throw InvalidInput("genome: gene " + std::to_string(i) + " is " + format_number(genes[i]));
    }
    if (genes[i] < lower_[i] || genes[i] > upper_[i]) {
      throw InvalidInput("genome: gene " + std::to_string(i) + " is " + format_number(genes[i]) +
                         ", outside its bounds [" + format_number(lower_[i]) + ", " +
                         format_number(upper_[i]) + "]");
    }
  }
}

double VectorRepresentation::diversity(const std::vector<const proto::Genome*>& genomes) const {
  if (genomes.size() < 2) return 0.0;
  const std::size_t n = length();
  std::vector<double> sum(n, 0.0);
  std::vector<double> sum_squares(n, 0.0);
  for (const proto::Genome* genome : genomes) {
    const std::vector<double> genes = values(*genome);
    EVO_DEMAND(genes.size() == n);
    for (std::size_t i = 0; i < n; ++i) {
      sum[i] += genes[i];
      sum_squares[i] += genes[i] * genes[i];
    }
  }
  const auto count = static_cast<double>(genomes.size());
  double total = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double range = upper_[i] - lower_[i];
    if (range <= 0.0) continue;  // a fixed gene has no spread to measure
    const double mean = sum[i] / count;
    const double variance = std::max(0.0, sum_squares[i] / count - mean * mean);
    total += std::sqrt(variance) / range;
  }
  return total / static_cast<double>(n);
}

}  // namespace evo::algorithms
