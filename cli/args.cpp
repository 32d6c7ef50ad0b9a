#include "cli/args.hpp"

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

#include "algorithms/contracts.hpp"
#include "sim/text_tokens.hpp"

namespace evo::cli {

Args::Args(int argc, char** argv, int first, const std::set<std::string>& with_value,
           const std::set<std::string>& flags, std::map<std::string, Range> ranges)
    : ranges_(std::move(ranges)) {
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
      throw InvalidInput("unknown option --" + name.substr(0, 64));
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
    throw InvalidInput("--" + name + ": '" + text->substr(0, 64) + "' is not an integer in [" +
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
    std::ostringstream range;  // "[0.1, 30]", not "[0.100000, 30.000000]"
    range << "[" << lo << ", " << hi << "]";
    throw InvalidInput("--" + name + ": '" + text->substr(0, 64) + "' is not a number in " +
                       range.str());
  }
  return v;
}

const Range& Args::range_of(const std::string& name) const {
  const auto it = ranges_.find(name);
  if (it == ranges_.end()) throw std::logic_error("--" + name + " has no range");
  return it->second;
}

long Args::integer(const std::string& name, long fallback) const {
  const Range& range = range_of(name);
  return integer_or(name, fallback, static_cast<long>(range.lo), static_cast<long>(range.hi));
}

double Args::number(const std::string& name, double fallback) const {
  const Range& range = range_of(name);
  return number_or(name, fallback, range.lo, range.hi);
}

std::uint64_t Args::unsigned_integer(const std::string& name, std::uint64_t fallback) const {
  const auto text = value(name);
  if (!text) return fallback;
  std::uint64_t v = 0;
  const char* end = text->data() + text->size();
  const auto [ptr, error] = std::from_chars(text->data(), end, v);
  if (text->empty() || error != std::errc() || ptr != end) {
    throw InvalidInput("--" + name + ": '" + text->substr(0, 64) +
                       "' is not a non-negative integer (0 to 18446744073709551615)");
  }
  return v;
}

void Args::check_range(const std::string& name) const {
  switch (range_of(name).kind) {
    case Range::kInteger: (void)integer(name, 0); break;
    case Range::kReal: (void)number(name, 0.0); break;
    case Range::kUnsigned: (void)unsigned_integer(name, 0); break;
  }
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
