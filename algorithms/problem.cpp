#include "algorithms/problem.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "algorithms/contracts.hpp"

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

std::string ProblemRegistry::help(const std::string& name) const {
  const auto it = entries_.find(name);
  return it == entries_.end() ? std::string() : it->second.help;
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
  return it->second.factory(spec);
}

std::vector<std::pair<std::string, std::string>> ProblemRegistry::list() const {
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& [name, entry] : entries_) out.emplace_back(name, entry.summary);
  return out;
}

double param_or(const proto::ProblemSpec& spec, const std::string& key, double fallback,
                double lo, double hi) {
  const auto it = spec.params().find(key);
  if (it == spec.params().end()) return fallback;
  const double value = it->second;
  if (!std::isfinite(value) || value < lo || value > hi) {
    std::ostringstream msg;
    msg << "problem.params[\"" << key << "\"]: " << value << " is outside [" << lo << ", " << hi
        << "] for problem " << spec.name();
    throw InvalidInput(msg.str());
  }
  return value;
}

void reject_unknown_params(const proto::ProblemSpec& spec,
                           const std::vector<std::string>& known) {
  auto check = [&](const std::string& key, const char* field) {
    if (std::find(known.begin(), known.end(), key) == known.end()) {
      std::string list;
      for (const auto& k : known) list += " " + k;
      throw InvalidInput(std::string("problem.") + field + "[\"" + key +
                         "\"]: unknown parameter for problem " + spec.name() +
                         " (known:" + list + ")");
    }
  };
  for (const auto& [key, value] : spec.params()) check(key, "params");
  for (const auto& [key, value] : spec.options()) check(key, "options");
}

}  // namespace evo::algorithms
