#include "algorithms/problem.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <google/protobuf/message.h>

#include "algorithms/contracts.hpp"
#include "algorithms/params.hpp"

namespace evo::algorithms {

std::vector<BatchOutcome> Problem::evaluate_batch(std::span<const BatchItem> items) const {
  std::vector<BatchOutcome> out(items.size());
  for (std::size_t i = 0; i < items.size(); ++i) {
    try {
      out[i].evaluation = evaluate(*items[i].genome, items[i].seed);
    } catch (const std::exception& error) {
      out[i].error = error.what();
    } catch (...) {
      out[i].error = "the problem threw something that is not a std::exception";
    }
  }
  return out;
}

void ProblemRegistry::add(const std::string& name, std::string summary, Factory factory,
                          std::string help) {
  if (name.empty()) throw InvalidInput("a problem needs a name");
  if (!factory) throw InvalidInput("problem " + name + ": no factory");
  if (contains(name)) throw InvalidInput("problem " + name + " is registered twice");
  entries_.emplace(name, Entry{std::move(summary), std::move(factory), std::move(help), {}});
}

void ProblemRegistry::add_typed(const google::protobuf::Descriptor& params, TypedFactory factory) {
  const std::string name = params_problem(params);
  if (name.empty()) {
    throw InvalidInput(params.full_name() + ": no problem_params option names its problem");
  }
  const google::protobuf::Descriptor* descriptor = &params;
  add(name, params_summary(params),
      [descriptor, factory](const proto::ProblemSpec& spec) {
        const auto typed = typed_params(spec, *descriptor);
        return factory(*typed, spec);
      });
  entries_.at(name).params = descriptor;
}

const google::protobuf::Descriptor* ProblemRegistry::params_descriptor(const std::string& name) const {
  const auto it = entries_.find(name);
  return it == entries_.end() ? nullptr : it->second.params;
}

std::string ProblemRegistry::help(const std::string& name) const {
  const auto it = entries_.find(name);
  if (it == entries_.end()) return {};
  if (!it->second.help.empty() || it->second.params == nullptr) return it->second.help;
  const google::protobuf::Descriptor& params = *it->second.params;
  const google::protobuf::FieldDescriptor* field = problem_spec_field(params);
  std::ostringstream out;
  out << "genome: " << params_genome(params) << "\n\njob file:\n  problem {\n    name: \"" << name
      << "\"\n";
  if (field != nullptr) {
    out << "    " << field->name() << " { ... }\n";
  } else {
    out << "    config { [type.googleapis.com/" << params.full_name() << "] { ... } }\n";
  }
  out << "  }\n\nparameters (every one optional unless marked required):\n"
      << describe_params(params, false);
  return out.str();
}

std::string ProblemRegistry::origin(const std::string& name) const {
  const auto it = entries_.find(name);
  return it == entries_.end() ? std::string() : it->second.origin;
}

void ProblemRegistry::merge(const ProblemRegistry& other, const std::string& origin) {
  for (const auto& [name, entry] : other.entries_) {
    const auto it = entries_.find(name);
    if (it == entries_.end()) continue;
    const std::string mine = it->second.origin.empty() ? "built in" : it->second.origin;
    throw InvalidInput("problem " + name + " of " + origin + " is already registered (" + mine +
                       ")");
  }
  for (const auto& [name, entry] : other.entries_) {
    Entry copy = entry;
    copy.origin = origin;
    entries_.emplace(name, std::move(copy));
  }
}

std::unique_ptr<const Problem> ProblemRegistry::make(const proto::ProblemSpec& spec) const {
  const auto it = entries_.find(spec.name());
  if (it == entries_.end()) {
    std::ostringstream known;
    for (const auto& [name, entry] : entries_) known << " " << name;
    throw InvalidInput("problem.name: unknown problem '" + spec.name() + "' (known:" +
                       known.str() + ")");
  }
  if (it->second.params == nullptr) {
    // Typed parameters of another problem are a mistake, not something to ignore.
    const auto* descriptor = proto::ProblemSpec::descriptor();
    for (int i = 0; i < descriptor->field_count(); ++i) {
      const auto* field = descriptor->field(i);
      if (field->message_type() == nullptr || field->is_map()) continue;
      const std::string owner = params_problem(*field->message_type());
      if (!owner.empty() && owner != spec.name() && spec.GetReflection()->HasField(spec, field)) {
        throw InvalidInput("problem." + field->name() + ": the parameters of problem " + owner +
                           ", not of " + spec.name());
      }
    }
    if (spec.has_config()) {
      throw InvalidInput("problem.config: problem " + spec.name() + " takes no typed parameters");
    }
  }
  return it->second.factory(spec);
}

std::vector<std::pair<std::string, std::string>> ProblemRegistry::list() const {
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& [name, entry] : entries_) out.emplace_back(name, entry.summary);
  return out;
}

