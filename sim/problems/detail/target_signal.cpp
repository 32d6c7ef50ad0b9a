#include "sim/problems/detail/target_signal.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "algorithms/contracts.hpp"
#include "sim/data_files.hpp"
#include "sim/text_tokens.hpp"

namespace evo::sim::detail {
namespace {

double number(const std::string& word, const std::string& where) {
  const std::optional<double> v = parse_number(word);
  if (!v) throw InvalidInput(where + ": '" + word + "' is not a number");
  return *v;
}

}  // namespace

TargetSignal TargetSignal::parse(const std::string& text, const std::string& source) {
  TargetSignal signal;
  bool have_cycle = false;
  std::vector<double> phases, values;
  DataLines lines(text);
  int line = 0;
  std::vector<std::string> words;
  while (lines.next(line, words)) {
    if (words.empty()) continue;
    const std::string where = source + ":" + std::to_string(line);
    if (words.size() != 2) throw InvalidInput(where + ": expected two words, got " + std::to_string(words.size()));
    if (words[0] == "cycle_seconds") {
      signal.cycle_seconds_ = number(words[1], where);
      if (!(signal.cycle_seconds_ > 0.0)) throw InvalidInput(where + ": cycle_seconds must be > 0");
      have_cycle = true;
      continue;
    }
    const double p = number(words[0], where);
    const double v = number(words[1], where);
    if (p < 0.0 || p > 100.0) throw InvalidInput(where + ": phase " + words[0] + " outside [0, 100]");
    if (!phases.empty() && p <= phases.back()) throw InvalidInput(where + ": phases must increase");
    phases.push_back(p);
    values.push_back(v);
  }
  if (!have_cycle) throw InvalidInput(source + ": no cycle_seconds line");
  // A point at 100% repeats the one at 0% of the next cycle: drop it.
  if (phases.size() >= 2 && phases.back() == 100.0 && phases.front() == 0.0) {
    phases.pop_back();
    values.pop_back();
  }
  if (phases.size() < 3) throw InvalidInput(source + ": fewer than 3 points in the cycle");
  const auto [lo, hi] = std::minmax_element(values.begin(), values.end());
  signal.raw_min_ = *lo;
  signal.raw_max_ = *hi;
  if (!(*hi > *lo)) throw InvalidInput(source + ": the signal is constant");
  for (std::size_t i = 0; i < phases.size(); ++i) {
    signal.phase_.push_back(phases[i] / 100.0);
    signal.value_.push_back(2.0 * (values[i] - signal.raw_min_) / (signal.raw_max_ - signal.raw_min_) - 1.0);
  }
  return signal;
}

TargetSignal TargetSignal::load(const std::string& name) {
  const std::string path = find_data_file(name, "signal file");
  std::ifstream in(path);
  if (!in) throw InvalidInput("signal file '" + path + "' cannot be read");
  std::ostringstream text;
  text << in.rdbuf();
  return parse(text.str(), path);
}

double TargetSignal::at(double t) const {
  double p = t / cycle_seconds_;
  p -= std::floor(p);
  // The segment [phase_[k], phase_[k+1]) holding p; the last one wraps to phase_[0] + 1.
  const auto it = std::upper_bound(phase_.begin(), phase_.end(), p);
  const std::size_t n = phase_.size();
  std::size_t k;
  if (it == phase_.begin()) {
    k = n - 1;  // before the first point: between the last point and the first (wrapped)
    p += 1.0;
  } else {
    k = static_cast<std::size_t>(it - phase_.begin()) - 1;
  }
  const double p0 = phase_[k];
  const double p1 = k + 1 < n ? phase_[k + 1] : phase_[0] + 1.0;
  const double v0 = value_[k];
  const double v1 = value_[(k + 1) % n];
  return v0 + (v1 - v0) * (p - p0) / (p1 - p0);
}

}  // namespace evo::sim::detail
