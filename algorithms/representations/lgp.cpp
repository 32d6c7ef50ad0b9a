#include "algorithms/representations/lgp.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>
#include <unordered_map>

#include "algorithms/contracts.hpp"
#include "algorithms/detail/checks.hpp"

namespace evo::algorithms {
namespace {

constexpr const char* kVariationPath = "demes.variation.lgp.";

double probability(double value, const char* field) {
  if (!std::isfinite(value) || value < 0.0 || value > 1.0) {
    std::ostringstream out;
    out << kVariationPath << field << ": " << value << " is not a probability in [0, 1]";
    throw InvalidInput(out.str());
  }
  return value;
}

// One instruction of one program, the unit diversity counts.
using InstructionKey = std::array<std::uint32_t, 5>;  // program, src1, src2, op, dst

struct InstructionKeyHash {
  std::size_t operator()(const InstructionKey& key) const {
    std::uint64_t h = 0xcbf29ce484222325ull;
    for (const std::uint32_t word : key) h = (h ^ word) * 0x100000001b3ull;  // FNV-1a
    return static_cast<std::size_t>(h);
  }
};

}  // namespace

LgpRepresentation::LgpRepresentation(const proto::GenomeSchema& schema,
                                     const proto::LgpVariationSpec& variation) {
  if (schema.kind() != proto::GenomeSchema::LGP) {
    throw InvalidInput("schema.kind: " + proto::GenomeSchema::Kind_Name(schema.kind()) +
                       " is not LGP (an lgp variation needs LGP genomes)");
  }
  vrm_ = lgp::Vrm::from_schema(schema.lgp());
  initial_length_ = lgp::InitialLength::from_schema(schema.lgp(), vrm_.max_length());
  homologous_fraction_ = probability(variation.homologous_fraction(), "homologous_fraction");
  // 0: one instruction per mutated child (lgp::mutate_genome).
  instruction_rate_ = detail::set_or(variation.has_instruction_rate(), variation.instruction_rate(), 0.0,
                                     {0.0, 1.0, true}, std::string(kVariationPath) + "instruction_rate",
                                     "exactly one instruction per mutated child");
}

proto::Genome LgpRepresentation::random_genome(Rng& rng) const {
  proto::Genome genome;
  *genome.mutable_lgp() = lgp::random_genome(vrm_, initial_length_, rng);
  return genome;
}

std::pair<proto::Genome, proto::Genome> LgpRepresentation::crossover(const proto::Genome& first,
                                                                     const proto::Genome& second,
                                                                     Rng& rng) const {
  EVO_DEMAND(first.has_lgp() && second.has_lgp());
  auto programs =
      lgp::crossover_genomes(vrm_, first.lgp(), second.lgp(), homologous_fraction_, rng);
  std::pair<proto::Genome, proto::Genome> children;
  *children.first.mutable_lgp() = std::move(programs.first);
  *children.second.mutable_lgp() = std::move(programs.second);
  return children;
}

void LgpRepresentation::mutate(proto::Genome& genome, Rng& rng) const {
  EVO_DEMAND(genome.has_lgp());
  lgp::mutate_genome(vrm_, *genome.mutable_lgp(), instruction_rate_, rng);
}

void LgpRepresentation::validate(const proto::Genome& genome) const { vrm_.decode(genome); }

double LgpRepresentation::diversity(const std::vector<const proto::Genome*>& genomes) const {
  if (genomes.size() < 2) return 0.0;
  struct Count {
    std::uint64_t occurrences{0};
    std::uint64_t genomes{0};
    std::size_t last_genome{0};  // the last genome counted, + 1 (0: none yet)
  };
  std::unordered_map<InstructionKey, Count, InstructionKeyHash> counts;
  std::uint64_t occurrences = 0;
  for (std::size_t g = 0; g < genomes.size(); ++g) {
    EVO_DEMAND(genomes[g]->has_lgp());
    const auto& programs = genomes[g]->lgp().programs();
    for (int p = 0; p < programs.size(); ++p) {
      const auto& code = programs[p].code();
      for (int k = 0; k + 3 < code.size(); k += 4) {
        const InstructionKey key{static_cast<std::uint32_t>(p), code[k], code[k + 1], code[k + 2],
                                 code[k + 3]};
        Count& count = counts[key];
        ++count.occurrences;
        if (count.last_genome != g + 1) {
          ++count.genomes;
          count.last_genome = g + 1;
        }
        ++occurrences;
      }
    }
  }
  if (occurrences == 0) return 0.0;
  const auto n = static_cast<double>(genomes.size());
  double shared = 0.0;  // sum over occurrences of the share of genomes holding it
  for (const auto& [key, count] : counts) {
    shared += static_cast<double>(count.occurrences) * static_cast<double>(count.genomes) / n;
  }
  const double mean_share = shared / static_cast<double>(occurrences);
  return std::clamp((1.0 - mean_share) / (1.0 - 1.0 / n), 0.0, 1.0);
}

}  // namespace evo::algorithms
