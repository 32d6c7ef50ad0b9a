#include "coordinator/shard_links.hpp"

#include <set>
#include <utility>

#include "algorithms/contracts.hpp"

namespace evo::coordinator {

ShardLinks::ShardLinks(std::string job_name, std::uint32_t shard, std::uint32_t shards)
    : job_name_(std::move(job_name)),
      shard_(shard),
      shards_(shards),
      sent_(shards, 0),
      received_(shards, 0) {}

proto::MigrantBatch ShardLinks::send(algorithms::OutboundMigrants outbound) {
  Link& link = links_[link_key(outbound.from_deme, outbound.to_deme)];
  proto::MigrantBatch batch;
  batch.set_job(job_name_);
  batch.set_from_shard(shard_);
  batch.set_from_deme(outbound.from_deme);
  batch.set_to_deme(outbound.to_deme);
  batch.set_sequence(++link.sent);
  batch.set_evaluations(outbound.evaluations);
  for (auto& migrant : outbound.migrants) {
    *batch.add_genomes() = std::move(migrant.genome);
    batch.add_fitness(migrant.fitness);
  }
  ++sent_[outbound.to_deme % shards_];
  return batch;
}

ShardLinks::Taken ShardLinks::take(proto::MigrantBatch batch, std::string_view sample_job,
                                   const algorithms::IslandModel& model, std::string* why) {
  if (batch.job() != job_name_ || sample_job != job_name_) return Taken::kForeign;
  if (batch.from_shard() == shard_) return Taken::kIgnored;  // our own, seen by our reader
  if (!model.owns(batch.to_deme())) return Taken::kIgnored;  // for another shard
  if (batch.from_deme() >= model.deme_count() || model.owns(batch.from_deme()) ||
      batch.from_deme() % shards_ != batch.from_shard() || batch.from_shard() >= shards_) {
    ++rejected_;
    *why = "a batch from deme " + std::to_string(batch.from_deme()) + " of shard " +
           std::to_string(batch.from_shard()) + " that cannot be";
    return Taken::kRejected;
  }
  if (batch.genomes_size() != batch.fitness_size() || batch.sequence() == 0) {
    ++rejected_;
    *why = "a batch with " + std::to_string(batch.genomes_size()) + " genomes and " +
           std::to_string(batch.fitness_size()) + " fitnesses";
    return Taken::kRejected;
  }
  waiting_.push_back(std::move(batch));
  return Taken::kWaiting;
}

void ShardLinks::apply_waiting(algorithms::IslandModel& model,
                               std::vector<std::string>* rejections) {
  std::set<std::uint64_t> held;
  for (auto it = waiting_.begin(); it != waiting_.end();) {
    const proto::MigrantBatch& batch = *it;
    const std::uint64_t key = link_key(batch.from_deme(), batch.to_deme());
    Link& link = links_[key];
    if (batch.sequence() <= link.applied) {
      ++duplicates_;  // applied before (a restarted sender, or a replay to a restart)
      it = waiting_.erase(it);
      continue;
    }
    if (held.count(key)) {
      ++it;
      continue;
    }
    std::vector<algorithms::Individual> migrants;
    migrants.reserve(static_cast<std::size_t>(batch.genomes_size()));
    for (int i = 0; i < batch.genomes_size(); ++i) {
      migrants.push_back({batch.genomes(i), batch.fitness(i)});
    }
    std::size_t accepted = 0;
    try {
      accepted = model.immigrate(batch.from_deme(), batch.to_deme(), migrants);
    } catch (const InvalidInput& error) {
      ++rejected_;
      rejections->push_back(std::string("a batch whose migrants do not fit: ") + error.what());
      it = waiting_.erase(it);
      continue;
    }
    if (accepted == 0) {  // batches are never empty: the deme cannot take them yet
      held.insert(key);
      ++it;
      continue;
    }
    migrants_in_ += accepted;
    lost_ += batch.sequence() - link.applied - 1;
    link.applied = batch.sequence();
    ++received_[batch.from_shard()];
    it = waiting_.erase(it);
  }
}

bool ShardLinks::finish(double now) {
  if (finished_) return false;
  finished_ = true;
  finished_at_ = now;
  return true;
}

void ShardLinks::note_sibling(std::uint32_t k, proto::JobStatus status) {
  if (k == shard_ || k >= shards_) return;
  siblings_[k] = std::move(status);
}

std::string ShardLinks::waiting_for() const {
  std::string waiting;
  for (std::uint32_t k = 0; k < shards_; ++k) {
    if (k == shard_) continue;
    const auto it = siblings_.find(k);
    const bool over = it != siblings_.end() && (it->second.shard_finished() ||
                                                it->second.state() != proto::JobStatus::RUNNING);
    const std::uint64_t expected =
        over && it->second.migrant_batches_sent_size() > static_cast<int>(shard_)
            ? it->second.migrant_batches_sent(static_cast<int>(shard_))
            : 0;
    if (!over || received_[k] < expected) {
      waiting += (waiting.empty() ? "" : ", ") + std::string("shard ") + std::to_string(k) +
                 (over ? " (" + std::to_string(received_[k]) + " of " + std::to_string(expected) +
                             " batches)"
                       : " (still running)");
    }
  }
  return waiting;
}

void ShardLinks::save(proto::Checkpoint& checkpoint) const {
  for (const auto& [key, link] : links_) {
    proto::MigrantLinkState& saved = *checkpoint.add_migrant_links();
    saved.set_from_deme(static_cast<std::uint32_t>(key >> 32));
    saved.set_to_deme(static_cast<std::uint32_t>(key & 0xffffffffu));
    saved.set_sent_sequence(link.sent);
    saved.set_applied_sequence(link.applied);
  }
  for (const std::uint64_t sent : sent_) checkpoint.add_migrant_batches_sent(sent);
  for (const std::uint64_t received : received_) checkpoint.add_migrant_batches_received(received);
}

void ShardLinks::restore(const proto::Checkpoint& checkpoint) {
  for (const auto& link : checkpoint.migrant_links()) {
    links_[link_key(link.from_deme(), link.to_deme())] = {link.sent_sequence(),
                                                          link.applied_sequence()};
  }
  for (int i = 0; i < checkpoint.migrant_batches_sent_size() && i < static_cast<int>(shards_);
       ++i) {
    sent_[static_cast<std::size_t>(i)] = checkpoint.migrant_batches_sent(i);
  }
  for (int i = 0; i < checkpoint.migrant_batches_received_size() && i < static_cast<int>(shards_);
       ++i) {
    received_[static_cast<std::size_t>(i)] = checkpoint.migrant_batches_received(i);
  }
}

std::uint64_t ShardLinks::sent() const {
  std::uint64_t total = 0;
  for (const std::uint64_t n : sent_) total += n;
  return total;
}

std::uint64_t ShardLinks::received() const {
  std::uint64_t total = 0;
  for (const std::uint64_t n : received_) total += n;
  return total;
}

}  // namespace evo::coordinator
