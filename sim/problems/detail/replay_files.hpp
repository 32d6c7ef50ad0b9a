#pragma once
// The files every problem's write_replay writes: <stem>.csv, <stem>.svg (written by the
// caller's functions) and <stem>.json with the fitness and the measures.

#include <filesystem>
#include <functional>
#include <ostream>
#include <string>

#include "algorithms/problem.hpp"

namespace evo::sim::detail {

/// Creates `out_dir` and writes `out_dir/<stem>.<ext>` with `write`, then the JSON
/// {"problem", "seed", "fitness", "measures"} as `out_dir/<stem>.json`.
/// @throws std::runtime_error naming a file that cannot be written.
void write_replay_files(const std::filesystem::path& out_dir, const std::string& stem,
                        const std::string& problem, std::uint64_t seed,
                        const algorithms::Evaluation& evaluation,
                        const std::function<void(std::ostream&)>& write_csv,
                        const std::function<void(std::ostream&)>& write_svg);

/// A double as JSON: round-trips exactly; non-finite values as null.
std::string json_number(double value);

}  // namespace evo::sim::detail
