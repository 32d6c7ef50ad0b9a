// docs/job-reference.md is generated here from the descriptors of proto/evo.proto and their
// comments: every field a job file can set, by its path from the top level, its type and its
// meaning, so the reference cannot drift from the proto. protoc writes the descriptors with
// their source info (comments and spans) and every import as one FileDescriptorSet at build
// time (EVO_JOB_DESCRIPTORS, tests/docs/CMakeLists.txt); a DescriptorPool built from it keeps
// the comments, which FieldDescriptor::GetSourceLocation then gives.
//
// A stale page fails the test; with EVO_UPDATE_DOCS=1 in the environment the test writes
// the page instead.
#include <google/protobuf/descriptor.h>
#include <google/protobuf/descriptor.pb.h>
#include <google/protobuf/descriptor_database.h>
#include <google/protobuf/dynamic_message.h>
#include <gtest/gtest.h>

#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
namespace pb = google::protobuf;

const fs::path kRoot = EVO_TEST_SOURCE_DIR;
const fs::path kPage = kRoot / "docs" / "job-reference.md";

std::string read_all(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The descriptors of proto/evo.proto and everything it imports, with their comments.
class Descriptors {
 public:
  Descriptors() {
    std::ifstream in(EVO_JOB_DESCRIPTORS, std::ios::binary);
    pb::FileDescriptorSet set;
    if (!set.ParseFromIstream(&in)) return;
    for (const auto& file : set.file()) database_.Add(file);
    file_ = pool_.FindFileByName("proto/evo.proto");
  }
  const pb::FileDescriptor* file() const { return file_; }
  const pb::DescriptorPool& pool() const { return pool_; }

 private:
  pb::SimpleDescriptorDatabase database_;
  pb::DescriptorPool pool_{&database_};
  const pb::FileDescriptor* file_ = nullptr;
};

// The per-problem parameter messages have their own generated page, docs/problems.md.
bool is_problem_params(const pb::Descriptor* message) {
  return message->file()->name().rfind("sim/problems/params/", 0) == 0;
}

// Messages documented where protobuf documents them (google.protobuf.Any).
bool is_well_known(const pb::Descriptor* message) {
  return message->file()->name().rfind("google/protobuf/", 0) == 0;
}

// Markdown for comment text: `*` and `<` outside code spans are escaped (a comment's
// "4*i .. 4*i+3" is no emphasis, its "<name>" no HTML tag) and, in a table cell, `|`
// everywhere (GitHub splits cells on it even inside code spans).
std::string markdown_text(const std::string& text, bool table_cell) {
  std::string out;
  bool in_code = false;
  for (char c : text) {
    if (c == '`') in_code = !in_code;
    if (c == '|' && table_cell) {
      out += "\\|";
    } else if (c == '*' && !in_code) {
      out += "\\*";
    } else if (c == '<' && !in_code) {
      out += "&lt;";
    } else {
      out += c;
    }
  }
  return out;
}

// A comment as one line: its lines trimmed and joined with spaces.
std::string join_lines(const std::string& comment) {
  std::string out, line;
  std::istringstream lines(comment);
  while (std::getline(lines, line)) {
    const auto first = line.find_first_not_of(" \t");
    if (first == std::string::npos) continue;
    const auto last = line.find_last_not_of(" \t\r");
    if (!out.empty()) out += ' ';
    out += line.substr(first, last - first + 1);
  }
  return out;
}

// The anchor GitHub gives a heading: lower case, spaces to '-', other punctuation dropped.
std::string anchor(const std::string& heading) {
  std::string out;
  for (char c : heading) {
    if (std::isalnum(static_cast<unsigned char>(c))) {
      out += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    } else if (c == ' ' || c == '-') {
      out += '-';
    } else if (c == '_') {
      out += '_';
    }
  }
  return out;
}

// A message's or enum's heading: its name within the package (SteadyStateSpec.Variant).
template <typename D>
std::string heading(const D* descriptor) {
  const std::string& package = descriptor->file()->package();
  return descriptor->full_name().substr(package.empty() ? 0 : package.size() + 1);
}

// The registered problem name of a parameter message, from its (problem_params) option. The
// option is read through a dynamic message of this pool, so it is found whether or not the
// generated options code is linked in.
std::string problem_name(const pb::DescriptorPool& pool, const pb::Descriptor* params) {
  const pb::FieldDescriptor* extension = pool.FindExtensionByName("evo.proto.problem_params");
  const pb::Descriptor* options_type = pool.FindMessageTypeByName("google.protobuf.MessageOptions");
  if (extension == nullptr || options_type == nullptr) return "";
  pb::DynamicMessageFactory factory(&pool);
  std::unique_ptr<pb::Message> options(factory.GetPrototype(options_type)->New());
  if (!options->ParseFromString(params->options().SerializeAsString())) return "";
  if (!options->GetReflection()->HasField(*options, extension)) return "";
  const pb::Message& spec = options->GetReflection()->GetMessage(*options, extension);
  const pb::FieldDescriptor* problem = spec.GetDescriptor()->FindFieldByName("problem");
  return problem == nullptr ? "" : spec.GetReflection()->GetString(spec, problem);
}

class ReferenceWriter {
 public:
  explicit ReferenceWriter(const Descriptors& descriptors) : descriptors_(descriptors) {}

  std::string page() {
    const pb::Descriptor* job = descriptors_.pool().FindMessageTypeByName("evo.proto.JobSpec");
    if (job == nullptr) return "";
    collect_paths(job, "", {});
    std::ostringstream out;
    out << "# Job-file reference\n\n"
        << "Generated from the comments of `proto/evo.proto` by "
           "`tests/docs/job_reference_test.cpp`, which fails when the two disagree: run "
           "`EVO_UPDATE_DOCS=1 ctest -R DocsJobReference` in the build folder to rewrite this "
           "page. [job-files.md](job-files.md) is the overview.\n\n"
        << "A job file is `evo.proto.JobSpec` in protobuf text format. Each field below is "
           "named by its path from the top level: `demes.engine.steady_state.in_flight` is "
           "written `demes { engine { steady_state { in_flight: 2 } } }`. An `optional` field "
           "knows whether it was set: unset, it takes the default its meaning gives. Fields of "
           "one `oneof` exclude each other. One section per message, in the order a job file "
           "reaches them; a problem's own parameters (`problem.bench_rastrigin`, ...) are in "
           "[problems.md](problems.md).\n";
    write_message(out, job);
    return out.str();
  }

 private:
  // Every path at which each message is reached, depth first in declaration order.
  void collect_paths(const pb::Descriptor* message, const std::string& path,
                     std::vector<const pb::Descriptor*> stack) {
    paths_[message].push_back(path);
    stack.push_back(message);
    for (int i = 0; i < message->field_count(); ++i) {
      const pb::Descriptor* type = documented_type(message->field(i));
      if (type == nullptr) continue;
      bool on_stack = false;
      for (const auto* m : stack) on_stack = on_stack || m == type;
      if (!on_stack) collect_paths(type, join(path, message->field(i)->name()), stack);
    }
  }

  // The message a field leads to that gets its own section (a map's value type), if any.
  static const pb::Descriptor* documented_type(const pb::FieldDescriptor* field) {
    const pb::FieldDescriptor* value = field->is_map() ? field->message_type()->map_value() : field;
    const pb::Descriptor* type = value->message_type();
    if (type == nullptr || is_problem_params(type) || is_well_known(type)) return nullptr;
    return type;
  }

  static std::string join(const std::string& path, const std::string& name) {
    return path.empty() ? name : path + "." + name;
  }

  void write_message(std::ostream& out, const pb::Descriptor* message) {
    if (written_.count(message)) return;
    written_.insert(message);
    const std::vector<std::string>& paths = paths_.at(message);
    const std::string& path = paths.front();
    out << "\n## " << heading(message) << "\n\n";
    if (path.empty()) {
      out << "The top level of a job file.";
    } else {
      out << "At ";
      for (size_t i = 0; i < paths.size(); ++i) {
        out << (i == 0 ? "" : i + 1 == paths.size() ? " and " : ", ") << '`' << paths[i] << '`';
      }
      out << '.';
    }
    const std::string about = comment(message);
    if (!about.empty()) out << ' ' << markdown_text(about, false);
    out << "\n\n| field | type | meaning |\n| --- | --- | --- |\n";
    std::vector<const pb::EnumDescriptor*> enums;
    for (int i = 0; i < message->field_count(); ++i) {
      const pb::FieldDescriptor* field = message->field(i);
      out << "| `" << join(path, field->name()) << "` | " << type_cell(field) << " | "
          << meaning_cell(field) << " |\n";
      const pb::FieldDescriptor* value =
          field->is_map() ? field->message_type()->map_value() : field;
      if (value->enum_type() != nullptr) enums.push_back(value->enum_type());
    }
    for (const auto* type : enums) write_enum(out, type);
    for (int i = 0; i < message->field_count(); ++i) {
      if (const pb::Descriptor* type = documented_type(message->field(i))) write_message(out, type);
    }
  }

  void write_enum(std::ostream& out, const pb::EnumDescriptor* type) {
    if (!written_enums_.insert(type).second) return;
    out << "\n### " << heading(type) << "\n\n";
    const std::string about = comment(type);
    if (!about.empty()) out << markdown_text(about, false) << "\n\n";
    out << "| value | number | meaning |\n| --- | --- | --- |\n";
    for (int i = 0; i < type->value_count(); ++i) {
      const pb::EnumValueDescriptor* value = type->value(i);
      out << "| `" << value->name() << "` | " << value->number() << " | "
          << markdown_text(comment(value), true) << " |\n";
    }
  }

  std::string type_name(const pb::FieldDescriptor* field) {
    if (const pb::Descriptor* type = field->message_type()) {
      if (is_problem_params(type)) {
        return "[" + heading(type) + "](problems.md#" +
               anchor(problem_name(descriptors_.pool(), type)) + ")";
      }
      if (is_well_known(type)) return "`" + type->full_name() + "`";
      return "[" + heading(type) + "](#" + anchor(heading(type)) + ")";
    }
    if (const pb::EnumDescriptor* type = field->enum_type()) {
      std::string out = "enum [" + heading(type) + "](#" + anchor(heading(type)) + "): ";
      for (int i = 0; i < type->value_count(); ++i) {
        out += (i == 0 ? "`" : ", `") + type->value(i)->name() + "`";
      }
      return out;
    }
    return std::string("`") + pb::FieldDescriptor::TypeName(field->type()) + "`";
  }

  std::string type_cell(const pb::FieldDescriptor* field) {
    if (field->is_map()) {
      const pb::FieldDescriptor* key = field->message_type()->map_key();
      const pb::FieldDescriptor* value = field->message_type()->map_value();
      const std::string key_name = pb::FieldDescriptor::TypeName(key->type());
      if (value->message_type() == nullptr && value->enum_type() == nullptr) {
        return "`map<" + key_name + ", " + pb::FieldDescriptor::TypeName(value->type()) + ">`";
      }
      return "map from `" + key_name + "` to " + type_name(value);
    }
    std::string out = type_name(field);
    if (field->is_repeated()) out = "repeated " + out;
    if (field->has_optional_keyword()) out = "optional " + out;
    if (const pb::OneofDescriptor* oneof = field->real_containing_oneof()) {
      out += "; one of `" + oneof->name() + "`";
    }
    return out;
  }

  std::string meaning_cell(const pb::FieldDescriptor* field) {
    std::string meaning = comment(field);
    if (const pb::Descriptor* type = field->message_type();
        type != nullptr && is_problem_params(type)) {
      const std::string problem = problem_name(descriptors_.pool(), type);
      meaning += std::string(meaning.empty() ? "" : " ") + "The parameters of the problem `" +
                 problem + "`: [problems.md](problems.md#" + anchor(problem) + ").";
    }
    return markdown_text(meaning, true);
  }

  // A declaration's leading and trailing comments, each joined into one line.
  template <typename D>
  std::string comment(const D* descriptor) {
    pb::SourceLocation location;
    if (!descriptor->GetSourceLocation(&location)) return "";
    std::string trailing = location.trailing_comments;
    if (!trailing.empty()) trailing += continuation(descriptor->file(), location);
    const std::string leading = join_lines(location.leading_comments);
    const std::string after = join_lines(trailing);
    return leading.empty() ? after : after.empty() ? leading : leading + " " + after;
  }

  // A trailing comment that goes on over the next lines, each `//` under the first's, is
  // recorded by protobuf with its first line only: the rest, followed by the scope's `}`,
  // is attached to nothing. The source gives those lines back. A block followed by a
  // declaration is that declaration's leading comment and is left to it.
  std::string continuation(const pb::FileDescriptor* file, const pb::SourceLocation& location) {
    std::vector<std::string>& lines = source_lines(file);
    if (location.end_line < 0 || static_cast<size_t>(location.end_line) >= lines.size()) return "";
    const std::string& declaration = lines[location.end_line];
    const auto column = declaration.find("//", location.end_column);
    if (column == std::string::npos) return "";
    std::string text;
    size_t next = location.end_line + 1;
    for (; next < lines.size(); ++next) {
      const std::string& line = lines[next];
      if (line.find_first_not_of(' ') != column || line.compare(column, 2, "//") != 0) break;
      text += line.substr(column + 2) + "\n";
    }
    if (text.empty() || next >= lines.size()) return "";
    const auto first = lines[next].find_first_not_of(" \t");
    return first != std::string::npos && lines[next][first] == '}' ? text : "";
  }

  std::vector<std::string>& source_lines(const pb::FileDescriptor* file) {
    auto [it, added] = sources_.try_emplace(file->name());
    if (added) {
      std::istringstream text(read_all(kRoot / file->name()));
      for (std::string line; std::getline(text, line);) it->second.push_back(line);
    }
    return it->second;
  }

  const Descriptors& descriptors_;
  std::map<const pb::Descriptor*, std::vector<std::string>> paths_;
  std::set<const pb::Descriptor*> written_;
  std::set<const pb::EnumDescriptor*> written_enums_;
  std::map<std::string, std::vector<std::string>> sources_;
};

std::string generate() {
  const Descriptors descriptors;
  if (descriptors.file() == nullptr) return "";
  return ReferenceWriter(descriptors).page();
}

// The page's table row for a field path, or "" when there is none.
std::string row(const std::string& page, const std::string& path) {
  const auto at = page.find("\n| `" + path + "` |");
  if (at == std::string::npos) return "";
  return page.substr(at + 1, page.find('\n', at + 1) - at - 1);
}

TEST(DocsJobReference, TheDescriptorsCarryTheProtosComments) {
  const Descriptors descriptors;
  ASSERT_NE(descriptors.file(), nullptr) << "cannot read " << EVO_JOB_DESCRIPTORS;
  const pb::Descriptor* budget = descriptors.pool().FindMessageTypeByName("evo.proto.BudgetSpec");
  ASSERT_NE(budget, nullptr);
  pb::SourceLocation location;
  ASSERT_TRUE(budget->FindFieldByName("evaluations")->GetSourceLocation(&location));
  EXPECT_EQ(location.trailing_comments, " total over all demes; 0 = unlimited\n");
}

TEST(DocsJobReference, ThePageIsWhatTheProtoGenerates) {
  const std::string generated = generate();
  ASSERT_FALSE(generated.empty()) << "cannot read " << EVO_JOB_DESCRIPTORS;
  const char* update = std::getenv("EVO_UPDATE_DOCS");
  if (update != nullptr && std::string(update) == "1") {
    std::ofstream(kPage, std::ios::binary) << generated;
  }
  EXPECT_EQ(read_all(kPage), generated)
      << "docs/job-reference.md is stale: run `EVO_UPDATE_DOCS=1 ctest -R DocsJobReference` in "
         "the build folder (or EVO_UPDATE_DOCS=1 build/tests/docs/docs_job_reference_test) and "
         "commit the page";
}

TEST(DocsJobReference, FieldsAppearByPathWithTypeAndComment) {
  const std::string page = generate();
  EXPECT_EQ(row(page, "budget.evaluations"),
            "| `budget.evaluations` | `uint64` | total over all demes; 0 = unlimited |");
  EXPECT_EQ(row(page, "demes.engine.steady_state.in_flight"),
            "| `demes.engine.steady_state.in_flight` | optional `uint32` | "
            "tournaments evaluated at once, >= 1; unset: 1 |");
  EXPECT_EQ(
      row(page, "demes.engine.steady_state"),
      "| `demes.engine.steady_state` | [SteadyStateSpec](#steadystatespec); one of `kind` |  |");
  EXPECT_EQ(row(page, "budget.target_fitness"),
            "| `budget.target_fitness` | optional `double` | Set: stop once the best reaches this "
            "(at or above it; at or below when problem.minimize). |");
  EXPECT_EQ(row(page, "problem.params"),
            "| `problem.params` | `map<string, double>` | The untyped form of parameters: "
            "every built-in problem refuses an entry here with an error naming the typed field "
            "it became (ParamSpec.formerly). |");
  EXPECT_EQ(
      row(page, "dispatch.workers").rfind("| `dispatch.workers` | repeated `string` | If any: ", 0),
      0u);
  // A message reached twice is one section naming both paths.
  EXPECT_NE(
      page.find("## Genome\n\nAt `initial_population.genome` and "
                "`initial_population.population.members`. One individual's genetic material."),
      std::string::npos);
  EXPECT_EQ(row(page, "initial_population.genome.real.values"),
            "| `initial_population.genome.real.values` | repeated `double` |  |");
}

TEST(DocsJobReference, EnumsListTheirValuesWithTheirComments) {
  const std::string page = generate();
  EXPECT_EQ(row(page, "migration.topology"),
            "| `migration.topology` | enum [Topology](#topology): `RING`, `BIDIRECTIONAL_RING`, "
            "`TORUS`, `RANDOM_K`, `FULLY_CONNECTED`, `NO_TOPOLOGY` |  |");
  EXPECT_NE(page.find("### Topology\n\n| value | number | meaning |\n| --- | --- | --- |\n"
                      "| `RING` | 0 | deme i sends to i+1 |\n"
                      "| `BIDIRECTIONAL_RING` | 1 | i sends to i-1 and i+1 |\n"
                      "| `TORUS` | 2 | 2-D grid with wrap-around, 4 neighbours |\n"),
            std::string::npos);
  // A nested enum is named with its message; a trailing comment continued on the next line
  // is whole.
  EXPECT_NE(page.find("### SteadyStateSpec.Variant\n"), std::string::npos);
  EXPECT_NE(page.find("| `TWO_BINARY_TOURNAMENTS` | 1 | Paper III text: 2 binary tournaments, "
                      "winners mate, children replace the 2 losers |"),
            std::string::npos);
  // A leading comment and the value's own trailing one.
  EXPECT_NE(page.find("| `ALIGNED` | 0 | The same two cut points in both parents"),
            std::string::npos);
  EXPECT_EQ(page.find("### ImmigrantReplacement"), page.rfind("### ImmigrantReplacement"));
}

TEST(DocsJobReference, EveryTopLevelFieldAndEveryReachedMessageHasItsPlace) {
  const std::string page = generate();
  const Descriptors descriptors;
  const pb::Descriptor* job = descriptors.pool().FindMessageTypeByName("evo.proto.JobSpec");
  ASSERT_NE(job, nullptr);
  EXPECT_EQ(job->field_count(), 11);
  for (int i = 0; i < job->field_count(); ++i) {
    EXPECT_NE(row(page, job->field(i)->name()), "") << job->field(i)->name();
  }
  // Depth first from JobSpec, in declaration order.
  const std::vector<std::string> first = {
      "## JobSpec",       "## ProblemSpec",        "## ExternalSpec",    "## ExternalGenome",
      "## DemeSpec",      "## EngineSpec",         "## SteadyStateSpec", "## GenerationalSpec",
      "## VariationSpec", "## VectorVariationSpec"};
  size_t at = 0;
  for (const std::string& section : first) {
    const auto found = page.find("\n" + section + "\n", at);
    EXPECT_NE(found, std::string::npos) << section << " missing or out of order";
    if (found != std::string::npos) at = found;
  }
  for (const char* section : {"## MigrationSpec", "## BudgetSpec", "## CheckpointSpec",
                              "## DispatchSpec", "## InitialPopulationSpec", "## SeedDeme",
                              "## ShardingSpec", "## GaitState", "## PolynomialTerm"}) {
    EXPECT_NE(page.find(std::string("\n") + section + "\n"), std::string::npos) << section;
  }
  // Messages no job file reaches, and the problems' parameter messages, have no section.
  for (const char* section : {"## EvalTask", "## GenomeSchema", "## BenchRastriginParams",
                              "## PhysicsParams", "## Any"}) {
    EXPECT_EQ(page.find(std::string("\n") + section), std::string::npos) << section;
  }
  EXPECT_EQ(row(page, "problem.bench_rastrigin"),
            "| `problem.bench_rastrigin` | [BenchRastriginParams](problems.md#benchrastrigin) | "
            "The parameters of the problem `bench.rastrigin`: "
            "[problems.md](problems.md#benchrastrigin). |");
  EXPECT_EQ(row(page, "problem.config").rfind("| `problem.config` | `google.protobuf.Any` | ", 0),
            0u);
}

TEST(DocsJobReference, CommentTextIsEscapedForTheTables) {
  EXPECT_EQ(markdown_text("a | b", true), "a \\| b");
  EXPECT_EQ(markdown_text("a | b", false), "a | b");
  EXPECT_EQ(markdown_text("code[4*i] `x*y` <name>", true), "code[4\\*i] `x*y` &lt;name>");
  EXPECT_EQ(markdown_text("`a|b`", true), "`a\\|b`");
  EXPECT_EQ(join_lines(" first line\n  second\n\n third \n"), "first line second third");
  EXPECT_EQ(anchor("SteadyStateSpec.Variant"), "steadystatespecvariant");
  EXPECT_EQ(anchor("bench.rastrigin"), "benchrastrigin");
  const std::string page = generate();
  EXPECT_NE(page.find("(job \"&lt;name>.s&lt;k>\")"), std::string::npos);
}

}  // namespace
