#include "algorithms/engines/generational.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>
#include <utility>

#include "algorithms/contracts.hpp"
#include "algorithms/detail/checks.hpp"
#include "algorithms/detail/heritage.hpp"
#include "algorithms/detail/rng_state.hpp"

namespace evo::algorithms {
namespace {

constexpr const char* kSpecPath = "demes.engine.generational.";

double checked_probability(double value, const char* field) {
  return detail::checked_probability(value, std::string(kSpecPath) + field);
}

std::vector<Individual> individuals_from(
    const google::protobuf::RepeatedPtrField<proto::IndividualState>& saved,
    const Representation& representation) {
  std::vector<Individual> out;
  out.reserve(static_cast<std::size_t>(saved.size()));
  for (const proto::IndividualState& member : saved) {
    representation.validate(member.genome());
    out.push_back(detail::load_individual(member));
  }
  return out;
}

}  // namespace

GenerationalEngine::GenerationalEngine(const proto::DemeSpec& spec,
                                       std::shared_ptr<const Representation> representation,
                                       std::uint64_t seed)
    : representation_(std::move(representation)), rng_(seed), size_(spec.size()) {
  EVO_DEMAND(representation_ != nullptr);
  const proto::GenerationalSpec& engine = spec.engine().generational();
  if (size_ < kMinimumSize) {
    throw InvalidInput("demes.size: " + std::to_string(size_) + " is below " +
                       std::to_string(kMinimumSize) + ", the minimum for generational");
  }
  tournament_size_ = engine.has_tournament_size() ? engine.tournament_size() : kDefaultTournamentSize;
  if (tournament_size_ == 0) {
    throw InvalidInput(std::string(kSpecPath) + "tournament_size: 0: at least 1 (unset: " +
                       std::to_string(kDefaultTournamentSize) + ")");
  }
  if (tournament_size_ > size_) {
    throw InvalidInput(std::string(kSpecPath) + "tournament_size: " +
                       std::to_string(tournament_size_) + " exceeds demes.size " +
                       std::to_string(size_));
  }
  p_best_ = engine.has_p_best() ? checked_probability(engine.p_best(), "p_best") : 1.0;
  crossover_probability_ =
      checked_probability(engine.crossover_probability(), "crossover_probability");
  mutation_probability_ =
      checked_probability(engine.mutation_probability(), "mutation_probability");
  heritage_ = detail::checked_heritage(spec.heritage());
  elitism_ = engine.elitism();
  if (elitism_ >= size_) {
    throw InvalidInput(std::string(kSpecPath) + "elitism: " + std::to_string(elitism_) +
                       " leaves no offspring in a deme of " + std::to_string(size_));
  }
  offspring_.resize(offspring_count());
  offspring_told_.assign(offspring_.size(), 0);
}

std::size_t GenerationalEngine::offspring_count() const {
  return generation_ == 0 ? size_ : size_ - elitism_;
}

std::vector<const Individual*> GenerationalEngine::population() const {
  std::vector<const Individual*> out;
  if (generation_ > 0) {
    out.reserve(parents_.size());
    for (const Individual& member : parents_) out.push_back(&member);
    return out;
  }
  for (std::size_t i = 0; i < handed_; ++i) {
    if (offspring_told_[i]) out.push_back(&offspring_[i]);
  }
  return out;
}

std::vector<Individual*> GenerationalEngine::replaceable() {
  std::vector<Individual*> out;
  if (generation_ > 0) {
    for (Individual& member : parents_) out.push_back(&member);
    return out;
  }
  for (std::size_t i = 0; i < handed_; ++i) {
    if (offspring_told_[i]) out.push_back(&offspring_[i]);
  }
  return out;
}

std::size_t GenerationalEngine::select_parent() {
  // tournament_size_ <= size_ distinct members; rejection keeps it O(t^2) with t small.
  std::vector<std::size_t> entrants;
  entrants.reserve(tournament_size_);
  while (entrants.size() < tournament_size_) {
    const auto candidate = static_cast<std::size_t>(rng_.below(parents_.size()));
    if (std::find(entrants.begin(), entrants.end(), candidate) == entrants.end()) {
      entrants.push_back(candidate);
    }
  }
  std::size_t best = 0;
  for (std::size_t e = 1; e < entrants.size(); ++e) {
    if (parents_[entrants[e]].fitness > parents_[entrants[best]].fitness) best = e;
  }
  if (entrants.size() == 1 || rng_.bernoulli(p_best_)) return entrants[best];
  std::size_t other = static_cast<std::size_t>(rng_.below(entrants.size() - 1));
  if (other >= best) ++other;
  return entrants[other];
}

void GenerationalEngine::breed() {
  if (generation_ == 0) {
    offspring_[created_].genome = representation_->initial_genome(created_, rng_);
    ++created_;
    return;
  }
  const std::size_t first = select_parent();
  const std::size_t second = select_parent();
  const bool crossed = rng_.bernoulli(crossover_probability_);
  std::pair<proto::Genome, proto::Genome> children =
      crossed ? representation_->crossover(parents_[first].genome, parents_[second].genome, rng_)
              : std::pair{parents_[first].genome, parents_[second].genome};
  if (rng_.bernoulli(mutation_probability_)) representation_->mutate(children.first, rng_);
  if (rng_.bernoulli(mutation_probability_)) representation_->mutate(children.second, rng_);
  // Heritage: a crossed child descends from both parents, a copied one from its own.
  const Individual* a = &parents_[first];
  const Individual* b = &parents_[second];
  if (crossed) {
    detail::set_heritage_prior(offspring_[created_], heritage_, {a, b});
  } else {
    detail::set_heritage_prior(offspring_[created_], heritage_, {a});
  }
  offspring_[created_++].genome = std::move(children.first);
  if (created_ < offspring_.size()) {
    if (crossed) {
      detail::set_heritage_prior(offspring_[created_], heritage_, {a, b});
    } else {
      detail::set_heritage_prior(offspring_[created_], heritage_, {b});
    }
    offspring_[created_++].genome = std::move(children.second);
  }
}

std::vector<EvalRequest> GenerationalEngine::do_ask(std::size_t n) {
  std::vector<EvalRequest> out;
  while (out.size() < n && handed_ < offspring_.size()) {
    if (created_ == handed_) breed();
    out.push_back({base_id_ + handed_, offspring_[handed_].genome});
    ++handed_;
  }
  return out;
}

bool GenerationalEngine::do_tell(std::uint64_t id, double fitness) {
  if (id < base_id_ || id - base_id_ >= handed_) return false;
  const std::size_t slot = id - base_id_;
  if (offspring_told_[slot]) return false;
  offspring_told_[slot] = 1;
  detail::tell_heritage(offspring_[slot], fitness);
  ++told_;
  ++evaluations_;
  if (told_ == offspring_.size()) complete_generation();
  return true;
}

void GenerationalEngine::complete_generation() {
  std::vector<Individual> next;
  next.reserve(size_);
  if (generation_ > 0) {
    std::vector<std::size_t> order(parents_.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return parents_[a].fitness > parents_[b].fitness;
    });
    for (std::size_t e = 0; e < elitism_ && e < order.size(); ++e) {
      next.push_back(parents_[order[e]]);
    }
  }
  for (Individual& child : offspring_) next.push_back(std::move(child));
  parents_ = std::move(next);
  base_id_ += offspring_.size();
  ++generation_;
  offspring_.assign(offspring_count(), Individual{});
  offspring_told_.assign(offspring_.size(), 0);
  created_ = handed_ = told_ = 0;
}

