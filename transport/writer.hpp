#pragma once
// Writer: publishes protobuf messages, wrapped in the envelope, on one topic and partition.

#include <dds/dds.h>

#include <cstdint>
#include <string>
#include <string_view>

#include <google/protobuf/message_lite.h>

#include "transport/participant.hpp"

namespace evo::transport {

/// A DDS writer of envelopes on one topic in one partition (its own publisher).
class Writer {
 public:
  // Move-only owner of a publisher and writer; deleting them unregisters its instances,
  // which readers see as "no writers" (used for worker liveliness).
  /// With `batched`, samples are sent only at flush() (or when a packet fills) if the DDS
  /// configuration enables Internal/WriteBatch; otherwise every write goes out at once.
  Writer(Participant& participant, Topic topic, const std::string& partition,
         bool batched = false);
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;
  Writer(Writer&& other) noexcept;
  Writer& operator=(Writer&& other) noexcept;
  ~Writer();

  /// Serialises `message` into an envelope (job, key) and writes it. Returns false (and logs)
  /// if DDS refused it.
  bool write(const std::string& job, std::uint64_t key,
             const google::protobuf::MessageLite& message);
  /// Writes raw body bytes (used by fault tests to inject garbage).
  bool write_bytes(const std::string& job, std::uint64_t key, std::string_view body);
  /// Disposes the instance (job, key): transient-local readers drop it.
  void dispose(const std::string& job, std::uint64_t key);
  /// Sends what batched writes have queued.
  void flush();
  /// Readers currently matched with this writer.
  std::uint32_t matched() const;
  /// Blocks up to `timeout_ns` until at least `count` readers match. True if they did.
  bool wait_matched(std::uint32_t count, dds_duration_t timeout_ns) const;

  dds_entity_t handle() const { return writer_; }
  Topic topic() const { return topic_; }

 private:
  void release();

  Topic topic_{Topic::kJobs};
  bool batched_{false};
  dds_entity_t publisher_{0};
  dds_entity_t writer_{0};
  std::string scratch_;  // reused serialisation buffer: no allocation per sample once warm
};

}  // namespace evo::transport
