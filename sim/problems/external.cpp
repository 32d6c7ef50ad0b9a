// external: a fitness function written by the user, in any language, run as a child process
// of each worker and spoken to over a line protocol on its stdin/stdout
// (docs/external-evaluators.md; the job file's problem.external, ExternalSpec in evo.proto).
//
// Protocol: one JSON object per line. evo writes
//   {"id": 17, "genome": [0.1, -2.0, ...], "seed": 123}
// (real genes in shortest round-trip form, always with a '.' or an exponent; integer genes as
// integers) and the program answers, in request order,
//   {"id": 17, "fitness": 1.25, "measures": {"distance": 3.2}}   or   {"id": 17, "error": "why"}
// fitness may be the strings "NaN", "Infinity", "-Infinity". Up to max_in_flight requests are
// written before their replies are read.
//
// Failures: a reply with "error", a timeout, the program's exit, a line that is not a valid
// reply (not JSON, wrong id, no or non-numeric fitness) or longer than max_line_bytes fails
// the evaluations concerned with a text naming the command and the request; after anything
// but an "error" reply the program is killed, and it is started again at the next
// evaluation. evaluate_batch() never throws; evaluate() throws std::runtime_error with the
// same text (InvalidInput for a genome that does not fit the schema).
//
// The program is started lazily at the first evaluation (a coordinator that builds the
// problem for its schema never starts it) and lives behind a mutex: the problem is const and
// may be shared by threads, which then take turns.

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "algorithms/contracts.hpp"
#include "algorithms/problem.hpp"
#include "sim/problems/builtin.hpp"
#include "sim/problems/detail/evaluator_process.hpp"
#include "sim/problems/detail/real_genome.hpp"

namespace evo::sim {
namespace {

namespace fs = std::filesystem;

constexpr double kDefaultTimeout = 60.0;
constexpr double kMaxTimeout = 86400.0;
constexpr std::uint32_t kDefaultInFlight = 64;
constexpr std::uint32_t kMaxInFlight = 4096;
constexpr std::uint64_t kDefaultLineBytes = std::uint64_t{1} << 20;
constexpr std::uint64_t kMinLineBytes = 64;
constexpr std::uint64_t kMaxLineBytes = std::uint64_t{1} << 30;
constexpr std::uint32_t kMaxDimension = 1'000'000;
constexpr double kMaxWholeBound = 9.0e15;  // integer bounds stay exact as doubles
constexpr std::size_t kExcerpt = 80;       // bytes of a bad reply quoted in an error

std::string number_text(double x) {
  std::ostringstream out;
  out << x;
  return out.str();
}

// The folder holding evo_evaluator.py, prepended to the program's PYTHONPATH:
// $EVO_PYTHON_DIR, else <exe>/../share/evo/python (installed), else the source tree's python/.
std::string evaluator_python_dir() {
  if (const char* env = std::getenv("EVO_PYTHON_DIR"); env != nullptr && *env != '\0') return env;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = exe.parent_path().parent_path() / "share" / "evo" / "python";
    if (fs::exists(installed / "evo_evaluator.py", ec)) return installed.string();
  }
#ifdef EVO_SOURCE_PYTHON_DIR
  return EVO_SOURCE_PYTHON_DIR;
#else
  return {};
#endif
}

// Appends a double in shortest round-trip form that JSON readers take as a real number.
void append_real(std::string& out, double x) {
  char buf[64];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, x);
  std::string_view text(buf, static_cast<std::size_t>(end - buf));
  out += text;
  if (text.find_first_of(".e") == std::string_view::npos) out += ".0";
}

// A reply's fitness or measure value: a number or one of the three non-finite strings.
std::optional<double> reply_number(const nlohmann::json& value) {
  if (value.is_number()) return value.get<double>();
  if (value.is_string()) {
    const auto& s = value.get_ref<const std::string&>();
    if (s == "NaN") return std::numeric_limits<double>::quiet_NaN();
    if (s == "Infinity") return std::numeric_limits<double>::infinity();
    if (s == "-Infinity") return -std::numeric_limits<double>::infinity();
  }
  return std::nullopt;
}

std::string excerpt(const std::string& line) {
  std::string shown = line.substr(0, kExcerpt);
  for (char& c : shown) {
    if (static_cast<unsigned char>(c) < 0x20) c = ' ';
  }
  return "'" + shown + (line.size() > kExcerpt ? "...'" : "'");
}

