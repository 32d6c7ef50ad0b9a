#include "algorithms/cpg/analysis.hpp"

#include <algorithm>
#include <cmath>

#include "algorithms/contracts.hpp"

namespace evo::algorithms::cpg {

Trace simulate_output(const CpgNetwork& network, double step, double duration,
                      double sample_every) {
  EVO_DEMAND(step > 0.0 && sample_every >= step && duration >= 0.0);
  const long steps_per_sample = std::max(1L, std::lround(sample_every / step));
  const long samples = std::lround(duration / (static_cast<double>(steps_per_sample) * step));
  Trace trace;
  trace.sample_every = static_cast<double>(steps_per_sample) * step;
  trace.samples.reserve(static_cast<std::size_t>(samples));
  Rk4Integrator rk4(network, step);
  for (long s = 0; s < samples; ++s) {
    for (long k = 0; k < steps_per_sample; ++k) {
      if (!rk4.step()) {
        trace.diverged = true;
        trace.diverged_at = rk4.time();
        return trace;
      }
    }
    trace.samples.push_back(rk4.output());
  }
  return trace;
}

double peak_to_peak(const std::vector<double>& samples, std::size_t first) {
  if (first >= samples.size()) return 0.0;
  const auto [lo, hi] = std::minmax_element(samples.begin() + static_cast<long>(first), samples.end());
  return *hi - *lo;
}

double mean_period(const std::vector<double>& samples, double sample_every, std::size_t first) {
  if (first + 2 > samples.size()) return 0.0;
  const auto [lo, hi] = std::minmax_element(samples.begin() + static_cast<long>(first), samples.end());
  const double mid = 0.5 * (*lo + *hi);
  if (!(*hi > *lo)) return 0.0;
  double first_crossing = -1.0;
  double last_crossing = -1.0;
  int crossings = 0;
  for (std::size_t i = first + 1; i < samples.size(); ++i) {
    const double a = samples[i - 1];
    const double b = samples[i];
    if (a < mid && b >= mid) {
      const double t = (static_cast<double>(i - 1) + (mid - a) / (b - a)) * sample_every;
      if (crossings == 0) first_crossing = t;
      last_crossing = t;
      ++crossings;
    }
  }
  if (crossings < 2) return 0.0;
  return (last_crossing - first_crossing) / (crossings - 1);
}

}  // namespace evo::algorithms::cpg
