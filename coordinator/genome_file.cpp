#include "coordinator/genome_file.hpp"

#include <google/protobuf/io/tokenizer.h>
#include <google/protobuf/text_format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>

#include <spdlog/spdlog.h>

#include "coordinator/checkpoint_file.hpp"
#include "proto/checkpoint.pb.h"

#include "algorithms/contracts.hpp"

namespace evo::coordinator {
namespace {

// Keeps the first syntax error instead of logging it.
class FirstError final : public google::protobuf::io::ErrorCollector {
 public:
  void AddError(int line, google::protobuf::io::ColumnNumber column,
                const std::string& message) override {
    if (error.empty()) {
      error = std::to_string(line + 1) + ":" + std::to_string(column + 1) + ": " + message;
    }
  }
  std::string error;
};

template <class Message>
bool parse_text(const std::string& text, Message& message, std::string& error) {
  FirstError errors;
  google::protobuf::TextFormat::Parser parser;
  parser.RecordErrorsTo(&errors);
  if (parser.ParseFromString(text, &message)) return true;
  error = errors.error;
  return false;
}

// Appends the evaluated members with a finite fitness.
void take_evaluated(const google::protobuf::RepeatedPtrField<proto::IndividualState>& members,
                    std::vector<std::pair<double, const proto::Genome*>>& out) {
  for (const proto::IndividualState& member : members) {
    if (member.evaluated() && std::isfinite(member.fitness())) {
      out.emplace_back(member.fitness(), &member.genome());
    }
  }
}

}  // namespace

proto::Genome read_genome_file(const std::filesystem::path& path, std::optional<double>& fitness) {
  std::ifstream in(path);
  if (!in) throw InvalidInput(path.string() + ": cannot read the genome");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  proto::BestIndividual best;
  std::string best_error;
  if (parse_text(text, best, best_error) && best.has_genome()) {
    fitness = best.fitness();
    return best.genome();
  }
  proto::Genome genome;
  std::string genome_error;
  if (parse_text(text, genome, genome_error) &&
      genome.kind_case() != proto::Genome::KIND_NOT_SET) {
    return genome;
  }
  throw InvalidInput(path.string() + ": neither a BestIndividual nor a Genome in text format (" +
                     (best_error.empty() ? "no genome" : best_error) + ")");
}

std::vector<proto::SeedDeme> read_run_population(const std::filesystem::path& run_dir,
                                                 const std::string& problem) {
  const std::filesystem::path file = run_dir / kCheckpointFile;
  const std::optional<GoodCheckpoint> good = read_good_checkpoint(run_dir);
  if (!good) {
    throw InvalidInput(file.string() + " does not exist (a whole population is read from the "
                       "run's checkpoint)");
  }
  if (!good->newer_refused.empty()) {
    spdlog::warn("{}; reading the population of the previous checkpoint, {}", good->newer_refused,
                 good->file.string());
  }
  const proto::Checkpoint& checkpoint = good->checkpoint;
  if (checkpoint.spec().problem().name() != problem) {
    throw InvalidInput(file.string() + ": a run of " + checkpoint.spec().problem().name() +
                       ", not of this job's " + problem);
  }
  std::vector<proto::SeedDeme> population;
  for (const proto::DemeState& deme : checkpoint.model().demes()) {
    std::vector<std::pair<double, const proto::Genome*>> members;
    const proto::EngineSnapshot& engine = deme.engine();
    if (engine.has_steady_state()) take_evaluated(engine.steady_state().members(), members);
    if (engine.has_generational()) {
      take_evaluated(engine.generational().parents(), members);
      if (members.empty()) take_evaluated(engine.generational().offspring(), members);
    }
    if (members.empty()) continue;  // another shard's deme, or none evaluated yet
    std::stable_sort(members.begin(), members.end(),
                     [](const auto& a, const auto& b) { return a.first > b.first; });
    proto::SeedDeme& seeds = population.emplace_back();
    for (const auto& member : members) *seeds.add_members() = *member.second;
  }
  if (population.empty()) throw InvalidInput(file.string() + ": no deme has an evaluated member");
  return population;
}

}  // namespace evo::coordinator
