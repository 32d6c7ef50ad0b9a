#pragma once
// Target signals of the pilot study (thesis §5.4.2): one cycle of a periodic signal read
// from a text file under examples/cpg/signals/:
//   # comments (the source of the data)
//   cycle_seconds 1.0        # duration of one cycle
//   0   30.0                 # phase in percent of the cycle (0..100, increasing), value
//   5   29.1
//   ...
// The values are normalised to [-1, 1] (min -> -1, max -> 1) and interpolated linearly and
// periodically.

#include <string>
#include <vector>

namespace evo::sim::detail {

/// One cycle of a periodic target signal, normalised to [-1, 1].
class TargetSignal {
 public:
  /// Parses `text` (see the file comment); `source` names the file in errors (FILE:LINE).
  /// @throws InvalidInput for a missing cycle_seconds, fewer than 3 points, phases outside
  /// [0, 100] or not increasing, or a constant signal.
  static TargetSignal parse(const std::string& text, const std::string& source);
  /// Finds (find_data_file) and parses the file `name`. @throws InvalidInput.
  static TargetSignal load(const std::string& name);

  double cycle_seconds() const { return cycle_seconds_; }
  /// The normalised value at time `t` (periodic with cycle_seconds()).
  double at(double t) const;
  /// The raw (unnormalised) range of the file's values.
  double raw_min() const { return raw_min_; }
  double raw_max() const { return raw_max_; }

 private:
  double cycle_seconds_{1.0};
  std::vector<double> phase_;  // in [0, 1)
  std::vector<double> value_;  // normalised
  double raw_min_{0.0}, raw_max_{0.0};
};

}  // namespace evo::sim::detail