const google::protobuf::FieldDescriptor* problem_spec_field(
    const google::protobuf::Descriptor& params) {
  const auto* descriptor = proto::ProblemSpec::descriptor();
  for (int i = 0; i < descriptor->field_count(); ++i) {
    if (descriptor->field(i)->message_type() == &params) return descriptor->field(i);
  }
  return nullptr;
}

std::unique_ptr<google::protobuf::Message> typed_params(const proto::ProblemSpec& spec,
                                                        const google::protobuf::Descriptor& params) {
  const google::protobuf::Message* prototype =
      google::protobuf::MessageFactory::generated_factory()->GetPrototype(&params);
  EVO_DEMAND(prototype != nullptr);
  std::unique_ptr<google::protobuf::Message> out(prototype->New());
  const auto* descriptor = proto::ProblemSpec::descriptor();
  const auto* reflection = spec.GetReflection();
  const google::protobuf::FieldDescriptor* own = problem_spec_field(params);
  const std::string path = "problem." + (own != nullptr ? own->name() : std::string("config"));
  if (!spec.params().empty() || !spec.options().empty()) {
    // The first key in name order (a protobuf map's own order is unspecified).
    const auto first_key = [](const auto& map) {
      std::string key;
      for (const auto& entry : map) {
        if (key.empty() || entry.first < key) key = entry.first;
      }
      return key;
    };
    const std::string key = !spec.params().empty() ? first_key(spec.params()) : first_key(spec.options());
    const std::string now = find_param(params, key);
    throw InvalidInput(std::string("problem.") + (spec.params().empty() ? "options" : "params") +
                       "[\"" + key + "\"]: problem " + spec.name() +
                       " takes typed parameters: write them in " + path + " { ... }" +
                       (now.empty() ? "" : "; this one is now " + path + "." + now) +
                       " (`evo problems " + spec.name() + "` lists them)");
  }
  // Another problem's parameters, or typed parameters for an untyped problem, are errors.
  for (int i = 0; i < descriptor->field_count(); ++i) {
    const auto* field = descriptor->field(i);
    if (field->message_type() == nullptr || field == own || field->is_map()) continue;
    if (field->name() == "config" && own == nullptr) continue;
    if (reflection->HasField(spec, field)) {
      throw InvalidInput("problem." + field->name() + ": not a parameter of problem " +
                         spec.name() + " (its parameters go in " + path + ")");
    }
  }
  if (own != nullptr) {
    if (reflection->HasField(spec, own)) out->CopyFrom(reflection->GetMessage(spec, own));
  } else if (spec.has_config()) {
    const std::string& url = spec.config().type_url();
    const std::string type = url.substr(url.rfind('/') + 1);
    if (type != params.full_name()) {
      throw InvalidInput("problem.config: holds " + type + ", problem " + spec.name() +
                         " takes " + params.full_name());
    }
    if (!out->ParseFromString(spec.config().value())) {
      throw InvalidInput("problem.config: not a valid " + params.full_name());
    }
  }
  complete_params(*out, path);
  return out;
}

}  // namespace evo::algorithms
