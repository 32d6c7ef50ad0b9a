#pragma once
// Torus: the demes on a rows x cols grid with wrap-around; each sends to its 4 neighbours
// (up, down, left, right, without repeats or itself when a side is shorter than 3).
// Deme d sits at row d / cols, column d % cols.

#include <cstdint>
#include <string>
#include <vector>

#include "algorithms/topology.hpp"

namespace evo::algorithms {

/// A 2-D wrap-around grid of demes; see the file comment.
class TorusTopology final : public Topology {
 public:
  /// The registered name.
  static constexpr const char* kName = "torus";

  /// `rows` = 0 picks the most square factorisation (the largest divisor <= sqrt(count)).
  /// @throws InvalidInput ("migration.torus_rows: ...") if rows does not divide deme_count.
  TorusTopology(std::uint32_t deme_count, std::uint32_t rows);
  std::string name() const override { return kName; }
  std::vector<std::uint32_t> targets(std::uint32_t from, Rng& rng) const override;

  std::uint32_t rows() const { return rows_; }
  std::uint32_t cols() const { return cols_; }

 private:
  std::uint32_t rows_{1};
  std::uint32_t cols_{1};
};

}  // namespace evo::algorithms
