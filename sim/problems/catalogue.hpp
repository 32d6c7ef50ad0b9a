#pragma once
// The problem catalogue: every problem of a registry with its summary, genome and parameters,
// as `evo problems --markdown` prints it and docs/problems.md holds it (a test keeps the page
// equal to what the built-in registry prints).

#include <string>

#include "algorithms/problem.hpp"

namespace evo::sim {

/// A markdown page of every problem of `registry`, by name.
std::string problems_markdown(const algorithms::ProblemRegistry& registry);

}  // namespace evo::sim
