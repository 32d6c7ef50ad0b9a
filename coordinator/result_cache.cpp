#include "coordinator/result_cache.hpp"

#include <google/protobuf/io/coded_stream.h>
#include <google/protobuf/io/zero_copy_stream_impl_lite.h>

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

}  // namespace evo::coordinator