proto::EngineSnapshot GenerationalEngine::snapshot() const {
  proto::EngineSnapshot out;
  out.set_kind(kName);
  *out.mutable_rng() = detail::rng_to_proto(rng_);
  out.set_next_id(base_id_ + handed_);
  out.set_evaluations(evaluations_);
  proto::GenerationalSnapshot& state = *out.mutable_generational();
  for (const Individual& parent : parents_) {
    detail::save_individual(parent, true, *state.add_parents());
  }
  for (std::size_t i = 0; i < created_; ++i) {
    detail::save_individual(offspring_[i], offspring_told_[i] != 0, *state.add_offspring());
  }
  state.set_created(created_);
  state.set_handed(handed_);
  state.set_told(told_);
  state.set_generation(generation_);
  state.set_base_id(base_id_);
  return out;
}

void GenerationalEngine::restore(const proto::EngineSnapshot& snapshot) {
  if (snapshot.kind() != kName || !snapshot.has_generational()) {
    throw InvalidInput("snapshot: engine \"" + snapshot.kind() +
                       "\" where generational was expected");
  }
  const proto::GenerationalSnapshot& state = snapshot.generational();
  const std::size_t parents = static_cast<std::size_t>(state.parents_size());
  const std::size_t offspring = state.generation() == 0 ? size_ : size_ - elitism_;
  if ((state.generation() == 0) != (parents == 0) || (parents != 0 && parents != size_) ||
      static_cast<std::size_t>(state.offspring_size()) != state.created() ||
      state.created() > offspring || state.handed() > state.created() ||
      state.told() > state.handed() || state.base_id() == 0) {
    throw InvalidInput("snapshot: inconsistent generational state");
  }
  Rng rng = detail::rng_from_proto(snapshot.rng(), "snapshot: engine rng");
  std::vector<Individual> restored_parents = individuals_from(state.parents(), *representation_);
  std::vector<Individual> restored_offspring(offspring);
  std::vector<std::uint8_t> told(offspring, 0);
  std::size_t told_count = 0;
  for (std::size_t i = 0; i < state.created(); ++i) {
    const proto::IndividualState& saved = state.offspring(static_cast<int>(i));
    representation_->validate(saved.genome());
    restored_offspring[i] = detail::load_individual(saved);
    told[i] = saved.evaluated() ? 1 : 0;
    if (told[i] && i >= state.handed()) {
      throw InvalidInput("snapshot: offspring told before handed");
    }
    told_count += told[i];
  }
  if (told_count != state.told()) throw InvalidInput("snapshot: generational told mismatch");
  rng_ = rng;
  parents_ = std::move(restored_parents);
  offspring_ = std::move(restored_offspring);
  offspring_told_ = std::move(told);
  created_ = state.created();
  handed_ = state.handed();
  told_ = state.told();
  generation_ = state.generation();
  base_id_ = state.base_id();
  evaluations_ = snapshot.evaluations();
}

}  // namespace evo::algorithms
