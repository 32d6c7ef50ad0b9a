#pragma once
// Whitespace tokens of one line of a text data file (arenas, robot models).

#include <algorithm>
#include <string>
#include <string_view>
#include <vector>

namespace evo::sim {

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
