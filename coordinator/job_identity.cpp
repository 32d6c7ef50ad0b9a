#include "coordinator/job_identity.hpp"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <chrono>
#include <random>

#include "algorithms/contracts.hpp"
#include "transport/reader.hpp"
#include "transport/topics.hpp"

namespace evo::coordinator {

namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

std::string dds_job_id(const proto::JobSpec& spec, std::uint32_t shard) {
  const std::uint32_t shards = spec.sharding().shards();
  if (shards <= 1) {
    if (shard != 0) {
      throw InvalidInput("--shard " + std::to_string(shard) + ": job " + spec.name() +
                         " is not sharded (sharding.shards)");
    }
    return spec.name();
  }
  if (shard >= shards) {
    throw InvalidInput("--shard " + std::to_string(shard) + ": job " + spec.name() +
                       " has shards 0.." + std::to_string(shards - 1));
  }
  return transport::shard_job(spec.name(), shard);
}

std::uint64_t new_incarnation() {
  std::random_device device;
  const auto now =
      static_cast<std::uint64_t>(std::chrono::system_clock::now().time_since_epoch().count());
  return (static_cast<std::uint64_t>(device()) << 32 ^ device()) ^ now ^
         (static_cast<std::uint64_t>(::getpid()) << 48);
}

std::uint64_t task_seed(std::uint64_t job_seed, std::uint64_t task_id) {
  std::uint64_t z = job_seed ^ (task_id * 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

proto::JobAnnouncement job_announcement(const proto::JobSpec& spec, const Announcer& announcer) {
  proto::JobAnnouncement announcement;
  *announcement.mutable_spec() = spec;
  if (spec.has_initial_population()) {
    announcement.mutable_spec()->mutable_initial_population()->clear_population();
  }
  announcement.set_coordinator(announcer.coordinator);
  announcement.set_incarnation(announcer.incarnation);
  announcement.set_problem_plugin(announcer.problem_plugin);
  if (announcer.shards > 1) {
    announcement.mutable_spec()->set_name(announcer.job);
    announcement.set_shard_of(spec.name());
    announcement.set_shard(announcer.shard);
    announcement.set_shards(announcer.shards);
  }
  return announcement;
}

void check_job_name_free(transport::Participant& participant, const std::string& job, bool resume) {
  transport::Reader jobs(participant, transport::Topic::kJobs, {transport::global_partition()});
  const std::string own = participant.guid();
  std::string other;
  auto scan = [&] {
    jobs.take([&](const transport::Sample& sample) {
      if (sample.job != job) return;
      if (!sample.alive) {
        other.clear();
        return;
      }
      auto announcement = transport::decode<proto::JobAnnouncement>(sample);
      if (announcement && announcement->coordinator() != own) other = announcement->coordinator();
    });
  };
  const auto started_check = std::chrono::steady_clock::now();
  while (seconds_since(started_check) < kJobNameCheckSeconds) {
    scan();
    dds_sleepfor(DDS_MSECS(20));
  }
  if (other.empty()) return;
  if (!resume) {
    throw InvalidInput("job " + job + " is already running on this DDS domain (coordinator " +
                       other + "); give the job another name");
  }
  spdlog::info("job {}: waiting for the previous coordinator's announcement to expire", job);
  while (!other.empty() && seconds_since(started_check) < kPredecessorWaitSeconds) {
    scan();
    dds_sleepfor(DDS_MSECS(50));
  }
  if (!other.empty()) {
    throw InvalidInput("job " + job + " is still announced by a live coordinator (" + other +
                       "); stop it before resuming");
  }
}

}  // namespace evo::coordinator
