#pragma once
// Boundary checks of JobSpec fields shared by the engines: the message starts with the
// dotted field path, which the job-file loader maps to a line.

#include <cmath>
#include <sstream>
#include <string>
#include <type_traits>

#include "algorithms/contracts.hpp"

namespace evo::algorithms::detail {

/// Returns `value` if it is a probability; else throws InvalidInput "<path>: v is outside [0, 1]".
inline double checked_probability(double value, const std::string& path) {
  if (!std::isfinite(value) || value < 0.0 || value > 1.0) {
    std::ostringstream message;
    message << path << ": " << value << " is outside [0, 1]";
    throw InvalidInput(message.str());
  }
  return value;
}

/// The range an optional field's set value must lie in: [lo, hi], or (lo, hi] when `open_lo`.
struct Bounds {
  double lo;
  double hi;
  bool open_lo{false};
};

/// An optional field (presence, not "0 = default"): `fallback` when unset (`has` false), else
/// `value`, which must lie within `bounds`; otherwise throws InvalidInput "<path>: v is
/// outside [lo, hi] (leave it unset for <unset>)".
template <class T>
T set_or(bool has, T value, T fallback, Bounds bounds, const std::string& path, const std::string& unset) {
  static_assert(std::is_arithmetic_v<T>);
  if (!has) return fallback;
  const auto v = static_cast<double>(value);
  const bool above = bounds.open_lo ? v > bounds.lo : v >= bounds.lo;
  if (!(std::isfinite(v) && above && v <= bounds.hi)) {
    std::ostringstream message;
    message.precision(15);
    message << path << ": " << value << " is outside " << (bounds.open_lo ? "(" : "[") << bounds.lo << ", "
            << bounds.hi << "] (leave it unset for " << unset << ")";
    throw InvalidInput(message.str());
  }
  return value;
}

}  // namespace evo::algorithms::detail
