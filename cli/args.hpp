#pragma once
// A small command-line parser for the evo subcommands: "--name value", "--name=value",
// boolean "--flag", and positional arguments. Unknown options are errors that name them.

#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace evo::cli {

/// Parsed arguments of one subcommand.
class Args {
 public:
  /// Parses `argv[first..argc)`. `with_value` lists options that take a value, `flags` the
  /// boolean ones. @throws InvalidInput for an unknown option or a missing value.
  Args(int argc, char** argv, int first, const std::set<std::string>& with_value,
       const std::set<std::string>& flags);

  bool flag(const std::string& name) const { return flags_.count(name) > 0; }
  /// The last value of an option given several times (or its only value).
  std::optional<std::string> value(const std::string& name) const;
  /// Every value of an option, in the order given (e.g. repeated --set).
  std::vector<std::string> values(const std::string& name) const;
  std::string value_or(const std::string& name, const std::string& fallback) const;
  /// An integer option in [lo, hi]. @throws InvalidInput naming the option.
  long integer_or(const std::string& name, long fallback, long lo, long hi) const;
  double number_or(const std::string& name, double fallback, double lo, double hi) const;
  const std::vector<std::string>& positional() const { return positional_; }

 private:
  std::map<std::string, std::string> values_;
  std::map<std::string, std::vector<std::string>> all_values_;
  std::set<std::string> flags_;
  std::vector<std::string> positional_;
};

/// Splits "a,b,c" into its non-empty parts.
std::vector<std::string> split_list(const std::string& text);

}  // namespace evo::cli
