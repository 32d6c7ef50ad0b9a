#pragma once
// Trajectory: an optional per-step recording of one evaluation (robot pose, active
// behaviour, sensor readings), written as CSV or drawn as an SVG picture of the arena with
// the path coloured by behaviour. Recording is off unless the caller passes a Trajectory;
// reserve() before the run keeps the step loop free of allocation.

#include <cstddef>
#include <ostream>
#include <string>
#include <vector>

#include "sim/arena.hpp"

namespace evo::sim {

/// Columns of a recording and its samples, stored as flat arrays.
class Trajectory {
 public:
  // A value: a recording can be copied and kept.
  /// `behaviour_names[i]` names behaviour index i; `channel_names` the per-sample readings.
  Trajectory(std::vector<std::string> behaviour_names, std::vector<std::string> channel_names);

  /// Makes room for `samples` samples.
  void reserve(std::size_t samples);
  /// Appends one sample; `channels` holds num_channels() values.
  void add(double time, const Pose2& pose, int behaviour, const double* channels);

  std::size_t size() const { return time_.size(); }
  std::size_t num_channels() const { return channel_names_.size(); }
  const std::vector<std::string>& behaviour_names() const { return behaviour_names_; }
  const std::vector<std::string>& channel_names() const { return channel_names_; }
  double time(std::size_t i) const { return time_[i]; }
  const Pose2& pose(std::size_t i) const { return pose_[i]; }
  int behaviour(std::size_t i) const { return behaviour_[i]; }
  double channel(std::size_t i, std::size_t c) const { return channels_[i * num_channels() + c]; }

 private:
  std::vector<std::string> behaviour_names_;
  std::vector<std::string> channel_names_;
  std::vector<double> time_;      // (num_samples)
  std::vector<Pose2> pose_;       // (num_samples)
  std::vector<int> behaviour_;    // (num_samples)
  std::vector<double> channels_;  // (num_samples x num_channels)
};

/// CSV: time,x,y,heading,behaviour,<channels...>; behaviour by name.
void write_csv(const Trajectory& trajectory, std::ostream& out);

/// An SVG picture: walls, pillars, charging stations, the start pose and the path, each
/// segment coloured by the behaviour active there, with a legend.
void write_svg(const ArenaModel& arena, const Trajectory& trajectory, std::ostream& out);

}  // namespace evo::sim
