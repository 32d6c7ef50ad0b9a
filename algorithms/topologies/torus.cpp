#include "algorithms/topologies/torus.hpp"

#include <algorithm>

#include "algorithms/contracts.hpp"

namespace evo::algorithms {

TorusTopology::TorusTopology(std::uint32_t deme_count, std::uint32_t rows) : Topology(deme_count) {
  EVO_DEMAND(deme_count > 0);
  if (rows == 0) {
    rows = 1;
    for (std::uint32_t r = 1; std::uint64_t{r} * r <= deme_count; ++r) {
      if (deme_count % r == 0) rows = r;
    }
  } else if (deme_count % rows != 0) {
    throw InvalidInput("migration.torus_rows: " + std::to_string(rows) +
                       " does not divide demes.count " + std::to_string(deme_count));
  }
  rows_ = rows;
  cols_ = deme_count / rows;
}

std::vector<std::uint32_t> TorusTopology::targets(std::uint32_t from, Rng& /*rng*/) const {
  EVO_DEMAND(from < deme_count());
  const std::uint32_t row = from / cols_;
  const std::uint32_t col = from % cols_;
  const std::uint32_t candidates[4] = {
      ((row + rows_ - 1) % rows_) * cols_ + col,  // up
      ((row + 1) % rows_) * cols_ + col,          // down
      row * cols_ + (col + cols_ - 1) % cols_,    // left
      row * cols_ + (col + 1) % cols_,            // right
  };
  std::vector<std::uint32_t> out;
  for (const std::uint32_t deme : candidates) {
    if (deme != from && std::find(out.begin(), out.end(), deme) == out.end()) out.push_back(deme);
  }
  return out;
}

}  // namespace evo::algorithms