/// Everything the factory derived from ExternalSpec.
struct ExternalSettings {
  detail::EvaluatorCommand command;
  bool integer{false};
  std::uint32_t dimension{0};
  std::vector<double> lower;
  std::vector<double> upper;
  double timeout_seconds{kDefaultTimeout};
  std::size_t max_in_flight{kDefaultInFlight};
  bool seed_independent{false};
};

/// The `external` problem. See the file comment for the contract.
class ExternalProblem final : public algorithms::Problem {
 public:
  explicit ExternalProblem(ExternalSettings settings)
      : settings_(std::move(settings)), process_(settings_.command) {}

  std::string name() const override { return "external"; }
  bool seed_independent() const override { return settings_.seed_independent; }
  std::size_t preferred_batch() const override { return settings_.max_in_flight; }

  proto::GenomeSchema schema() const override {
    proto::GenomeSchema schema;
    schema.set_kind(settings_.integer ? proto::GenomeSchema::INT_VECTOR
                                      : proto::GenomeSchema::REAL_VECTOR);
    for (std::uint32_t i = 0; i < settings_.dimension; ++i) {
      schema.add_lower(settings_.lower[i]);
      schema.add_upper(settings_.upper[i]);
    }
    return schema;
  }

  algorithms::Evaluation evaluate(const proto::Genome& genome, std::uint64_t seed) const override {
    encode(0, genome, seed);  // throws InvalidInput for a genome that does not fit
    const algorithms::BatchItem item{&genome, seed};
    auto outcomes = evaluate_batch(std::span<const algorithms::BatchItem>(&item, 1));
    if (outcomes.empty() || !outcomes[0].evaluation) {
      throw std::runtime_error(outcomes.empty() ? "no outcome" : outcomes[0].error);
    }
    return *outcomes[0].evaluation;
  }

  std::vector<algorithms::BatchOutcome> evaluate_batch(
      std::span<const algorithms::BatchItem> items) const override {
    std::vector<algorithms::BatchOutcome> out(items.size());
    try {
      std::lock_guard<std::mutex> lock(mutex_);
      for (std::size_t begin = 0; begin < items.size(); begin += settings_.max_in_flight) {
        const std::size_t end = std::min(items.size(), begin + settings_.max_in_flight);
        run_chunk(items, begin, end, out);
      }
    } catch (const std::exception& error) {
      for (auto& o : out) {
        if (!o.evaluation && o.error.empty()) o.error = std::string("external: ") + error.what();
      }
    } catch (...) {
      for (auto& o : out) {
        if (!o.evaluation && o.error.empty()) o.error = "external: unknown error";
      }
    }
    return out;
  }

 private:
  // One request line; @throws InvalidInput if the genome does not fit the schema.
  std::string encode(std::uint64_t id, const proto::Genome& genome, std::uint64_t seed) const {
    std::string line = "{\"id\":" + std::to_string(id) + ",\"genome\":[";
    if (settings_.integer) {
      if (genome.kind_case() != proto::Genome::kInteger) {
        throw InvalidInput("genome: problem external needs an integer vector genome");
      }
      const auto& values = genome.integer().values();
      if (static_cast<std::size_t>(values.size()) != settings_.dimension) {
        throw InvalidInput("genome.integer.values: problem external needs " +
                           std::to_string(settings_.dimension) + " genes, got " +
                           std::to_string(values.size()));
      }
      for (int i = 0; i < values.size(); ++i) {
        if (i > 0) line += ',';
        line += std::to_string(values[i]);
      }
    } else {
      const auto& values = detail::real_genes(genome, settings_.dimension, name());
      for (int i = 0; i < values.size(); ++i) {
        if (i > 0) line += ',';
        append_real(line, values[i]);
      }
    }
    line += "],\"seed\":" + std::to_string(seed) + "}\n";
    return line;
  }

