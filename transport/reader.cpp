#include "transport/reader.hpp"

#include <spdlog/spdlog.h>

#include <array>

#include "proto/envelope.h"
#include "transport/qos.hpp"

namespace evo::transport {

Reader::Reader(Participant& participant, Topic topic, const std::vector<std::string>& partitions)
    : topic_(topic) {
  dds_qos_t* sub_qos = dds_create_qos();
  std::vector<const char*> names;
  names.reserve(partitions.size());
  for (const auto& p : partitions) names.push_back(p.c_str());
  dds_qset_partition(sub_qos, static_cast<uint32_t>(names.size()), names.data());
  subscriber_ = dds_create_subscriber(participant.handle(), sub_qos, nullptr);
  dds_delete_qos(sub_qos);
  check_dds(subscriber_, "dds_create_subscriber");
  dds_qos_t* qos = make_qos(topic);
  reader_ = dds_create_reader(subscriber_, participant.topic(topic), qos, nullptr);
  dds_delete_qos(qos);
  if (reader_ < 0) {
    dds_delete(subscriber_);
    check_dds(reader_, "dds_create_reader");
  }
  condition_ = check_dds(dds_create_readcondition(reader_, DDS_ANY_STATE), "readcondition");
}

Reader::~Reader() {
  if (subscriber_ > 0) dds_delete(subscriber_);
}

std::size_t Reader::take(const std::function<void(const Sample&)>& on_sample, std::size_t max) {
  constexpr std::size_t kBatch = 64;
  std::size_t total = 0;
  while (total < max) {
    std::array<void*, kBatch> samples{};
    std::array<dds_sample_info_t, kBatch> infos{};
    const std::size_t want = std::min(kBatch, max - total);
    const dds_return_t n = dds_take(reader_, samples.data(), infos.data(), want,
                                    static_cast<uint32_t>(want));
    if (n < 0) {
      spdlog::warn("{}: take failed: {}", topic_name(topic_), dds_strretcode(-n));
      break;
    }
    if (n == 0) break;
    for (int i = 0; i < n; ++i) {
      const auto* envelope = static_cast<const evo_wire_Envelope*>(samples[static_cast<std::size_t>(i)]);
      const dds_sample_info_t& info = infos[static_cast<std::size_t>(i)];
      Sample sample;
      sample.job = envelope->job != nullptr ? std::string_view(envelope->job) : std::string_view();
      sample.key = envelope->key;
      sample.alive = info.instance_state == DDS_IST_ALIVE;
      sample.disposed = info.instance_state == DDS_IST_NOT_ALIVE_DISPOSED;
      if (info.valid_data) sample.writer = writer_participant(info.publication_handle);
      if (info.valid_data) {
        sample.body = std::string_view(reinterpret_cast<const char*>(envelope->body._buffer),
                                       envelope->body._length);
      }
      // Invalid samples carry only the key and an instance-state change: pass those on
      // when the instance is gone (that is how a lost writer is seen); skip the rest.
      if (info.valid_data || !sample.alive) on_sample(sample);
    }
    dds_return_loan(reader_, samples.data(), n);
    total += static_cast<std::size_t>(n);
    if (static_cast<std::size_t>(n) < want) break;
  }
  return total;
}

std::string_view Reader::writer_participant(dds_instance_handle_t publication) {
  const auto it = writers_.find(publication);
  if (it != writers_.end()) return it->second;
  dds_builtintopic_endpoint_t* endpoint = dds_get_matched_publication_data(reader_, publication);
  if (endpoint == nullptr) return {};
  std::string guid = guid_hex(endpoint->participant_key);
  dds_builtintopic_free_endpoint(endpoint);
  if (writers_.size() > 100000) writers_.clear();  // writers come and go over a week-long job
  return writers_.emplace(publication, std::move(guid)).first->second;
}

std::uint32_t Reader::matched() const {
  dds_subscription_matched_status_t status{};
  if (dds_get_subscription_matched_status(reader_, &status) < 0) return 0;
  return status.current_count;
}

Waiter::Waiter(Participant& participant) {
  waitset_ = check_dds(dds_create_waitset(participant.handle()), "dds_create_waitset");
  guard_ = check_dds(dds_create_guardcondition(participant.handle()), "guardcondition");
  check_dds(dds_waitset_attach(waitset_, guard_, guard_), "attach guard");
}

Waiter::~Waiter() {
  dds_delete(guard_);
  dds_delete(waitset_);
}

void Waiter::attach(const Reader& reader) {
  check_dds(dds_waitset_attach(waitset_, reader.condition(), reader.condition()), "attach");
}

void Waiter::detach(const Reader& reader) { dds_waitset_detach(waitset_, reader.condition()); }

bool Waiter::wait(dds_duration_t timeout_ns) {
  const dds_return_t n = dds_waitset_wait(waitset_, nullptr, 0, timeout_ns);
  bool triggered = false;
  dds_read_guardcondition(guard_, &triggered);
  if (triggered) dds_take_guardcondition(guard_, &triggered);
  return n > 0;
}

void Waiter::wake() { dds_set_guardcondition(guard_, true); }

}  // namespace evo::transport
