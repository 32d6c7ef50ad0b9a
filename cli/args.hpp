#pragma once
// A small command-line parser for the evo subcommands: "--name value", "--name=value",
// boolean "--flag", and positional arguments. Unknown options are errors that name them.

#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace evo::cli {

/// The values a numeric option takes: an integer or a finite real number in [lo, hi], or
/// any unsigned 64-bit integer (kUnsigned; lo and hi unused).
struct Range {
  enum Kind { kInteger, kReal, kUnsigned };
  Kind kind{kReal};
  double lo{0.0};
  double hi{0.0};
};

/// Parsed arguments of one subcommand.
class Args {
 public:
  /// Parses `argv[first..argc)`. `with_value` lists options that take a value, `flags` the
  /// boolean ones, `ranges` the values of the numeric ones (for integer(), number(),
  /// unsigned_integer() and check_range()). @throws InvalidInput for an unknown option or a
  /// missing value.
  Args(int argc, char** argv, int first, const std::set<std::string>& with_value,
       const std::set<std::string>& flags, std::map<std::string, Range> ranges = {});

  bool flag(const std::string& name) const { return flags_.count(name) > 0; }
  /// The last value of an option given several times (or its only value).
  std::optional<std::string> value(const std::string& name) const;
  /// Every value of an option, in the order given (e.g. repeated --set).
  std::vector<std::string> values(const std::string& name) const;
  std::string value_or(const std::string& name, const std::string& fallback) const;
  /// An integer option in [lo, hi]. @throws InvalidInput naming the option.
  long integer_or(const std::string& name, long fallback, long lo, long hi) const;
  double number_or(const std::string& name, double fallback, double lo, double hi) const;
  /// A numeric option in the range it was given at construction. @throws InvalidInput
  /// naming the option and its range; std::logic_error if it has no range.
  long integer(const std::string& name, long fallback) const;
  double number(const std::string& name, double fallback) const;
  std::uint64_t unsigned_integer(const std::string& name, std::uint64_t fallback) const;
  /// Checks the value of numeric option `name`, if given, against its range.
  void check_range(const std::string& name) const;
  const std::vector<std::string>& positional() const { return positional_; }

 private:
  std::map<std::string, std::string> values_;
  std::map<std::string, std::vector<std::string>> all_values_;
  std::set<std::string> flags_;
  std::vector<std::string> positional_;
  std::map<std::string, Range> ranges_;

  const Range& range_of(const std::string& name) const;
};

/// Splits "a,b,c" into its non-empty parts.
std::vector<std::string> split_list(const std::string& text);

}  // namespace evo::cli