  // Sends items [begin, end) as one exchange and fills their outcomes.
  void run_chunk(std::span<const algorithms::BatchItem> items, std::size_t begin,
                 std::size_t end, std::vector<algorithms::BatchOutcome>& out) const {
    std::vector<std::string> lines;
    std::vector<std::size_t> index;  // item of each line
    const std::uint64_t first_id = next_id_;
    for (std::size_t i = begin; i < end; ++i) {
      try {
        if (items[i].genome == nullptr) throw InvalidInput("genome: missing");
        lines.push_back(encode(next_id_, *items[i].genome, items[i].seed));
        index.push_back(i);
        ++next_id_;
      } catch (const std::exception& error) {
        out[i].error = error.what();
      }
    }
    if (lines.empty()) return;
    detail::Exchange exchange = process_.exchange(lines, settings_.timeout_seconds, first_id);
    std::string broken;  // set after a protocol violation: the rest is unanswered
    for (std::size_t k = 0; k < lines.size(); ++k) {
      auto& outcome = out[index[k]];
      const std::uint64_t id = first_id + k;
      if (!broken.empty()) {
        outcome.error = "request " + std::to_string(id) + " not answered: " + broken;
        continue;
      }
      if (k >= exchange.replies.size()) {
        outcome.error = k == exchange.replies.size()
                            ? exchange.error
                            : "request " + std::to_string(id) + " not answered: " + exchange.error;
        continue;
      }
      outcome.seconds = exchange.seconds[k];
      std::string violation = parse_reply(exchange.replies[k], id, outcome);
      if (!violation.empty()) {
        outcome.evaluation.reset();
        outcome.error = process_.who() + " " + violation + "; killed";
        broken = outcome.error;
        process_.kill();
      }
    }
  }

  // Fills `outcome` from a reply line; returns "" or the protocol violation.
  std::string parse_reply(const std::string& line, std::uint64_t id,
                          algorithms::BatchOutcome& outcome) const {
    const std::string req = "request " + std::to_string(id);
    try {
      const nlohmann::json reply = nlohmann::json::parse(line, nullptr, false);
      if (reply.is_discarded()) return "answered " + req + " with a line that is not JSON: " + excerpt(line);
      if (!reply.is_object()) return "answered " + req + " with JSON that is not an object: " + excerpt(line);
      const auto id_it = reply.find("id");
      if (id_it == reply.end()) return "answered " + req + " without \"id\": " + excerpt(line);
      if (!id_it->is_number_integer() || id_it->get<std::int64_t>() < 0 ||
          id_it->get<std::uint64_t>() != id) {
        return "answered " + req + " with id " + id_it->dump() +
               " (replies come in request order)";
      }
      if (const auto error_it = reply.find("error"); error_it != reply.end()) {
        outcome.error = process_.who() + " failed " + req + ": " +
                        (error_it->is_string() ? error_it->get<std::string>() : error_it->dump());
        return {};
      }
      const auto fitness_it = reply.find("fitness");
      if (fitness_it == reply.end()) return "answered " + req + " without \"fitness\": " + excerpt(line);
      const auto fitness = reply_number(*fitness_it);
      if (!fitness) {
        return "answered " + req + " with a non-numeric fitness " + excerpt(fitness_it->dump());
      }
      algorithms::Evaluation evaluation;
      evaluation.fitness = *fitness;
      if (const auto m = reply.find("measures"); m != reply.end() && !m->is_null()) {
        if (!m->is_object()) return "answered " + req + " with \"measures\" that is not an object";
        for (const auto& [key, value] : m->items()) {
          const auto number = reply_number(value);
          if (!number) return "answered " + req + " with a non-numeric measure \"" + key + "\"";
          evaluation.measures[key] = *number;
        }
      }
      outcome.evaluation = std::move(evaluation);
      return {};
    } catch (const std::exception& error) {
      return "answered " + req + " with a reply evo cannot read (" + error.what() + ")";
    }
  }

  const ExternalSettings settings_;
  mutable std::mutex mutex_;
  mutable detail::EvaluatorProcess process_;
  mutable std::uint64_t next_id_{1};
};

