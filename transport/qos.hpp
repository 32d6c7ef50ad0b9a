#pragma once
// Named QoS profiles, one per topic (the topic table of docs/design.md): tasks, results and requests reliable
// keep-all; jobs, best and status transient-local keep-last; stats best-effort keep-last;
// worker heartbeats with a liveliness lease so a dead worker is noticed without a timeout.
// Jobs, best and status are never disposed implicitly: a lost writer is not an ended job.

#include <dds/dds.h>

#include "transport/topics.hpp"

namespace evo::transport {

/// A freshly made QoS for readers and writers of `topic`; the caller deletes it
/// (dds_delete_qos). Partitions are set separately on the publisher or subscriber.
dds_qos_t* make_qos(Topic topic);

}  // namespace evo::transport
