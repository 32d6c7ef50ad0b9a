#pragma once
// Participant: the RAII owner of one DDS participant and every entity under it.

#include <dds/dds.h>

#include <map>
#include <string>

#include "transport/topics.hpp"

namespace evo::transport {

/// A DDS GUID as 32 hex digits (Participant::guid, Sample::writer).
std::string guid_hex(const dds_guid_t& guid);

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

/// The DDS configuration every evo command uses when CYCLONEDDS_URI is unset: the loopback
/// interface only, no multicast, unicast discovery of 127.0.0.1 with up to 121 participants,
/// a 2 s participant lease, samples of at most limits::kMaxSampleBytes (Internal/
/// MaxSampleSize: Cyclone drops a larger one before reassembling it; algorithms/
/// input_limits.hpp) (deploy/cyclonedds-loopback.xml says the same as a file). Jobs,
/// workers and monitors started without settings on one host therefore find each other and
/// never touch the network; several hosts need CYCLONEDDS_URI (docs/cluster.md).
extern const char* const kLoopbackConfig;

/// Sets CYCLONEDDS_URI to kLoopbackConfig when it is unset or empty; true if it did. Call it
/// before the first participant and before any thread starts (it changes the environment).
bool default_to_loopback();

/// Where this process looks for DDS peers, for messages that say where nothing was found:
/// "EVO_DDS_DOMAIN=0 (unset), CYCLONEDDS_URI unset (evo's default: loopback, this host only)"
/// or "EVO_DDS_DOMAIN=3, CYCLONEDDS_URI=file:///etc/evo/cyclonedds-cluster.xml".
std::string dds_location();

/// Throws std::runtime_error with `what` and Cyclone's text if `rc` is an error code.
dds_entity_t check_dds(dds_entity_t rc, const char* what);

}  // namespace evo::transport
