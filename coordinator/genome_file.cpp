#include "coordinator/genome_file.hpp"

#include <google/protobuf/io/tokenizer.h>
#include <google/protobuf/text_format.h>

#include <fstream>
#include <sstream>
#include <string>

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

}  // namespace evo::coordinator
