#include "algorithms/engine.hpp"

#include <cmath>
#include <utility>

#include "algorithms/contracts.hpp"
#include "algorithms/engines/generational.hpp"
#include "algorithms/engines/steady_state.hpp"

namespace evo::algorithms {

std::vector<EvalRequest> Engine::ask(std::size_t n) {
  if (n == 0) return {};
  std::vector<EvalRequest> requests = do_ask(n);
  EVO_DEMAND(requests.size() <= n);
  return requests;
}

bool Engine::tell(std::uint64_t id, double fitness) {
  // NaN would break every comparison in selection; +inf would win every tournament forever.
  if (std::isnan(fitness) || fitness == std::numeric_limits<double>::infinity()) {
    fitness = -std::numeric_limits<double>::infinity();
  }
  return do_tell(id, fitness);
}

std::vector<Individual> Engine::emigrants(std::size_t k, const SelectionPolicy& policy,
                                          Rng& rng) const {
  const std::vector<const Individual*> members = population();
  std::vector<double> fitness;
  fitness.reserve(members.size());
  for (const Individual* member : members) fitness.push_back(member->fitness);
  std::vector<Individual> out;
  for (const std::size_t position : select_emigrants(fitness, k, policy, rng)) {
    out.push_back(*members[position]);
  }
  return out;
}

std::size_t Engine::immigrate(const std::vector<Individual>& immigrants,
                              const ReplacementPolicy& policy, Rng& rng) {
  if (immigrants.empty()) return 0;
  const std::vector<Individual*> candidates = replaceable();
  std::vector<double> fitness;
  fitness.reserve(candidates.size());
  for (const Individual* member : candidates) fitness.push_back(member->fitness);
  const std::vector<std::size_t> victims =
      select_replaced(fitness, immigrants.size(), policy, rng);
  for (std::size_t i = 0; i < victims.size(); ++i) *candidates[victims[i]] = immigrants[i];
  return victims.size();
}

void EngineRegistry::add(const std::string& name, EngineFactory factory) {
  EVO_DEMAND(!contains(name));
  factories_.emplace(name, std::move(factory));
}

std::unique_ptr<Engine> EngineRegistry::make(const std::string& name, const proto::DemeSpec& spec,
                                             std::shared_ptr<const Representation> representation,
                                             std::uint64_t seed) const {
  const auto found = factories_.find(name);
  if (found == factories_.end()) {
    throw InvalidInput("demes.engine: unknown engine \"" + name + "\"");
  }
  return found->second(spec, std::move(representation), seed);
}

const EngineRegistry& EngineRegistry::builtin() {
  static const EngineRegistry registry = [] {
    EngineRegistry built;
    built.add(SteadyStateEngine::kName,
              [](const proto::DemeSpec& spec, std::shared_ptr<const Representation> rep,
                 std::uint64_t seed) -> std::unique_ptr<Engine> {
                return std::make_unique<SteadyStateEngine>(spec, std::move(rep), seed);
              });
    built.add(GenerationalEngine::kName,
              [](const proto::DemeSpec& spec, std::shared_ptr<const Representation> rep,
                 std::uint64_t seed) -> std::unique_ptr<Engine> {
                return std::make_unique<GenerationalEngine>(spec, std::move(rep), seed);
              });
    return built;
  }();
  return registry;
}

std::string engine_name(const proto::EngineSpec& spec) {
  switch (spec.kind_case()) {
    case proto::EngineSpec::kGenerational:
      return GenerationalEngine::kName;
    default:
      return SteadyStateEngine::kName;
  }
}

std::unique_ptr<Engine> make_engine(const proto::DemeSpec& spec,
                                    std::shared_ptr<const Representation> representation,
                                    std::uint64_t seed) {
  return EngineRegistry::builtin().make(engine_name(spec.engine()), spec,
                                        std::move(representation), seed);
}

}  // namespace evo::algorithms
