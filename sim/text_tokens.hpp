#pragma once
// Whitespace tokens of one line of a text data file (arenas, robot models).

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

}  // namespace evo::sim