// problem.external.genome.lower / upper: 1 or `dimension` values -> `dimension` values.
std::vector<double> bounds(const google::protobuf::RepeatedField<double>& given,
                           std::uint32_t dimension, const std::string& field, bool integer) {
  if (given.size() != 1 && static_cast<std::uint32_t>(given.size()) != dimension) {
    throw InvalidInput("problem.external.genome." + field + ": give 1 value or " +
                       std::to_string(dimension) + " (one per gene), got " +
                       std::to_string(given.size()));
  }
  std::vector<double> out(dimension, given[0]);
  if (given.size() > 1) out.assign(given.begin(), given.end());
  for (int i = 0; i < given.size(); ++i) {
    const std::string where = "problem.external.genome." + field + "[" + std::to_string(i) + "]: ";
    if (!std::isfinite(given[i])) throw InvalidInput(where + number_text(given[i]) + " is not finite");
    if (integer && (given[i] != std::floor(given[i]) || std::fabs(given[i]) > kMaxWholeBound)) {
      throw InvalidInput(where + number_text(given[i]) +
                         " is not a whole number (genome kind INTEGER)");
    }
  }
  return out;
}

ExternalSettings settings_of(const proto::ProblemSpec& spec) {
  if (!spec.params().empty() || !spec.options().empty()) {
    throw InvalidInput(std::string("problem.") + (spec.params().empty() ? "options" : "params") +
                       ": problem external takes none; its settings are problem.external");
  }
  const proto::ExternalSpec& ext = spec.external();
  ExternalSettings s;
  // The command.
  if (ext.command_size() == 0) {
    throw InvalidInput("problem.external.command: missing: the program and its arguments, e.g. "
                       "command: \"python3\" command: \"eval.py\"");
  }
  if (ext.command(0).empty()) throw InvalidInput("problem.external.command[0]: empty program name");
  if (ext.shell() && ext.command_size() != 1) {
    throw InvalidInput("problem.external.shell: with shell: true, command is one element (the "
                       "line /bin/sh -c runs), got " + std::to_string(ext.command_size()));
  }
  for (const auto& [key, value] : ext.environment()) {
    if (key.empty() || key.find('=') != std::string::npos) {
      throw InvalidInput("problem.external.environment: '" + key + "' is not a variable name");
    }
  }
  const std::string& wd = ext.working_directory();
  std::error_code ec;
  if (!wd.empty() && !fs::is_directory(wd, ec)) {
    throw InvalidInput("problem.external.working_directory: " + wd + " is not a folder");
  }
  detail::EvaluatorCommand& c = s.command;
  c.working_directory = wd;
  c.environment.insert(ext.environment().begin(), ext.environment().end());
  if (ext.shell()) {
    c.executable = "/bin/sh";
    c.argv = {"/bin/sh", "-c", ext.command(0)};
    c.label = ext.command(0);
  } else {
    const auto path_it = c.environment.find("PATH");
    const char* worker_path = std::getenv("PATH");
    const std::string path = path_it != c.environment.end() ? path_it->second
                             : worker_path != nullptr       ? worker_path
                                                            : "/usr/bin:/bin";
    c.executable = detail::find_executable(ext.command(0), path, wd);
    if (c.executable.empty()) {
      const bool bare = ext.command(0).find('/') == std::string::npos;
      throw InvalidInput("problem.external.command[0]: '" + ext.command(0) + "' " +
                         (bare ? "is not found on PATH"
                               : "is not an executable file" +
                                     (wd.empty() ? std::string() : " (relative to " + wd + ")")));
    }
    c.argv.assign(ext.command().begin(), ext.command().end());
    for (const auto& a : c.argv) c.label += (c.label.empty() ? "" : " ") + a;
  }
  c.log_prefix = spec.name() + " (" + c.label + ")";
  if (const std::string py = evaluator_python_dir(); !py.empty()) {
    const auto it = c.environment.find("PYTHONPATH");
    const char* worker_py = std::getenv("PYTHONPATH");
    const std::string rest = it != c.environment.end() ? it->second
                             : worker_py != nullptr    ? worker_py
                                                       : "";
    c.environment["PYTHONPATH"] = rest.empty() ? py : py + ":" + rest;
  }
  // The genome.
  const proto::ExternalGenome& genome = ext.genome();
  s.integer = genome.kind() == proto::ExternalGenome::INTEGER;
  s.dimension = genome.dimension();
  if (s.dimension < 1 || s.dimension > kMaxDimension) {
    throw InvalidInput("problem.external.genome.dimension: " + std::to_string(s.dimension) +
                       " is outside [1, " + std::to_string(kMaxDimension) + "]");
  }
  s.lower = bounds(genome.lower(), s.dimension, "lower", s.integer);
  s.upper = bounds(genome.upper(), s.dimension, "upper", s.integer);
  for (std::uint32_t i = 0; i < s.dimension; ++i) {
    if (!(s.lower[i] < s.upper[i])) {
      throw InvalidInput("problem.external.genome.upper[" + std::to_string(i) + "]: " +
                         number_text(s.upper[i]) + " is not above lower " + number_text(s.lower[i]));
    }
  }
  // Limits.
  if (ext.has_timeout_seconds()) {
    const double t = ext.timeout_seconds();
    if (!std::isfinite(t) || t <= 0 || t > kMaxTimeout) {
      throw InvalidInput("problem.external.timeout_seconds: " + number_text(t) +
                         " is outside (0, 86400]");
    }
    s.timeout_seconds = t;
  }
  if (ext.has_max_in_flight()) {
    if (ext.max_in_flight() < 1 || ext.max_in_flight() > kMaxInFlight) {
      throw InvalidInput("problem.external.max_in_flight: " + std::to_string(ext.max_in_flight()) +
                         " is outside [1, 4096]");
    }
    s.max_in_flight = ext.max_in_flight();
  }
  c.max_line_bytes = kDefaultLineBytes;
  if (ext.has_max_line_bytes()) {
    if (ext.max_line_bytes() < kMinLineBytes || ext.max_line_bytes() > kMaxLineBytes) {
      throw InvalidInput("problem.external.max_line_bytes: " + std::to_string(ext.max_line_bytes()) +
                         " is outside [64, 1073741824]");
    }
    c.max_line_bytes = ext.max_line_bytes();
  }
  s.seed_independent = ext.seed_independent();
  return s;
}

