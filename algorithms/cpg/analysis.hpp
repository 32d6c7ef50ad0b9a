#pragma once
// Measurements on CPG output signals: simulation of a network's output, peak-to-peak
// amplitude (the pilot study's oscillation test) and the period between upward crossings.

#include <cstddef>
#include <vector>

#include "algorithms/cpg/models.hpp"

namespace evo::algorithms::cpg {

/// A sampled output signal and whether the integration diverged (NaN/inf/huge state).
struct Trace {
  std::vector<double> samples;  // output at t = sample_every, 2 sample_every, ...
  double sample_every{0.0};
  bool diverged{false};
  double diverged_at{0.0};  // time of divergence, if diverged
};

/// Integrates `network` from its initial state with RK4 of step `step` for `duration`
/// seconds and samples its output every `sample_every` seconds (rounded to whole steps).
/// Stops at divergence. @pre step > 0, sample_every >= step, duration >= 0.
Trace simulate_output(const CpgNetwork& network, double step, double duration,
                      double sample_every);

/// max − min of samples[first, end); 0 for an empty range.
double peak_to_peak(const std::vector<double>& samples, std::size_t first = 0);

/// The mean time between upward crossings of the signal's mid level (halfway between min and
/// max) in samples[first, end), given the sampling interval; 0 if fewer than two crossings.
/// Crossing times are interpolated linearly between samples.
double mean_period(const std::vector<double>& samples, double sample_every, std::size_t first = 0);

}  // namespace evo::algorithms::cpg
