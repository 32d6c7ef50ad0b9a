#include "algorithms/migration.hpp"

#include <algorithm>
#include <numeric>

namespace evo::algorithms {
namespace {

// Positions sorted by fitness, the better (`best_first`) or worse first; ties by position.
std::vector<std::size_t> ranked(const std::vector<double>& fitness, bool best_first) {
  std::vector<std::size_t> order(fitness.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return best_first ? fitness[a] > fitness[b] : fitness[a] < fitness[b];
  });
  return order;
}

// k distinct positions of `available` drawn uniformly (partial Fisher-Yates); `available` is
// reordered so that the chosen ones come first.
std::vector<std::size_t> draw_distinct(std::vector<std::size_t>& available, std::size_t k,
                                       Rng& rng) {
  k = std::min(k, available.size());
  for (std::size_t i = 0; i < k; ++i) {
    const std::size_t j = i + static_cast<std::size_t>(rng.below(available.size() - i));
    std::swap(available[i], available[j]);
  }
  return {available.begin(), available.begin() + static_cast<std::ptrdiff_t>(k)};
}

// k times: the best (`pick_best`) or worst of `size` distinct members not chosen yet.
std::vector<std::size_t> by_tournaments(const std::vector<double>& fitness, std::size_t k,
                                        std::uint32_t size, bool pick_best, Rng& rng) {
  std::vector<std::size_t> remaining(fitness.size());
  std::iota(remaining.begin(), remaining.end(), std::size_t{0});
  std::vector<std::size_t> chosen;
  k = std::min(k, fitness.size());
  for (std::size_t round = 0; round < k; ++round) {
    const std::vector<std::size_t> entrants =
        draw_distinct(remaining, std::max<std::uint32_t>(size, 1), rng);
    std::size_t winner = 0;  // index into `remaining` (entrants sit at its front)
    for (std::size_t e = 1; e < entrants.size(); ++e) {
      const bool better = pick_best ? fitness[entrants[e]] > fitness[entrants[winner]]
                                    : fitness[entrants[e]] < fitness[entrants[winner]];
      if (better) winner = e;
    }
    chosen.push_back(remaining[winner]);
    remaining.erase(remaining.begin() + static_cast<std::ptrdiff_t>(winner));
  }
  return chosen;
}

}  // namespace

std::vector<std::size_t> select_emigrants(const std::vector<double>& fitness, std::size_t k,
                                          const SelectionPolicy& policy, Rng& rng) {
  k = std::min(k, fitness.size());
  switch (policy.kind) {
    case proto::SELECT_RANDOM: {
      std::vector<std::size_t> all(fitness.size());
      std::iota(all.begin(), all.end(), std::size_t{0});
      return draw_distinct(all, k, rng);
    }
    case proto::SELECT_TOURNAMENT:
      return by_tournaments(fitness, k, policy.tournament_size, true, rng);
    default: {  // SELECT_BEST
      std::vector<std::size_t> order = ranked(fitness, true);
      order.resize(k);
      return order;
    }
  }
}

std::vector<std::size_t> select_replaced(const std::vector<double>& fitness, std::size_t k,
                                         const ReplacementPolicy& policy, Rng& rng) {
  k = std::min(k, fitness.size());
  switch (policy.kind) {
    case proto::REPLACE_RANDOM: {
      std::vector<std::size_t> all(fitness.size());
      std::iota(all.begin(), all.end(), std::size_t{0});
      return draw_distinct(all, k, rng);
    }
    case proto::REPLACE_TOURNAMENT_LOSER:
      return by_tournaments(fitness, k, policy.tournament_size, false, rng);
    default: {  // REPLACE_WORST
      std::vector<std::size_t> order = ranked(fitness, false);
      order.resize(k);
      return order;
    }
  }
}

}  // namespace evo::algorithms
