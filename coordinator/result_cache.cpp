#include "coordinator/result_cache.hpp"

#include <google/protobuf/io/coded_stream.h>
#include <google/protobuf/io/zero_copy_stream_impl_lite.h>

#include <cmath>
#include <cstring>
#include <string>

#include "algorithms/contracts.hpp"
#include "algorithms/hash.hpp"

namespace evo::coordinator {
namespace {

// splitmix64's finaliser.
std::uint64_t mix(std::uint64_t x) {
  x ^= x >> 30;
  x *= 0xbf58476d1ce4e5b9ULL;
  x ^= x >> 27;
  x *= 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// A second, unrelated hash: 8-byte words folded through splitmix64, seeded with the length.
std::uint64_t word_hash(const std::string& bytes) {
  std::uint64_t h = mix(0x9e3779b97f4a7c15ULL ^ bytes.size());
  std::size_t i = 0;
  for (; i + 8 <= bytes.size(); i += 8) {
    std::uint64_t word = 0;
    std::memcpy(&word, bytes.data() + i, 8);
    h = mix(h ^ word);
  }
  std::uint64_t tail = 0;
  std::memcpy(&tail, bytes.data() + i, bytes.size() - i);
  return mix(h ^ tail ^ 0x632be59bd9b4e019ULL);
}

}  // namespace

ResultCache::ResultCache(std::size_t capacity) : capacity_(capacity) { EVO_DEMAND(capacity > 0); }

ResultCache::Key ResultCache::key_of(const proto::Genome& genome) {
  std::string bytes;
  {
    google::protobuf::io::StringOutputStream stream(&bytes);
    google::protobuf::io::CodedOutputStream coded(&stream);
    coded.SetSerializationDeterministic(true);
    genome.SerializeToCodedStream(&coded);
  }
  return Key{algorithms::fnv1a(bytes), word_hash(bytes)};
}

std::optional<double> ResultCache::find(const Key& key) const {
  const auto it = fitness_.find(key);
  if (it == fitness_.end()) return std::nullopt;
  return it->second;
}

void ResultCache::insert(const Key& key, double fitness) {
  if (!fitness_.insert_or_assign(key, fitness).second) return;  // known key: value replaced
  order_.push_back(key);
  if (order_.size() > capacity_) {
    fitness_.erase(order_.front());
    order_.pop_front();
  }
}

void ResultCache::save(proto::ReuseCacheState& state) const {
  state.Clear();
  for (const Key& key : order_) {
    state.add_key_a(key.a);
    state.add_key_b(key.b);
    state.add_fitness(fitness_.at(key));
  }
}

void ResultCache::restore(const proto::ReuseCacheState& state) {
  if (state.key_b_size() != state.key_a_size() || state.fitness_size() != state.key_a_size()) {
    throw InvalidInput("checkpoint reuse: " + std::to_string(state.key_a_size()) + " key_a, " +
                       std::to_string(state.key_b_size()) + " key_b and " +
                       std::to_string(state.fitness_size()) + " fitness entries; they must match");
  }
  for (int i = 0; i < state.fitness_size(); ++i) {
    // -inf is what the coordinator records for an invalid result; NaN it never records.
    if (std::isnan(state.fitness(i))) {
      throw InvalidInput("checkpoint reuse.fitness[" + std::to_string(i) + "]: not a number");
    }
  }
  fitness_.clear();
  order_.clear();
  for (int i = 0; i < state.key_a_size(); ++i) {
    insert(Key{state.key_a(i), state.key_b(i)}, state.fitness(i));
  }
}

}  // namespace evo::coordinator
