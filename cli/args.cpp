#include "cli/args.hpp"

#include <cmath>
#include <cstdlib>

#include "algorithms/contracts.hpp"
#include "sim/text_tokens.hpp"

namespace evo::cli {

Args::Args(int argc, char** argv, int first, const std::set<std::string>& with_value,
           const std::set<std::string>& flags) {
  for (int i = first; i < argc; ++i) {
    std::string arg = argv[i];
    if (arg.rfind("--", 0) != 0 || arg == "--") {
      positional_.push_back(arg);
      continue;
    }
    std::string name = arg.substr(2);
    std::optional<std::string> inline_value;
    if (const auto eq = name.find('='); eq != std::string::npos) {
      inline_value = name.substr(eq + 1);
      name = name.substr(0, eq);
    }
    if (flags.count(name)) {
      if (inline_value) throw InvalidInput("--" + name + " takes no value");
      flags_.insert(name);
    } else if (with_value.count(name)) {
      if (inline_value) {
        values_[name] = *inline_value;
      } else if (i + 1 < argc) {
        values_[name] = argv[++i];
      } else {
        throw InvalidInput("--" + name + " needs a value");
      }
      all_values_[name].push_back(values_[name]);
    } else {
      throw InvalidInput("unknown option --" + name);
    }
  }
}

std::vector<std::string> Args::values(const std::string& name) const {
  const auto it = all_values_.find(name);
  return it == all_values_.end() ? std::vector<std::string>{} : it->second;
}

std::optional<std::string> Args::value(const std::string& name) const {
  const auto it = values_.find(name);
  if (it == values_.end()) return std::nullopt;
  return it->second;
}

std::string Args::value_or(const std::string& name, const std::string& fallback) const {
  return value(name).value_or(fallback);
}

long Args::integer_or(const std::string& name, long fallback, long lo, long hi) const {
  const auto text = value(name);
  if (!text) return fallback;
  char* end = nullptr;
  const long v = std::strtol(text->c_str(), &end, 10);
  if (text->empty() || *end != '\0' || v < lo || v > hi) {
    throw InvalidInput("--" + name + ": '" + *text + "' is not an integer in [" +
                       std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
  return v;
}

double Args::number_or(const std::string& name, double fallback, double lo, double hi) const {
  const auto text = value(name);
  if (!text) return fallback;
  const std::optional<double> number = sim::parse_number(*text);
  const double v = number.value_or(0.0);
  if (!number || v < lo || v > hi) {
    throw InvalidInput("--" + name + ": '" + *text + "' is not a number in [" +
                       std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
  return v;
}

std::vector<std::string> split_list(const std::string& text) {
  std::vector<std::string> out;
  std::string part;
  for (char c : text) {
    if (c == ',') {
      if (!part.empty()) out.push_back(part);
      part.clear();
    } else {
      part += c;
    }
  }
  if (!part.empty()) out.push_back(part);
  return out;
}

}  // namespace evo::cli
