#include "worker/operator_evaluator.hpp"

#include <google/protobuf/text_format.h>

#include <cctype>
#include <cmath>
#include <fstream>
#include <istream>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include "algorithms/contracts.hpp"
#include "algorithms/representation.hpp"
#include "sim/text_tokens.hpp"

namespace evo::worker {
namespace {

constexpr double kMaxTime = 10000.0;     // s: longer is a typing error
constexpr double kMissedGateFitness = 0.1;  // Paper VII

std::string lowercase_trimmed(std::string_view line) {
  std::size_t a = 0;
  std::size_t b = line.size();
  while (a < b && std::isspace(static_cast<unsigned char>(line[a]))) ++a;
  while (b > a && std::isspace(static_cast<unsigned char>(line[b - 1]))) --b;
  std::string text(line.substr(a, b - a));
  for (char& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return text;
}

}  // namespace

std::optional<OperatorOutcome> parse_operator_outcome(std::string_view line, std::string& error) {
  const std::string text = lowercase_trimmed(line);
  OperatorOutcome outcome;
  if (text == "fell") {
    outcome.fell = true;
    return outcome;
  }
  if (text == "missed") {
    outcome.missed_gate = true;
    return outcome;
  }
  if (text.empty()) {
    error = "empty input: type a time in seconds, 'fell' or 'missed'";
    return std::nullopt;
  }
  const std::optional<double> number = sim::parse_number(text);
  if (!number) {
    error = "'" + text + "' is not a time in seconds, 'fell' or 'missed'";
    return std::nullopt;
  }
  const double value = *number;
  if (value <= 0.0 || value >= kMaxTime) {
    error = "time '" + text + "' must be a number of seconds in (0, 10000)";
    return std::nullopt;
  }
  outcome.time = value;
  return outcome;
}

std::string gait_text(const proto::GaitGenome& gait) {
  std::ostringstream out;
  const int servos = gait.states_size() > 0 ? gait.states(0).angles_size() : 0;
  out << "gait " << gait.states_size() << ' ' << servos << '\n';
  for (int i = 0; i < gait.states_size(); ++i) {
    out << "state " << i + 1 << ':';
    for (const int value : gait.states(i).angles()) out << ' ' << value;
    out << " R " << gait.states(i).ramp() << '\n';
  }
  out << "end\n";
  return out.str();
}

OperatorProblem::OperatorProblem(std::unique_ptr<const algorithms::Problem> inner, OperatorIo io)
    : inner_(std::move(inner)), io_(std::move(io)) {
  EVO_DEMAND(inner_ && io_.in && io_.out && io_.t_sg > 0.0);
}

algorithms::Evaluation OperatorProblem::evaluate(const proto::Genome& genome,
                                                 std::uint64_t /*seed*/) const {
  algorithms::make_representation(inner_->schema(), {})->validate(genome);
  std::string shown;
  if (genome.has_gait()) {
    shown = gait_text(genome.gait());
  } else {
    google::protobuf::TextFormat::PrintToString(genome, &shown);
  }
  std::ostream& out = *io_.out;
  out << "---- evaluate on the robot (" << inner_->name() << ") ----\n" << shown;
  if (!io_.gait_out.empty()) {
    std::ofstream device(io_.gait_out);
    device << shown;
    if (!device) throw std::runtime_error("operator: cannot write --gait-out " + io_.gait_out);
    out << "(written to " << io_.gait_out << ")\n";
  }
  while (true) {
    out << "outcome: time T in seconds, 'fell' or 'missed'? " << std::flush;
    std::string line;
    if (!std::getline(*io_.in, line)) throw std::runtime_error("operator: input ended");
    std::string error;
    const std::optional<OperatorOutcome> outcome = parse_operator_outcome(line, error);
    if (!outcome) {
      out << "refused: " << error << '\n';
      continue;
    }
    algorithms::Evaluation evaluation;
    evaluation.fitness = outcome->fell          ? 0.0
                         : outcome->missed_gate ? kMissedGateFitness
                                                : io_.t_sg / outcome->time;
    evaluation.measures["fell"] = outcome->fell ? 1.0 : 0.0;
    evaluation.measures["in_gate"] = outcome->fell || outcome->missed_gate ? 0.0 : 1.0;
    if (!outcome->fell && !outcome->missed_gate) evaluation.measures["time"] = outcome->time;
    evaluation.measures["t_sg"] = io_.t_sg;
    if (genome.has_gait()) evaluation.measures["states"] = genome.gait().states_size();
    out << "fitness " << evaluation.fitness << '\n';
    return evaluation;
  }
}

algorithms::ProblemRegistry operator_registry(const algorithms::ProblemRegistry& inner,
                                              const OperatorIo& io) {
  algorithms::ProblemRegistry registry;
  for (const auto& [name, summary] : inner.list()) {
    registry.add(name, "operator-evaluated: " + summary,
                 [&inner, io](const proto::ProblemSpec& spec)
                     -> std::unique_ptr<const algorithms::Problem> {
                   return std::make_unique<OperatorProblem>(inner.make(spec), io);
                 });
  }
  return registry;
}

}  // namespace evo::worker
