#include "coordinator/result_reuse.hpp"

#include "algorithms/contracts.hpp"

namespace evo::coordinator {

ResultReuse::ResultReuse(const proto::DispatchSpec& dispatch, const algorithms::Problem& problem)
    : problem_(problem) {
  if (dispatch.reuse_identical()) {
    cache_.emplace(dispatch.has_reuse_capacity() ? dispatch.reuse_capacity()
                                                 : kDefaultReuseCapacity);
  }
}

std::optional<double> ResultReuse::answer(const algorithms::Task& task) {
  if (!cache_) return std::nullopt;
  const ResultCache::Key key = key_of(task.genome);
  const std::optional<double> fitness = cache_->find(key);
  if (!fitness) keys_.emplace(task.id, key);
  return fitness;
}

void ResultReuse::track(const algorithms::Task& task) {
  if (cache_) keys_.emplace(task.id, ResultCache::key_of(task.genome));
}

void ResultReuse::on_result(std::uint64_t task_id, double fitness, bool failed) {
  const auto key = keys_.find(task_id);
  if (key == keys_.end()) return;
  if (!failed) cache_->insert(key->second, fitness);
  keys_.erase(key);
}

void ResultReuse::save(proto::Checkpoint& checkpoint) const {
  if (cache_) cache_->save(*checkpoint.mutable_reuse());
}

void ResultReuse::restore(const proto::Checkpoint& checkpoint) {
  if (cache_) cache_->restore(checkpoint.reuse());
}

ResultCache::Key ResultReuse::key_of(const proto::Genome& genome) const {
  proto::Genome canonical;
  try {
    if (problem_.canonical(genome, canonical)) return ResultCache::key_of(canonical);
  } catch (const InvalidInput&) {
    // Not a genome of the problem: a worker evaluates it, rejects it and says why.
  }
  return ResultCache::key_of(genome);
}

}  // namespace evo::coordinator
