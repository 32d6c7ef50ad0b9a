#include "algorithms/engines/steady_state.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <utility>

#include "algorithms/contracts.hpp"
#include "algorithms/detail/checks.hpp"
#include "algorithms/detail/heritage.hpp"
#include "algorithms/detail/rng_state.hpp"

namespace evo::algorithms {
namespace {

constexpr const char* kSpecPath = "demes.engine.steady_state.";

double checked_probability(double value, const char* field) {
  return detail::checked_probability(value, std::string(kSpecPath) + field);
}

}  // namespace

SteadyStateEngine::SteadyStateEngine(const proto::DemeSpec& spec,
                                     std::shared_ptr<const Representation> representation,
                                     std::uint64_t seed)
    : representation_(std::move(representation)), rng_(seed) {
  EVO_DEMAND(representation_ != nullptr);
  const proto::SteadyStateSpec& engine = spec.engine().steady_state();
  if (spec.size() < kMinimumSize) {
    throw InvalidInput("demes.size: " + std::to_string(spec.size()) + " is below " +
                       std::to_string(kMinimumSize) + ", the minimum for steady_state");
  }
  if (!proto::SteadyStateSpec::Variant_IsValid(engine.variant())) {
    throw InvalidInput(std::string(kSpecPath) + "variant: unknown value " +
                       std::to_string(engine.variant()));
  }
  variant_ = engine.variant();
  in_flight_ = engine.has_in_flight() ? engine.in_flight() : 1;
  if (in_flight_ == 0) throw InvalidInput(std::string(kSpecPath) + "in_flight: 0: at least 1 (unset: 1)");
  if (static_cast<std::uint64_t>(in_flight_) * kMinimumSize > spec.size()) {
    throw InvalidInput(std::string(kSpecPath) + "in_flight: " + std::to_string(in_flight_) +
                       " tournaments need " + std::to_string(std::uint64_t{in_flight_} * 4) +
                       " members, demes.size is " + std::to_string(spec.size()));
  }
  crossover_probability_ =
      checked_probability(engine.crossover_probability(), "crossover_probability");
  mutation_probability_ =
      checked_probability(engine.mutation_probability(), "mutation_probability");
  heritage_ = detail::checked_heritage(spec.heritage());

  members_.resize(spec.size());
  for (std::size_t i = 0; i < members_.size(); ++i) {
    members_[i].genome = representation_->initial_genome(i, rng_);
  }
  evaluated_.assign(members_.size(), 0);
  locked_.assign(members_.size(), 0);
  next_id_ = members_.size() + 1;  // ids 1..size are the initial members
}

std::vector<const Individual*> SteadyStateEngine::population() const {
  std::vector<const Individual*> out;
  out.reserve(members_.size());
  for (std::size_t i = 0; i < members_.size(); ++i) {
    if (evaluated_[i]) out.push_back(&members_[i]);
  }
  return out;
}

std::vector<Individual*> SteadyStateEngine::replaceable() {
  std::vector<Individual*> out;
  out.reserve(members_.size());
  for (std::size_t i = 0; i < members_.size(); ++i) {
    if (evaluated_[i] && !locked_[i]) out.push_back(&members_[i]);
  }
  return out;
}

std::vector<EvalRequest> SteadyStateEngine::do_ask(std::size_t n) {
  std::vector<EvalRequest> out;
  while (out.size() < n && init_asked_ < members_.size()) {
    out.push_back({init_asked_ + 1, members_[init_asked_].genome});
    ++init_asked_;
    ++pending_;
  }
  if (!initialised()) return out;
  // Children of started tournaments that ask(1) could not hand out yet come first.
  for (Tournament& tournament : tournaments_) {
    for (std::size_t c = 0; c < 2 && out.size() < n; ++c) {
      if (!tournament.handed[c]) {
        tournament.handed[c] = true;
        out.push_back({tournament.ids[c], tournament.children[c]});
        ++pending_;
      }
    }
  }
  while (out.size() < n && tournaments_.size() < in_flight_) {
    start_tournament();
    Tournament& tournament = tournaments_.back();
    for (std::size_t c = 0; c < 2 && out.size() < n; ++c) {
      tournament.handed[c] = true;
      out.push_back({tournament.ids[c], tournament.children[c]});
      ++pending_;
    }
  }
  return out;
}

std::uint32_t SteadyStateEngine::draw_unlocked() {
  // Rejection sampling: in_flight * 4 <= size keeps at least 4 members free, and drawing
  // needs no extra state to snapshot.
  for (;;) {
    const auto position = static_cast<std::uint32_t>(rng_.below(members_.size()));
    if (!locked_[position]) {
      locked_[position] = 1;
      return position;
    }
  }
}

void SteadyStateEngine::start_tournament() {
  Tournament tournament;
  std::array<std::uint32_t, 4> drawn{};
  for (std::uint32_t& position : drawn) position = draw_unlocked();
  const auto fitness = [&](std::uint32_t position) { return members_[position].fitness; };
  if (variant_ == proto::SteadyStateSpec::TWO_BINARY_TOURNAMENTS) {
    const bool first_wins = fitness(drawn[0]) >= fitness(drawn[1]);
    const bool second_wins = fitness(drawn[2]) >= fitness(drawn[3]);
    tournament.members = {first_wins ? drawn[0] : drawn[1], second_wins ? drawn[2] : drawn[3],
                          first_wins ? drawn[1] : drawn[0], second_wins ? drawn[3] : drawn[2]};
  } else {
    std::stable_sort(drawn.begin(), drawn.end(), [&](std::uint32_t a, std::uint32_t b) {
      return fitness(a) > fitness(b);
    });
    tournament.members = drawn;
  }
  const proto::Genome& first = members_[tournament.members[0]].genome;
  const proto::Genome& second = members_[tournament.members[1]].genome;
  if (rng_.bernoulli(crossover_probability_)) {
    auto children = representation_->crossover(first, second, rng_);
    tournament.children = {std::move(children.first), std::move(children.second)};
  } else {
    tournament.children = {first, second};
    tournament.without_crossover = true;
  }
  for (std::size_t c = 0; c < 2; ++c) {
    if (rng_.bernoulli(mutation_probability_)) {
      representation_->mutate(tournament.children[c], rng_);
    }
    tournament.ids[c] = next_id_++;
  }
  tournaments_.push_back(std::move(tournament));
}

bool SteadyStateEngine::do_tell(std::uint64_t id, double fitness) {
  if (id >= 1 && id <= members_.size()) {
    const std::size_t position = id - 1;
    if (position >= init_asked_ || evaluated_[position]) return false;
    detail::tell_heritage(members_[position], fitness);
    evaluated_[position] = 1;
    ++init_told_;
    ++evaluations_;
    --pending_;
    return true;
  }
  for (auto it = tournaments_.begin(); it != tournaments_.end(); ++it) {
    for (std::size_t c = 0; c < 2; ++c) {
      if (it->ids[c] != id) continue;
      if (!it->handed[c] || it->told[c]) return false;
      it->told[c] = true;
      it->fitness[c] = fitness;
      ++evaluations_;
      --pending_;
      if (it->told[0] && it->told[1]) {
        // Heritage: crossover children descend from both parents (locked, so unchanged
        // since the tournament began), a copy from its own parent alone; they replace the
        // two losers.
        std::array<Individual, 2> children;
        for (std::size_t k = 0; k < 2; ++k) {
          children[k].genome = std::move(it->children[k]);
          if (it->without_crossover) {
            detail::set_heritage_prior(children[k], heritage_, {&members_[it->members[k]]});
          } else {
            detail::set_heritage_prior(children[k], heritage_,
                                       {&members_[it->members[0]], &members_[it->members[1]]});
          }
          detail::tell_heritage(children[k], it->fitness[k]);
        }
        for (std::size_t k = 0; k < 2; ++k) members_[it->members[2 + k]] = std::move(children[k]);
        for (const std::uint32_t position : it->members) locked_[position] = 0;
        tournaments_.erase(it);
      }
      return true;
    }
  }
  return false;
}

proto::EngineSnapshot SteadyStateEngine::snapshot() const {
  proto::EngineSnapshot out;
  out.set_kind(kName);
  *out.mutable_rng() = detail::rng_to_proto(rng_);
  out.set_next_id(next_id_);
  out.set_evaluations(evaluations_);
  proto::SteadyStateSnapshot& state = *out.mutable_steady_state();
  for (std::size_t i = 0; i < members_.size(); ++i) {
    detail::save_individual(members_[i], evaluated_[i] != 0, *state.add_members());
  }
  state.set_init_asked(init_asked_);
  state.set_init_told(init_told_);
  for (const Tournament& tournament : tournaments_) {
    proto::TournamentState& saved = *state.add_tournaments();
    for (const std::uint32_t position : tournament.members) saved.add_members(position);
    for (std::size_t c = 0; c < 2; ++c) {
      *saved.add_children() = tournament.children[c];
      saved.add_ids(tournament.ids[c]);
      saved.add_handed(tournament.handed[c]);
      saved.add_told(tournament.told[c]);
      saved.add_fitness(tournament.fitness[c]);
    }
    saved.set_without_crossover(tournament.without_crossover);
  }
  return out;
}

void SteadyStateEngine::restore(const proto::EngineSnapshot& snapshot) {
  if (snapshot.kind() != kName || !snapshot.has_steady_state()) {
    throw InvalidInput("snapshot: engine \"" + snapshot.kind() +
                       "\" where steady_state was expected");
  }
  const proto::SteadyStateSnapshot& state = snapshot.steady_state();
  if (static_cast<std::size_t>(state.members_size()) != members_.size()) {
    throw InvalidInput("snapshot: " + std::to_string(state.members_size()) +
                       " steady_state members, the deme has " + std::to_string(members_.size()));
  }
  if (state.init_asked() > members_.size() || state.init_told() > state.init_asked() ||
      static_cast<std::size_t>(state.tournaments_size()) > in_flight_ ||
      snapshot.next_id() <= members_.size()) {
    throw InvalidInput("snapshot: inconsistent steady_state counters");
  }
  Rng rng = detail::rng_from_proto(snapshot.rng(), "snapshot: engine rng");
  std::vector<Individual> members(members_.size());
  std::vector<std::uint8_t> evaluated(members_.size(), 0);
  std::vector<std::uint8_t> locked(members_.size(), 0);
  std::size_t told = 0;
  for (std::size_t i = 0; i < members.size(); ++i) {
    const proto::IndividualState& saved = state.members(static_cast<int>(i));
    representation_->validate(saved.genome());
    members[i] = detail::load_individual(saved);
    evaluated[i] = saved.evaluated() ? 1 : 0;
    told += evaluated[i];
  }
  if (told != state.init_told()) throw InvalidInput("snapshot: steady_state init_told mismatch");
  std::size_t pending = state.init_asked() - state.init_told();
  std::vector<Tournament> tournaments;
  for (const proto::TournamentState& saved : state.tournaments()) {
    if (saved.members_size() != 4 || saved.children_size() != 2 || saved.ids_size() != 2 ||
        saved.handed_size() != 2 || saved.told_size() != 2 || saved.fitness_size() != 2) {
      throw InvalidInput("snapshot: malformed steady_state tournament");
    }
    Tournament tournament;
    for (std::size_t k = 0; k < 4; ++k) {
      const std::uint32_t position = saved.members(static_cast<int>(k));
      if (position >= members.size() || locked[position]) {
        throw InvalidInput("snapshot: steady_state tournament member " +
                           std::to_string(position) + " is out of range or held twice");
      }
      locked[position] = 1;
      tournament.members[k] = position;
    }
    for (std::size_t c = 0; c < 2; ++c) {
      const int index = static_cast<int>(c);
      representation_->validate(saved.children(index));
      tournament.children[c] = saved.children(index);
      tournament.ids[c] = saved.ids(index);
      tournament.handed[c] = saved.handed(index);
      tournament.told[c] = saved.told(index);
      tournament.fitness[c] = saved.fitness(index);
      if (tournament.told[c] && !tournament.handed[c]) {
        throw InvalidInput("snapshot: steady_state child told before it was handed out");
      }
      if (tournament.handed[c] && !tournament.told[c]) ++pending;
    }
    tournament.without_crossover = saved.without_crossover();
    tournaments.push_back(std::move(tournament));
  }
  rng_ = rng;
  members_ = std::move(members);
  evaluated_ = std::move(evaluated);
  locked_ = std::move(locked);
  init_asked_ = state.init_asked();
  init_told_ = state.init_told();
  tournaments_ = std::move(tournaments);
  next_id_ = snapshot.next_id();
  evaluations_ = snapshot.evaluations();
  pending_ = pending;
}

}  // namespace evo::algorithms
