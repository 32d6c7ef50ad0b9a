#pragma once
// Whitespace tokens of one line of a text data file (arenas, robot models), and the one
// number parser that every text field of a job, model or data file goes through.

#include <algorithm>
#include <charconv>
#include <cmath>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace evo::sim {

/// `text` read whole as a finite decimal number ("1.5", "-2e3"), or nothing: empty text,
/// anything left over ("1.5abc", "1 "), a leading '+' or space, inf and nan all give nothing,
/// so that a typo in a field is an error and never a silently shortened number.
inline std::optional<double> parse_number(std::string_view text) {
  double value = 0.0;
  const char* end = text.data() + text.size();
  const auto [ptr, error] = std::from_chars(text.data(), end, value);
  if (text.empty() || error != std::errc() || ptr != end || !std::isfinite(value)) return std::nullopt;
  return value;
}

/// The words of `line`, split on spaces, tabs and carriage returns.
inline std::vector<std::string> split_words(std::string_view line) {
  std::vector<std::string> tokens;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    std::size_t j = i;
    while (j < line.size() && line[j] != ' ' && line[j] != '\t' && line[j] != '\r') ++j;
    if (j > i) tokens.emplace_back(line.substr(i, j - i));
    i = j;
  }
  return tokens;
}

/// The parts of `text` between `separator`s, empty ones included ("a,,b" has 3, "" has 1:
/// the empty string).
inline std::vector<std::string> split_on(std::string_view text, char separator) {
  std::vector<std::string> parts;
  std::size_t begin = 0;
  for (;;) {
    const std::size_t end = std::min(text.find(separator, begin), text.size());
    parts.emplace_back(text.substr(begin, end - begin));
    if (end == text.size()) return parts;
    begin = end + 1;
  }
}

/// The lines of a text data file in order, each as its words with any `#` comment removed
/// (blank and comment-only lines give no words). Line numbers start at 1.
class DataLines {
 public:
  explicit DataLines(std::string_view text) : text_(text) {}
  /// The next line: its number and words. False after the last line.
  bool next(int& line_number, std::vector<std::string>& words) {
    if (position_ > text_.size()) return false;
    const std::size_t end = std::min(text_.find('\n', position_), text_.size());
    std::string_view raw = text_.substr(position_, end - position_);
    position_ = end + 1;
    if (const std::size_t hash = raw.find('#'); hash != std::string_view::npos) raw = raw.substr(0, hash);
    line_number = ++line_number_;
    words = split_words(raw);
    return true;
  }

 private:
  std::string_view text_;
  std::size_t position_{0};
  int line_number_{0};
};

}  // namespace evo::sim
