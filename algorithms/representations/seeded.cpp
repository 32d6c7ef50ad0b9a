#include "algorithms/representations/seeded.hpp"

#include <algorithm>
#include <string>

#include "algorithms/contracts.hpp"

namespace evo::algorithms {
namespace {

int gene_count(const proto::Genome& genome) {
  if (genome.has_real()) return genome.real().values_size();
  if (genome.has_integer()) return genome.integer().values_size();
  return 0;
}

}  // namespace

SeededRepresentation::SeededRepresentation(std::shared_ptr<const Representation> inner,
                                           const proto::InitialPopulationSpec& spec,
                                           std::uint32_t deme)
    : inner_(std::move(inner)), seed_(spec.genome()),
      evolve_only_randomised_(spec.evolve_only_randomised()) {
  EVO_DEMAND(inner_ != nullptr);
  if (spec.whole_population() || spec.population_size() > 0) {
    if (!spec.randomise().empty() || spec.randomise_genes_size() > 0 ||
        spec.evolve_only_randomised()) {
      throw InvalidInput("initial_population.whole_population: a run's whole population is "
                         "taken as it is (no randomise or evolve_only_randomised with it)");
    }
    if (spec.population_size() == 0) {
      throw InvalidInput("initial_population.whole_population: no members (set from_run to a "
                         "run folder with a checkpoint.pb; the loader reads them)");
    }
    const int source = static_cast<int>(deme % static_cast<std::uint32_t>(spec.population_size()));
    const proto::SeedDeme& seeds = spec.population(source);
    if (seeds.members_size() == 0) {
      throw InvalidInput("initial_population.population[" + std::to_string(source) +
                         "]: a deme without members");
    }
    for (int i = 0; i < seeds.members_size(); ++i) {
      try {
        inner_->validate(seeds.members(i));
      } catch (const InvalidInput& error) {
        throw InvalidInput("initial_population.population[" + std::to_string(source) +
                           "].members[" + std::to_string(i) +
                           "]: does not fit the problem's genomes (" + error.what() + ")");
      }
    }
    members_.assign(seeds.members().begin(), seeds.members().end());
    if (seed_.kind_case() == proto::Genome::KIND_NOT_SET) seed_ = members_.front();
  }
  if (seed_.kind_case() == proto::Genome::KIND_NOT_SET) {
    throw InvalidInput(
        "initial_population.genome: no seed genome (give initial_population.genome_file or "
        "initial_population.from_run)");
  }
  try {
    inner_->validate(seed_);
  } catch (const InvalidInput& error) {
    throw InvalidInput("initial_population.genome: the seed does not fit the problem's genomes (" +
                       std::string(error.what()) + ")");
  }
  const bool vector = seed_.has_real() || seed_.has_integer();
  const int genes = gene_count(seed_);
  for (const std::uint32_t gene : spec.randomise_genes()) {
    if (!vector) {
      throw InvalidInput("initial_population.randomise_genes: only vector genomes have gene "
                         "indices; this problem's seed can only be cloned");
    }
    if (gene >= static_cast<std::uint32_t>(genes)) {
      throw InvalidInput("initial_population.randomise_genes: gene " + std::to_string(gene) +
                         " is outside the genome (" + std::to_string(genes) + " genes)");
    }
    randomise_.push_back(static_cast<int>(gene));
  }
  std::sort(randomise_.begin(), randomise_.end());
  randomise_.erase(std::unique(randomise_.begin(), randomise_.end()), randomise_.end());
  fixed_.assign(static_cast<std::size_t>(genes), 1);
  for (const int gene : randomise_) fixed_[static_cast<std::size_t>(gene)] = 0;
  if (evolve_only_randomised_ && randomise_.empty()) {
    throw InvalidInput("initial_population.evolve_only_randomised: no gene would evolve "
                       "(initial_population.randomise is empty)");
  }
}

void SeededRepresentation::copy_from_seed(proto::Genome& genome,
                                          const std::vector<char>& from_seed) const {
  if (seed_.has_real()) {
    EVO_DEMAND(genome.has_real() && genome.real().values_size() == seed_.real().values_size());
    auto* values = genome.mutable_real()->mutable_values();
    for (int i = 0; i < values->size(); ++i) {
      if (from_seed[static_cast<std::size_t>(i)]) values->Set(i, seed_.real().values(i));
    }
  } else if (seed_.has_integer()) {
    EVO_DEMAND(genome.has_integer() &&
               genome.integer().values_size() == seed_.integer().values_size());
    auto* values = genome.mutable_integer()->mutable_values();
    for (int i = 0; i < values->size(); ++i) {
      if (from_seed[static_cast<std::size_t>(i)]) values->Set(i, seed_.integer().values(i));
    }
  }
}

proto::Genome SeededRepresentation::random_genome(Rng& rng) const {
  if (randomise_.empty()) return seed_;
  proto::Genome genome = inner_->random_genome(rng);
  copy_from_seed(genome, fixed_);
  return genome;
}

proto::Genome SeededRepresentation::initial_genome(std::size_t member, Rng& rng) const {
  if (members_.empty()) return random_genome(rng);
  return members_[member % members_.size()];
}

std::pair<proto::Genome, proto::Genome> SeededRepresentation::crossover(
    const proto::Genome& first, const proto::Genome& second, Rng& rng) const {
  auto children = inner_->crossover(first, second, rng);
  if (evolve_only_randomised_) {
    copy_from_seed(children.first, fixed_);
    copy_from_seed(children.second, fixed_);
  }
  return children;
}

void SeededRepresentation::mutate(proto::Genome& genome, Rng& rng) const {
  inner_->mutate(genome, rng);
  if (evolve_only_randomised_) copy_from_seed(genome, fixed_);
}

std::shared_ptr<const Representation> seed_representation(
    std::shared_ptr<const Representation> inner, const proto::JobSpec& spec,
    std::uint32_t deme) {
  if (!spec.has_initial_population()) return inner;
  return std::make_shared<const SeededRepresentation>(std::move(inner),
                                                      spec.initial_population(), deme);
}

bool seeds_per_deme(const proto::JobSpec& spec) {
  return spec.has_initial_population() && (spec.initial_population().whole_population() ||
                                           spec.initial_population().population_size() > 0);
}

}  // namespace evo::algorithms
