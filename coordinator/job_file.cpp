#include "coordinator/job_file.hpp"

#include <array>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <set>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <vector>

#include <google/protobuf/io/tokenizer.h>
#include <google/protobuf/text_format.h>
#include <google/protobuf/util/json_util.h>
#include <spdlog/spdlog.h>

#include "algorithms/contracts.hpp"
#include "algorithms/input_limits.hpp"
#include "algorithms/island_model.hpp"
#include "coordinator/genome_file.hpp"

namespace evo::coordinator {
namespace {

using google::protobuf::Descriptor;
using google::protobuf::FieldDescriptor;
using google::protobuf::TextFormat;
using ParseInfoTree = TextFormat::ParseInfoTree;

// A job name is also a DDS partition and a folder name: keep it to a safe alphabet.
constexpr std::size_t kMaxJobNameLength = 64;
// Ours: far above any genome's text (an 84-gene CPG genome is about 2 KiB).
constexpr std::uintmax_t kMaxGenomeFileBytes = std::uintmax_t{16} << 20;

// The text between the first pair of quotes after `after` in `message`; empty if none.
std::string quoted_after(const std::string& message, const std::string& after) {
  const std::size_t at = message.find(after);
  if (at == std::string::npos) return "";
  const std::size_t open = message.find('"', at + after.size());
  const std::size_t close = open == std::string::npos ? open : message.find('"', open + 1);
  return close == std::string::npos ? "" : message.substr(open + 1, close - open - 1);
}

// The names a misspelt field or enum value could have been, for the parser's two messages
// that do not list them: `Message type "T" has no field named "F".` gets T's fields, and
// `Unknown enumeration value of "V" for field "F".` the values of every enum a field named F
// of a job can hold.
std::string valid_names_hint(const std::string& message) {
  using google::protobuf::Descriptor;
  std::string names;
  const auto add = [&](const std::string& name) { names += (names.empty() ? "" : ", ") + name; };
  if (message.find("has no field named") != std::string::npos) {
    const Descriptor* type = google::protobuf::DescriptorPool::generated_pool()->FindMessageTypeByName(
        quoted_after(message, "Message type"));
    if (type == nullptr) return "";
    for (int i = 0; i < type->field_count(); ++i) add(type->field(i)->name());
    return names.empty() ? "" : " (its fields: " + names + ")";
  }
  if (message.find("Unknown enumeration value") == std::string::npos) return "";
  const std::string field = quoted_after(message, "for field");
  std::vector<const Descriptor*> open{proto::JobSpec::descriptor()};
  std::set<const Descriptor*> seen{open.front()};
  std::set<const google::protobuf::EnumDescriptor*> listed;
  while (!open.empty()) {
    const Descriptor* type = open.back();
    open.pop_back();
    for (int i = 0; i < type->field_count(); ++i) {
      const auto* f = type->field(i);
      if (f->enum_type() != nullptr && f->name() == field && listed.insert(f->enum_type()).second) {
        for (int v = 0; v < f->enum_type()->value_count(); ++v) add(f->enum_type()->value(v)->name());
      }
      if (f->message_type() != nullptr && seen.insert(f->message_type()).second) {
        open.push_back(f->message_type());
      }
    }
  }
  return names.empty() ? "" : " (valid values: " + names + ")";
}

// Collects the text-format parser's errors as "SOURCE:LINE:COL: message" (1-based).
class CollectErrors final : public google::protobuf::io::ErrorCollector {
 public:
  explicit CollectErrors(std::string source) : source_(std::move(source)) {}

  void AddError(int line, google::protobuf::io::ColumnNumber column,
                const std::string& message) override {
    // A plugin problem's parameter message is known only once its plugin is loaded.
    const bool plugin_type = message.find("stored in google.protobuf.Any") != std::string::npos;
    errors_.push_back(format(line, column, message) + valid_names_hint(message) +
                      (plugin_type ? " (a plugin's parameters: load the plugin with --plugin "
                                     "PATH or EVO_PLUGIN_PATH)"
                                   : ""));
  }
  void AddWarning(int line, google::protobuf::io::ColumnNumber column,
                  const std::string& message) override {
    spdlog::warn("{}", format(line, column, message));
  }

  const std::vector<std::string>& errors() const { return errors_; }

 private:
  std::string format(int line, int column, const std::string& message) const {
    // The tokenizer reports -1 for errors not tied to a place (e.g. at the end of input).
    if (line < 0) return source_ + ": " + message;
    return source_ + ":" + std::to_string(line + 1) + ":" + std::to_string(column + 1) + ": " +
           message;
  }

