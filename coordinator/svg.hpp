#pragma once
// Small helpers shared by the run folder's plots and HTML report: reading the run folder's
// CSV files and writing SVG/HTML text.

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

namespace evo::coordinator::svg {

/// Splits one CSV line on commas (the run folder's files never quote).
inline std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> parts;
  std::stringstream stream(line);
  std::string part;
  while (std::getline(stream, part, ',')) parts.push_back(part);
  return parts;
}

/// The number in `text`, NaN if there is none.
inline double number(const std::string& text) {
  try {
    return std::stod(text);
  } catch (const std::exception&) {
    return std::numeric_limits<double>::quiet_NaN();
  }
}

/// Text made safe for SVG and HTML element content and attribute values.
inline std::string escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else if (c == '&') out += "&amp;";
    else if (c == '"') out += "&quot;";
    else out += c;
  }
  return out;
}

/// Axis labels: four significant digits, so they fit the margin.
inline std::string label(double value) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", value);
  return buf;
}

/// Series colours (the matplotlib "tab10" order).
inline const char* colour(int index) {
  static const char* const kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd",
                                         "#ff7f0e", "#8c564b", "#e377c2", "#17becf"};
  return kColours[index % 8];
}

/// Replaces `path` with `text` through a temporary and a rename, so that a reader never sees
/// half a file. False if it could not be written.
inline bool replace_file(const std::filesystem::path& path, const std::string& text) {
  const auto tmp = std::filesystem::path(path.string() + ".tmp");
  {
    std::ofstream out(tmp);
    out << text;
    if (!out) return false;
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  return !ec;
}

}  // namespace evo::coordinator::svg
