#pragma once
// Boundary checks of JobSpec fields shared by the engines: the message starts with the
// dotted field path, which the job-file loader maps to a line.

#include <cmath>
#include <sstream>
#include <string>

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

}  // namespace evo::algorithms::detail