  std::string source_;
  std::vector<std::string> errors_;
};

bool looks_like_json(const std::string& text) {
  for (const char c : text) {
    if (c == ' ' || c == '\t' || c == '\n' || c == '\r') continue;
    return c == '{';
  }
  return false;
}

// Parses text format, recording where each field is written into `tree` if it is not null.
proto::JobSpec parse_text_format(const std::string& text, const std::string& source,
                                 ParseInfoTree* tree) {
  CollectErrors errors(source);
  TextFormat::Parser parser;
  parser.RecordErrorsTo(&errors);
  if (tree != nullptr) parser.WriteLocationsTo(tree);
  proto::JobSpec spec;
  if (!parser.ParseFromString(text, &spec)) {
    std::string message;
    for (const auto& error : errors.errors()) message += (message.empty() ? "" : "\n") + error;
    if (message.empty()) message = source + ": cannot parse the job (text format)";
    throw InvalidInput(message);
  }
  return spec;
}

proto::JobSpec parse_json(const std::string& text, const std::string& source) {
  proto::JobSpec spec;
  const auto status = google::protobuf::util::JsonStringToMessage(text, &spec);
  if (!status.ok()) {
    throw InvalidInput(source + ": invalid JSON job: " + status.message().ToString());
  }
  return spec;
}

// ----- Mapping a "field.path: message" error to the line where the field is written. -----

struct PathSegment {
  std::string field;
  std::optional<std::string> key;  // params["dim"]
  std::optional<int> index;        // values[3]
};

bool is_identifier_char(char c, bool first) {
  return c == '_' || (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') ||
         (!first && c >= '0' && c <= '9');
}

// Splits the leading `a.b["k"].c[2]: ` of `message` into segments; nullopt if the message
// does not start with a field path.
std::optional<std::vector<PathSegment>> split_field_path(const std::string& message) {
  std::vector<PathSegment> path;
  std::size_t p = 0;
  while (true) {
    PathSegment segment;
    while (p < message.size() && is_identifier_char(message[p], segment.field.empty())) {
      segment.field += message[p++];
    }
    if (segment.field.empty()) return std::nullopt;
    if (p < message.size() && message[p] == '[') {
      const std::size_t close = message.find(']', p);
      if (close == std::string::npos) return std::nullopt;
      const std::string inside = message.substr(p + 1, close - p - 1);
      if (inside.size() >= 2 && inside.front() == '"' && inside.back() == '"') {
        segment.key = inside.substr(1, inside.size() - 2);
      } else if (!inside.empty() && inside.find_first_not_of("0123456789") == std::string::npos &&
                 inside.size() < 9) {
        segment.index = std::stoi(inside);
      } else {
        return std::nullopt;
      }
      p = close + 1;
    }
    path.push_back(std::move(segment));
    if (p < message.size() && message[p] == '.') {
      ++p;
      continue;
    }
    if (p + 1 < message.size() && message[p] == ':' && message[p + 1] == ' ') return path;
    return std::nullopt;
  }
}

// The text of 0-based `line`, and the byte offset of tokenizer `column` in it (the tokenizer
// expands tabs to multiples of 8).
std::optional<std::size_t> offset_of(const std::string& text, int line, int column) {
  std::size_t start = 0;
  for (int l = 0; l < line; ++l) {
    start = text.find('\n', start);
    if (start == std::string::npos) return std::nullopt;
    ++start;
  }
  int col = 0;
  std::size_t p = start;
  while (p < text.size() && text[p] != '\n' && col < column) {
    col += text[p] == '\t' ? 8 - col % 8 : 1;
    ++p;
  }
  return p;
}

// Reads the quoted string value of the field whose name starts at `offset` ("key: "dim"").
std::optional<std::string> quoted_value_at(const std::string& text, std::size_t p) {
  while (p < text.size() && is_identifier_char(text[p], false)) ++p;
  while (p < text.size() && (text[p] == ' ' || text[p] == '\t' || text[p] == ':')) ++p;
  if (p >= text.size() || (text[p] != '"' && text[p] != '\'')) return std::nullopt;
  const char quote = text[p++];
  std::string value;
  while (p < text.size() && text[p] != quote && text[p] != '\n') {
    if (text[p] == '\\' && p + 1 < text.size()) ++p;
    value += text[p++];
  }
  return value;
}

// The index of the entry of map field `field` whose key is `key`, as written in the file.
std::optional<int> find_map_entry(const ParseInfoTree& node, const FieldDescriptor* field,
                                  const std::string& key, const std::string& text) {
  const FieldDescriptor* key_field = field->message_type()->FindFieldByName("key");
  for (int i = 0; node.GetLocation(field, i).line >= 0; ++i) {
    const ParseInfoTree* entry = node.GetTreeForNested(field, i);
    if (entry == nullptr) continue;
    const auto where = entry->GetLocation(key_field, -1);
    if (where.line < 0) continue;
    const auto offset = offset_of(text, where.line, where.column);
    if (!offset) continue;
    if (quoted_value_at(text, *offset) == key) return i;
  }
  return std::nullopt;
}

// The 0-based line of the deepest field of `path` that is written in the file, or -1.
int line_of_path(const std::vector<PathSegment>& path, const ParseInfoTree& tree,
                 const std::string& text) {
  int line = -1;
  const Descriptor* type = proto::JobSpec::descriptor();
  const ParseInfoTree* node = &tree;
  for (const auto& segment : path) {
    if (node == nullptr || type == nullptr) break;
    const FieldDescriptor* field = type->FindFieldByName(segment.field);
    if (field == nullptr) break;
    int index = -1;
    if (field->is_map()) {
      const auto entry = segment.key ? find_map_entry(*node, field, *segment.key, text)
                                     : std::optional<int>{};
      if (!entry) break;
      index = *entry;
    } else if (field->is_repeated()) {
      index = segment.index.value_or(0);
    }
    const auto where = node->GetLocation(field, index);
    if (where.line < 0) break;
    line = where.line;
    if (field->cpp_type() != FieldDescriptor::CPPTYPE_MESSAGE) break;
    node = node->GetTreeForNested(field, index);
    if (field->is_map()) {
      // Point at the entry's value if it sits on its own line.
      const FieldDescriptor* value = field->message_type()->FindFieldByName("value");
      if (node != nullptr && node->GetLocation(value, -1).line >= 0) {
        line = node->GetLocation(value, -1).line;
      }
      break;
    }
    type = field->message_type();
  }
  return line;
}

// Rewrites "field.path: message" as "SOURCE:LINE: field.path: message" (LINE where known).
std::string locate(const std::string& message, const std::string& source,
                   const ParseInfoTree* tree, const std::string& text) {
  const auto path = split_field_path(message);
  if (!path || tree == nullptr) return source + ": " + message;
  const int line = line_of_path(*path, *tree, text);
  if (line < 0) return source + ": " + message;
  return source + ":" + std::to_string(line + 1) + ": " + message;
}


void require_non_negative(double value, const std::string& field) {
  if (!std::isfinite(value) || value < 0.0) {
    std::ostringstream msg;
    msg << field << ": " << value << " must be a finite number >= 0";
    throw InvalidInput(msg.str());
  }
}

// The genes `entry` of initial_population.randomise names: "12", "12-20" or a group name.
std::vector<std::uint32_t> genes_of(const std::string& entry,
                                    const std::map<std::string, std::vector<std::uint32_t>>& groups,
                                    const std::string& problem, std::uint64_t genome_values) {
  if (const auto it = groups.find(entry); it != groups.end()) return it->second;
  const auto number = [](const std::string& text, std::uint32_t& out) {
    if (text.empty() || text.size() > 9) return false;
    for (const char c : text) {
      if (c < '0' || c > '9') return false;
    }
    out = static_cast<std::uint32_t>(std::stoul(text));
    return true;
  };
  std::uint32_t first = 0, last = 0;
  const auto dash = entry.find('-');
  if (dash == std::string::npos ? number(entry, first) && number(entry, last)
                                : number(entry.substr(0, dash), first) &&
                                      number(entry.substr(dash + 1), last) && first <= last) {
    if (dash != std::string::npos && last >= genome_values) {  // before it is listed gene by gene
      throw InvalidInput("initial_population.randomise: '" + entry + "': gene " +
                         std::to_string(last) + " is beyond the " + std::to_string(genome_values) +
                         " genes of " + problem + "'s genomes (indices 0 to " +
                         std::to_string(genome_values - 1) + ")");
    }
    std::vector<std::uint32_t> genes;
    for (std::uint32_t g = first; g <= last; ++g) genes.push_back(g);
    return genes;
  }
  std::string names;
  for (const auto& [name, genes] : groups) names += (names.empty() ? "" : ", ") + name;
  throw InvalidInput("initial_population.randomise: '" + entry +
                     "' is not a gene index, a range a-b or a gene group of " + problem +
                     (names.empty() ? " (it has none)" : " (groups: " + names + ")"));
}

// problem.external.working_directory, relative or empty, is taken from `base` (the job
// file's folder; empty: the current directory) and made absolute, so the job's record and
// remote workers on a shared file system see one path.
void anchor_external_working_directory(proto::JobSpec& spec, const std::filesystem::path& base) {
  if (!spec.has_problem() || !spec.problem().has_external()) return;
  proto::ExternalSpec& external = *spec.mutable_problem()->mutable_external();
  const std::filesystem::path given(external.working_directory());
  if (given.is_absolute()) return;
  std::error_code error;
  const std::filesystem::path folder = std::filesystem::absolute(base.empty() ? "." : base, error);
  if (error) return;  // the factory names a folder it cannot use
  external.set_working_directory((folder / given).lexically_normal().string());
  // "dir/." normalises to "dir/": no trailing separator.
  std::string& wd = *external.mutable_working_directory();
  while (wd.size() > 1 && wd.back() == '/') wd.pop_back();
}


// @throws InvalidInput "FIELD: N entries, above the limit of M" for a list longer than
// limits::kMaxListEntries.
void require_list_bound(std::size_t entries, const std::string& field) {
  if (entries > limits::kMaxListEntries) {
    throw InvalidInput(field + ": " + std::to_string(entries) + " entries, above the limit of " +
                       std::to_string(limits::kMaxListEntries) + " (algorithms/input_limits.hpp)");
  }
}

// a * b, saturated at UINT64_MAX.
std::uint64_t saturating_product(std::uint64_t a, std::uint64_t b) {
  if (a != 0 && b > std::numeric_limits<std::uint64_t>::max() / a) {
    return std::numeric_limits<std::uint64_t>::max();
  }
  return a * b;
}

// Refuses a job file of more than limits::kMaxJobFileBytes, before it is parsed.
void require_job_text_bound(std::uintmax_t bytes, const std::string& source) {
  if (bytes > limits::kMaxJobFileBytes) {
    throw InvalidInput(source + ": the job file has " + std::to_string(bytes) +
                       " bytes, above the limit of " + std::to_string(limits::kMaxJobFileBytes) +
                       " (4 MiB) for a job file");
  }
}

// The sizes of a job written in its spec, against algorithms/input_limits.hpp, before its
// problem or any population is built: demes, individuals, and every list and map a job may
// make long.
void require_spec_bounds(const proto::JobSpec& spec) {
  const proto::DemeSpec& demes = spec.demes();
  const std::uint64_t count = demes.has_count() ? demes.count() : 1;
  if (count > limits::kMaxDemes) {
    throw InvalidInput("demes.count: " + std::to_string(count) + " exceeds the limit of " +
                       std::to_string(limits::kMaxDemes) + " demes");
  }
  if (demes.size() > limits::kMaxDemeSize) {
    throw InvalidInput("demes.size: " + std::to_string(demes.size()) + " exceeds the limit of " +
                       std::to_string(limits::kMaxDemeSize) + " individuals per deme");
  }
  const std::uint64_t individuals = count * demes.size();
  if (individuals > limits::kMaxIndividuals) {
    throw InvalidInput("demes.size: " + std::to_string(count) + " demes of " +
                       std::to_string(demes.size()) + " are " + std::to_string(individuals) +
                       " individuals, above the limit of " + std::to_string(limits::kMaxIndividuals) +
                       " (demes.count x demes.size)");
  }
  const std::size_t parameters = static_cast<std::size_t>(spec.problem().params_size()) +
                                 static_cast<std::size_t>(spec.problem().options_size());
  if (parameters > limits::kMaxProblemParameters) {
    throw InvalidInput("problem.params: " + std::to_string(parameters) +
                       " entries in params and options, above the limit of " +
                       std::to_string(limits::kMaxProblemParameters));
  }
  const proto::ExternalSpec& external = spec.problem().external();
  require_list_bound(static_cast<std::size_t>(external.command_size()), "problem.external.command");
  require_list_bound(static_cast<std::size_t>(external.environment_size()),
                     "problem.external.environment");
  require_list_bound(static_cast<std::size_t>(external.genome().lower_size()),
                     "problem.external.genome.lower");
  require_list_bound(static_cast<std::size_t>(external.genome().upper_size()),
                     "problem.external.genome.upper");
  require_list_bound(static_cast<std::size_t>(spec.dispatch().workers_size()), "dispatch.workers");
  require_list_bound(static_cast<std::size_t>(demes.variation().vector().creep_range_pattern_size()),
                     "demes.variation.vector.creep_range_pattern");
  if (spec.dispatch().has_reuse_capacity() &&
      spec.dispatch().reuse_capacity() > limits::kMaxReuseCapacity) {
    throw InvalidInput("dispatch.reuse_capacity: " +
                       std::to_string(spec.dispatch().reuse_capacity()) +
                       " exceeds the limit of " + std::to_string(limits::kMaxReuseCapacity) +
                       " remembered genomes");
  }
  const proto::InitialPopulationSpec& initial = spec.initial_population();
  require_list_bound(static_cast<std::size_t>(initial.randomise_size()), "initial_population.randomise");
  require_list_bound(static_cast<std::size_t>(initial.randomise_genes_size()),
                     "initial_population.randomise_genes");
  if (static_cast<std::uint64_t>(initial.population_size()) > limits::kMaxDemes) {
    throw InvalidInput("initial_population.population: " +
                       std::to_string(initial.population_size()) +
                       " seed demes, above the limit of " + std::to_string(limits::kMaxDemes));
  }
  std::uint64_t members = 0;
  for (const proto::SeedDeme& deme : initial.population()) {
    members += static_cast<std::uint64_t>(deme.members_size());
  }
  if (members > limits::kMaxIndividuals) {
    throw InvalidInput("initial_population.population: " + std::to_string(members) +
                       " seed members, above the limit of " + std::to_string(limits::kMaxIndividuals));
  }
  // The coordinator announces the whole spec on evo/jobs; workers drop a larger sample.
  const std::size_t announced = spec.ByteSizeLong();
  if (announced > limits::kMaxMessageBytes) {
    throw InvalidInput(std::string(initial.population_size() > 0 ? "initial_population.population"
                                                                 : "name") +
                       ": the job's announcement would be " + std::to_string(announced) +
                       " bytes, above the limit of " + std::to_string(limits::kMaxMessageBytes) +
                       " for a DDS sample (a smaller seed population or job)");
  }
}

// The sizes that depend on the problem's genomes: one genome and all genomes of the
// population. (Each resolved gene index is checked against the genome by the representation.)
void require_genome_bounds(const proto::JobSpec& spec, const proto::GenomeSchema& schema) {
  const std::uint64_t values = genome_values_bound(schema);
  if (values > limits::kMaxGenomeValues) {
    throw InvalidInput("problem: " + spec.problem().name() + "'s genomes hold up to " +
                       std::to_string(values) + " values, above the limit of " +
                       std::to_string(limits::kMaxGenomeValues) + " per genome");
  }
  const std::uint64_t individuals =
      std::uint64_t{spec.demes().has_count() ? spec.demes().count() : 1} * spec.demes().size();
  if (saturating_product(individuals, values) > limits::kMaxPopulationValues) {
    throw InvalidInput("demes.size: " + std::to_string(individuals) + " individuals of up to " +
                       std::to_string(values) + " genome values each are " +
                       std::to_string(saturating_product(individuals, values)) +
                       " values, above the limit of " + std::to_string(limits::kMaxPopulationValues) +
                       " (demes.count x demes.size x genome values)");
  }
}

}  // namespace

bool is_valid_job_name(const std::string& name) {
  if (name.empty() || name.size() > kMaxJobNameLength) return false;
  for (const char c : name) {
    if (!(is_identifier_char(c, false) || c == '.' || c == '-')) return false;
  }
  return true;
}

bool is_valid_worker_name(const std::string& name) {
  if (name.empty() || name.size() > limits::kMaxWorkerNameLength) return false;
  for (const char c : name) {
    if (!(is_identifier_char(c, false) || c == '.' || c == '-')) return false;
  }
  return true;
}

std::uint64_t genome_values_bound(const proto::GenomeSchema& schema) {
  switch (schema.kind()) {
    case proto::GenomeSchema::REAL_VECTOR:
    case proto::GenomeSchema::INT_VECTOR:
      return static_cast<std::uint64_t>(std::max(schema.lower_size(), schema.upper_size()));
    case proto::GenomeSchema::LGP: {
      const proto::LgpSchema& lgp = schema.lgp();
      const std::uint64_t programs = lgp.has_programs() ? lgp.programs() : 1;
      const std::uint64_t length = lgp.has_max_length() ? lgp.max_length() : 256;
      return saturating_product(saturating_product(programs, length), 4);
    }
    case proto::GenomeSchema::GAIT: {
      const proto::GaitSchema& gait = schema.gait();
      const std::uint64_t states = gait.has_max_states() ? gait.max_states() : 10;
      return saturating_product(states, std::uint64_t{gait.servos()} + 1);
    }
    case proto::GenomeSchema::UTILITY: {
      // Complete polynomials of total degree <= d in n variables have C(n + d, d) terms, each
      // a coefficient and n exponents.
      const proto::UtilitySchema& utility = schema.utility();
      std::uint64_t total = 0;
      for (const std::uint32_t n : utility.variables()) {
        std::uint64_t terms = 1;
        for (std::uint32_t k = 1; k <= utility.degree() && terms < limits::kMaxGenomeValues; ++k) {
          terms = saturating_product(terms, std::uint64_t{n} + k) / k;
        }
        total += saturating_product(terms, std::uint64_t{n} + 1);
        if (total > limits::kMaxGenomeValues) return total;
      }
      return total;
    }
    default:
      return static_cast<std::uint64_t>(schema.lower_size());
  }
}

void resolve_initial_population(proto::JobSpec& spec, const algorithms::ProblemRegistry& registry) {
  if (!spec.has_initial_population()) return;
  proto::InitialPopulationSpec& initial = *spec.mutable_initial_population();
  if (!initial.genome_file().empty() && !initial.from_run().empty()) {
    throw InvalidInput("initial_population.from_run: give genome_file or from_run, not both");
  }
  if (initial.whole_population() && initial.from_run().empty() && initial.population_size() == 0) {
    throw InvalidInput("initial_population.whole_population: needs from_run (the run folder "
                       "whose final population seeds the demes)");
  }
  if (!initial.has_genome()) {
    std::filesystem::path path;
    std::string field;
    if (!initial.genome_file().empty()) {
      path = initial.genome_file();
      field = "initial_population.genome_file";
    } else if (!initial.from_run().empty()) {
      field = "initial_population.from_run";
      if (!std::filesystem::is_directory(initial.from_run())) {
        throw InvalidInput(field + ": '" + initial.from_run() + "' is not a run folder");
      }
      path = std::filesystem::path(initial.from_run()) / "best.textproto";
    } else {
      throw InvalidInput("initial_population: no seed (set genome_file, from_run or genome)");
    }
    if (!std::filesystem::exists(path)) {
      throw InvalidInput(field + ": " + path.string() + " does not exist");
    }
    // A genome file is small text; never read a device or a huge file (fuzzed job files).
    std::error_code size_error;
    if (!std::filesystem::is_regular_file(path) ||
        std::filesystem::file_size(path, size_error) > kMaxGenomeFileBytes || size_error) {
      throw InvalidInput(field + ": " + path.string() + " is not a genome file (a regular file of at most " +
                         std::to_string(kMaxGenomeFileBytes >> 20) + " MiB)");
    }
    std::optional<double> fitness;
    try {
      *initial.mutable_genome() = read_genome_file(path, fitness);
    } catch (const InvalidInput& error) {
      throw InvalidInput(field + ": " + error.what());
    }
    spdlog::info("initial population seeded from {}{}", path.string(),
                 fitness ? " (fitness " + std::to_string(*fitness) + ")" : std::string());
  }
  if (initial.whole_population() && initial.population_size() == 0) {
    std::vector<proto::SeedDeme> population;
    try {
      population = read_run_population(initial.from_run(), spec.problem().name());
    } catch (const InvalidInput& error) {
      throw InvalidInput("initial_population.from_run: " + std::string(error.what()));
    }
    std::size_t members = 0;
    for (proto::SeedDeme& deme : population) {
      members += static_cast<std::size_t>(deme.members_size());
      *initial.add_population() = std::move(deme);
    }
    spdlog::info("initial population: the {} members of {} demes of {}", members,
                 population.size(), initial.from_run());
  }
  if (initial.randomise_size() == 0) return;
  require_list_bound(static_cast<std::size_t>(initial.randomise_size()), "initial_population.randomise");
  const auto problem = registry.make(spec.problem());
  const auto groups = problem->gene_groups();
  const std::uint64_t values = genome_values_bound(problem->schema());
  std::set<std::uint32_t> genes(initial.randomise_genes().begin(), initial.randomise_genes().end());
  for (const std::string& entry : initial.randomise()) {
    for (const std::uint32_t g : genes_of(entry, groups, spec.problem().name(), values)) genes.insert(g);
  }
  initial.clear_randomise_genes();
  for (const std::uint32_t g : genes) initial.add_randomise_genes(g);
}

proto::JobSpec parse_job_text(const std::string& text, const std::string& source_name) {
  if (looks_like_json(text)) return parse_json(text, source_name);
  return parse_text_format(text, source_name, nullptr);
}

void require_reuse_allowed(const proto::JobSpec& spec, const algorithms::Problem& problem) {
  if (spec.dispatch().reuse_identical() && !problem.seed_independent()) {
    throw InvalidInput("dispatch.reuse_identical: problem " + spec.problem().name() +
                       " as configured draws from the task seed (evaluation noise), so two "
                       "evaluations of one genome may differ; remove reuse_identical or the noise");
  }
}

proto::GenomeSchema validate_job(const proto::JobSpec& spec,
                                 const algorithms::ProblemRegistry& registry) {
  if (!is_valid_job_name(spec.name())) {
    throw InvalidInput("name: \"" + spec.name() +
                       "\" is not a valid job name (1 to 64 characters of A-Z a-z 0-9 _ . -)");
  }
  if (spec.problem().name().empty()) {
    throw InvalidInput("problem.name: no problem given (e.g. problem { name: \"bench.sinc\" })");
  }
  require_spec_bounds(spec);  // before the problem or any population is built
  const auto problem = registry.make(spec.problem());
  const proto::GenomeSchema schema = problem->schema();
  require_genome_bounds(spec, schema);

  const auto& budget = spec.budget();
  require_non_negative(budget.wall_seconds(), "budget.wall_seconds");
  if (budget.has_target()) {
    throw InvalidInput("budget.has_target: not used any more: budget.target_fitness alone sets "
                       "the target (remove has_target)");
  }
  if (budget.has_target_fitness() && !std::isfinite(budget.target_fitness())) {
    throw InvalidInput("budget.target_fitness: " + std::to_string(budget.target_fitness()) +
                       " is not finite");
  }
  if (budget.evaluations() == 0 && budget.wall_seconds() <= 0.0 && !budget.has_target_fitness()) {
    throw InvalidInput(
        "budget: the job would never stop: set evaluations, wall_seconds or target_fitness");
  }
  // Fields whose absence picks their default: a value they are given must be one they can hold.
  const auto positive = [](bool has, double value, const std::string& field, const std::string& unset) {
    if (has && !(std::isfinite(value) && value > 0.0)) {
      std::ostringstream text;
      text << field << ": " << value << " must be above 0 (leave it unset for " << unset << ")";
      throw InvalidInput(text.str());
    }
  };
  const auto& checkpoint = spec.checkpoint();
  positive(checkpoint.has_every_seconds(), checkpoint.every_seconds(), "checkpoint.every_seconds",
           "checkpoints by evaluations only, or every 10 s when every_evaluations is unset too");
  positive(checkpoint.has_every_evaluations(), static_cast<double>(checkpoint.every_evaluations()),
           "checkpoint.every_evaluations", "checkpoints by time only");
  const auto& dispatch = spec.dispatch();
  positive(dispatch.has_lease_seconds(), dispatch.lease_seconds(), "dispatch.lease_seconds", "60 s");
  positive(dispatch.has_max_attempts(), dispatch.max_attempts(), "dispatch.max_attempts", "5");
  positive(dispatch.has_reuse_capacity(), dispatch.reuse_capacity(), "dispatch.reuse_capacity", "65 536");
  positive(spec.has_stats_every(), static_cast<double>(spec.stats_every()), "stats_every", "the deme size");
  if (!std::isfinite(spec.dispatch().hold_seconds())) {
    throw InvalidInput("dispatch.hold_seconds: " + std::to_string(spec.dispatch().hold_seconds()) +
                       " is not finite");
  }
  require_reuse_allowed(spec, *problem);
  for (const std::string& worker : spec.dispatch().workers()) {
    if (!is_valid_job_name(worker)) {  // worker names follow the job-name rules
      throw InvalidInput("dispatch.workers: '" + worker +
                         "' is not a worker name ([A-Za-z0-9_.-]+, as `evo worker --name`)");
    }
  }

  if (spec.has_initial_population()) {
    const auto& initial = spec.initial_population();
    const std::set<std::uint32_t> resolved(initial.randomise_genes().begin(),
                                           initial.randomise_genes().end());
    const auto groups = problem->gene_groups();
    for (const std::string& entry : initial.randomise()) {
      for (const std::uint32_t g :
           genes_of(entry, groups, spec.problem().name(), genome_values_bound(schema))) {
        if (resolved.count(g) == 0) {
          throw InvalidInput("initial_population.randomise: '" + entry +
                             "' is not resolved into randomise_genes (resolve_initial_population)");
        }
      }
    }
  }
  // Demes, engine, variation, migration and the initial population are validated by the
  // model that will run them.
  const algorithms::IslandModel model(spec, schema);
  return schema;
}

// A job whose engine makes no variation is valid (a test of reuse or dispatch may want one)
// but is rarely meant: both probabilities default to 0, so a job file that leaves them out
// evolves nothing. Said once, when the job file is read.
static void warn_without_variation(const proto::JobSpec& spec, const std::string& source_name) {
  const auto& engine = spec.demes().engine();
  const bool steady = !engine.has_generational();
  const double crossover = steady ? engine.steady_state().crossover_probability()
                                  : engine.generational().crossover_probability();
  const double mutation = steady ? engine.steady_state().mutation_probability()
                                 : engine.generational().mutation_probability();
  if (crossover == 0.0 && mutation == 0.0) {
    spdlog::warn("{}: demes.engine.{}: crossover_probability and mutation_probability are both 0 "
                 "(unset): children are copies of their parents and the run evolves nothing; set "
                 "either, e.g. crossover_probability: 0.9 mutation_probability: 1",
                 source_name, steady ? "steady_state" : "generational");
  }
}

LoadedJob load_job_from_text(const std::string& text, const std::string& source_name,
                             const algorithms::ProblemRegistry& registry, const JobEdit& edit) {
  require_job_text_bound(text.size(), source_name);  // before parsing
  LoadedJob job;
  job.source = source_name;
  job.text = text;
  std::unique_ptr<ParseInfoTree> tree;
  if (looks_like_json(text)) {
    job.spec = parse_json(text, source_name);
  } else {
    tree = std::make_unique<ParseInfoTree>();
    job.spec = parse_text_format(text, source_name, tree.get());
  }
  try {
    if (edit) edit(job.spec);
    anchor_external_working_directory(job.spec, {});  // no-op after load_job's anchoring
    resolve_initial_population(job.spec, registry);
    job.schema = validate_job(job.spec, registry);
  } catch (const InvalidInput& error) {
    throw InvalidInput(locate(error.what(), source_name, tree.get(), text));
  } catch (const std::exception& error) {
    // Not expected from validation, but a bad job file must never take the process down.
    throw InvalidInput(source_name + ": " + error.what());
  }
  warn_without_variation(job.spec, source_name);
  return job;
}

LoadedJob load_job(const std::string& path, const algorithms::ProblemRegistry& registry,
                   const JobEdit& edit) {
  // The size is checked before the file is read: a regular file by its size, anything else
  // (a pipe, a device) by reading at most one byte past the limit.
  std::error_code size_error;
  if (std::filesystem::is_regular_file(path, size_error)) {
    const std::uintmax_t bytes = std::filesystem::file_size(path, size_error);
    if (!size_error) require_job_text_bound(bytes, path);
  } else if (std::filesystem::is_directory(path, size_error)) {
    throw InvalidInput(path + ": is a folder, not a job file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw InvalidInput(path + ": cannot open the job file: " + std::strerror(errno));
  }
  std::string text;
  std::array<char, 64 * 1024> chunk{};
  while (in && text.size() <= limits::kMaxJobFileBytes) {
    in.read(chunk.data(), static_cast<std::streamsize>(chunk.size()));
    text.append(chunk.data(), static_cast<std::size_t>(in.gcount()));
  }
  if (in.bad()) throw InvalidInput(path + ": cannot read the job file");
  require_job_text_bound(text.size(), path);
  // A seed path that does not exist as given (relative to the working directory) but does
  // next to the job file is taken from there, so a job runs from outside its folder too.
  const std::filesystem::path job_dir = std::filesystem::path(path).parent_path();
  const JobEdit anchored = [&](proto::JobSpec& spec) {
    if (edit) edit(spec);
    anchor_external_working_directory(spec, job_dir);
    if (!spec.has_initial_population() || spec.initial_population().has_genome()) return;
    proto::InitialPopulationSpec& initial = *spec.mutable_initial_population();
    auto anchor = [&](const std::string& given, auto set) {
      if (given.empty() || job_dir.empty()) return;
      const std::filesystem::path as_given(given);
      std::error_code error;
      if (as_given.is_absolute() || std::filesystem::exists(as_given, error)) return;
      if (std::filesystem::exists(job_dir / as_given, error)) set((job_dir / as_given).string());
    };
    anchor(initial.genome_file(), [&](const std::string& p) { initial.set_genome_file(p); });
    anchor(initial.from_run(), [&](const std::string& p) { initial.set_from_run(p); });
  };
  return load_job_from_text(text, path, registry, anchored);
}

std::string default_job_text() {
  return R"pb(# The default job of `evo run` without a job file.
name: "default"
problem {
  name: "bench.rastrigin"
  bench_rastrigin { dimension: 10 }
}
demes {
  count: 4
  size: 50
  engine {
    steady_state {
      variant: FOUR_TOURNAMENT
      in_flight: 4              # 4 tournaments x 2 children x 4 demes = 32 tasks to share
      crossover_probability: 0.9
      mutation_probability: 1.0
    }
  }
  variation {
    vector { crossover: UNIFORM mutation: GAUSSIAN gaussian_sigma: 0.05 }
  }
}
migration {
  topology: RING
  interval: 500
  count: 5
  selection: SELECT_BEST
  replacement: REPLACE_WORST
}
budget { evaluations: 40000 }
seed: 1
checkpoint { every_seconds: 5 }
)pb";
}

}  // namespace evo::coordinator
