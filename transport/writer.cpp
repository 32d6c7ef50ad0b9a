#include "transport/writer.hpp"

#include <spdlog/spdlog.h>

#include <thread>
#include <utility>

#include "proto/envelope.h"
#include "transport/qos.hpp"

namespace evo::transport {

Writer::Writer(Participant& participant, Topic topic, const std::string& partition, bool batched)
    : topic_(topic), batched_(batched) {
  dds_qos_t* pub_qos = dds_create_qos();
  dds_qset_partition1(pub_qos, partition.c_str());
  publisher_ = dds_create_publisher(participant.handle(), pub_qos, nullptr);
  dds_delete_qos(pub_qos);
  check_dds(publisher_, "dds_create_publisher");
  dds_qos_t* qos = make_qos(topic);
  writer_ = dds_create_writer(publisher_, participant.topic(topic), qos, nullptr);
  dds_delete_qos(qos);
  if (writer_ < 0) {
    dds_delete(publisher_);
    check_dds(writer_, "dds_create_writer");
  }
}

Writer::Writer(Writer&& other) noexcept
    : topic_(other.topic_),
      batched_(other.batched_),
      publisher_(std::exchange(other.publisher_, 0)),
      writer_(std::exchange(other.writer_, 0)) {}

Writer& Writer::operator=(Writer&& other) noexcept {
  if (this != &other) {
    release();
    topic_ = other.topic_;
    batched_ = other.batched_;
    publisher_ = std::exchange(other.publisher_, 0);
    writer_ = std::exchange(other.writer_, 0);
  }
  return *this;
}

Writer::~Writer() { release(); }

void Writer::release() {
  if (publisher_ > 0) dds_delete(publisher_);  // deletes the writer too
  publisher_ = 0;
  writer_ = 0;
}

bool Writer::write(const std::string& job, std::uint64_t key,
                   const google::protobuf::MessageLite& message) {
  scratch_.clear();
  if (!message.SerializeToString(&scratch_)) {
    spdlog::error("{}: could not serialise a {}", topic_name(topic_), message.GetTypeName());
    return false;
  }
  return write_bytes(job, key, scratch_);
}

bool Writer::write_bytes(const std::string& job, std::uint64_t key, std::string_view body) {
  evo_wire_Envelope sample{};
  sample.job = const_cast<char*>(job.c_str());  // Cyclone only reads it
  sample.key = key;
  sample.body._length = static_cast<uint32_t>(body.size());
  sample.body._maximum = sample.body._length;
  sample.body._buffer =
      reinterpret_cast<uint8_t*>(const_cast<char*>(body.data()));  // read-only use
  sample.body._release = false;
  const dds_return_t rc = dds_write(writer_, &sample);
  // With WriteBatch on (deploy/ configs), writes wait for a flush; only task and result
  // streams are flushed by their owners, once per burst.
  if (!batched_) dds_write_flush(writer_);
  if (rc < 0) {
    spdlog::warn("{}: write failed: {}", topic_name(topic_), dds_strretcode(-rc));
    return false;
  }
  return true;
}

void Writer::dispose(const std::string& job, std::uint64_t key) {
  evo_wire_Envelope sample{};
  sample.job = const_cast<char*>(job.c_str());
  sample.key = key;
  const dds_return_t rc = dds_dispose(writer_, &sample);
  dds_write_flush(writer_);
  if (rc < 0) spdlog::warn("{}: dispose failed: {}", topic_name(topic_), dds_strretcode(-rc));
}

void Writer::flush() {
  if (writer_ > 0) dds_write_flush(writer_);
}

std::uint32_t Writer::matched() const {
  dds_publication_matched_status_t status{};
  if (dds_get_publication_matched_status(writer_, &status) < 0) return 0;
  return status.current_count;
}

bool Writer::wait_matched(std::uint32_t count, dds_duration_t timeout_ns) const {
  const dds_time_t deadline = dds_time() + timeout_ns;
  while (matched() < count) {
    if (dds_time() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

}  // namespace evo::transport
