#pragma once
// Participant: the RAII owner of one DDS participant and every entity under it.

#include <dds/dds.h>

#include <map>
#include <string>

#include "transport/topics.hpp"

namespace evo::transport {

/// One DDS domain participant; deleting it deletes its topics, readers and writers.
/// The domain is EVO_DDS_DOMAIN from the environment, else Cyclone's default (the
/// configuration comes from CYCLONEDDS_URI as usual).
class Participant {
 public:
  // Move-only owner of a DDS entity tree; readers and writers keep a pointer to it, so it
  // must outlive them and must not move while they exist.
  Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;
  ~Participant();

  dds_entity_t handle() const { return participant_; }
  /// The topic for `topic`, created on first use.
  dds_entity_t topic(Topic topic);
  /// This participant's GUID as 32 hex digits.
  std::string guid() const;

 private:
  dds_entity_t participant_{0};
  std::map<Topic, dds_entity_t> topics_;
};

/// Throws std::runtime_error with `what` and Cyclone's text if `rc` is an error code.
dds_entity_t check_dds(dds_entity_t rc, const char* what);

}  // namespace evo::transport