constexpr const char* kHelp = R"(external: your own evaluator program, in any language, evaluates genomes.
Each worker starts the program once (at its first evaluation) and talks to it over stdin/stdout,
one JSON object per line (docs/external-evaluators.md):
  evo writes   {"id": 17, "genome": [0.1, -2.0, ...], "seed": 123}
  it answers   {"id": 17, "fitness": 1.25, "measures": {"distance": 3.2}}   or   {"id": 17, "error": "why"}
Replies come in request order; fitness may be "NaN", "Infinity" or "-Infinity". Anything else the
program prints on stdout breaks the protocol; print diagnostics on stderr (logged by the worker).
Python: `from evo_evaluator import serve` (evo puts its python folder on PYTHONPATH).

problem.external fields:
  command            the program and its arguments (argv), run directly; command[0] is looked up
                     on PATH when it has no '/'. Required.
  shell              true: command is one string run as /bin/sh -c COMMAND. Default false.
  working_directory  the program's folder; relative or empty: the job file's folder.
  environment        variables added to the worker's, e.g. environment { key: "K" value: "v" }
  genome.kind        REAL (default) or INTEGER (whole numbers, bounds inclusive)
  genome.dimension   genes, [1, 1000000]. Required.
  genome.lower/upper 1 value (every gene) or dimension values; finite, lower < upper.
  timeout_seconds    per evaluation, from its request's write; default 60, (0, 86400].
  max_in_flight      requests written before replies are read; default 64, [1, 4096].
  max_line_bytes     longest reply line; default 1048576, [64, 1073741824].
  seed_independent   true: the program ignores the seed (allows dispatch.reuse_identical).
problem.minimize: true minimises the program's fitness. No params or options.

A failed evaluation (an "error" reply, a timeout, the program's exit or crash, a reply that is
not valid, a line over max_line_bytes) is retried per dispatch.max_attempts, then given -inf;
the program is restarted after anything but an "error" reply.

Example:
  problem {
    name: "external"
    minimize: true
    external {
      command: "python3" command: "sphere.py"
      genome { kind: REAL dimension: 10 lower: -5.12 upper: 5.12 }
      timeout_seconds: 10
      seed_independent: true
    }
  }
)";

}  // namespace

void register_external(algorithms::ProblemRegistry& registry) {
  registry.add(
      "external", "your own evaluator program (any language) over a JSON line protocol",
      [](const proto::ProblemSpec& spec) -> std::unique_ptr<const algorithms::Problem> {
        return std::make_unique<ExternalProblem>(settings_of(spec));
      },
      kHelp);
}

}  // namespace evo::sim
