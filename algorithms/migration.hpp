#pragma once
// Migration policies (pagmo's s_policy / r_policy split): who leaves a deme and whom an
// immigrant displaces. The topology (algorithms/topology.hpp) says who sends to whom.
//
// Emigrant selection: SELECT_BEST (the k fittest, ties by position), SELECT_RANDOM (k distinct
// members), SELECT_TOURNAMENT (k times the best of `tournament_size` distinct members not yet
// chosen). Replacement: REPLACE_WORST (the least fit, ties by position), REPLACE_RANDOM,
// REPLACE_TOURNAMENT_LOSER (the worst of `tournament_size` distinct candidates not yet
// replaced). Both return distinct positions, so one batch never chooses a member twice.
// Determinism: all randomness comes from the Rng passed in.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "algorithms/rng.hpp"
#include "proto/evo.pb.h"

namespace evo::algorithms {

/// How emigrants are chosen from a deme.
struct SelectionPolicy {
  proto::EmigrantSelection kind{proto::SELECT_BEST};
  std::uint32_t tournament_size{2};  // SELECT_TOURNAMENT only
};

/// How the members that immigrants replace are chosen.
struct ReplacementPolicy {
  proto::ImmigrantReplacement kind{proto::REPLACE_WORST};
  std::uint32_t tournament_size{2};  // REPLACE_TOURNAMENT_LOSER only
};

/// Positions (into `fitness`) of min(k, size) distinct emigrants, in selection order.
std::vector<std::size_t> select_emigrants(const std::vector<double>& fitness, std::size_t k,
                                          const SelectionPolicy& policy, Rng& rng);

/// Positions (into `fitness`) of min(k, size) distinct members to replace, in order.
std::vector<std::size_t> select_replaced(const std::vector<double>& fitness, std::size_t k,
                                         const ReplacementPolicy& policy, Rng& rng);

}  // namespace evo::algorithms
