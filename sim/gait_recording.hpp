#pragma once
// GaitRecording: an optional recording of one biped evaluation for replay and pictures: a
// sample per step (time, head height, both feet, torso position along the forward axis,
// energy used, fitness so far) and, every `frame_interval` seconds, a stick-figure frame
// (every joint drawn as two bones: parent link centre -> joint anchor -> child link centre,
// projected on the forward axis and the vertical). Written as CSV (the samples) and as one
// SVG picture: a side-view strip of the frames above the feet heights h(t), like Paper
// III's Figures 5-7. Recording is off unless the caller passes a GaitRecording; reserve()
// before the run keeps the step loop free of allocation.

#include <array>
#include <cstddef>
#include <ostream>
#include <string>
#include <vector>

#include "sim/robots/articulated_model.hpp"
#include "sim/robots/biped.hpp"

namespace evo::sim {

/// Samples and stick-figure frames of one biped run.
class GaitRecording {
 public:
  // A value: a recording can be copied and kept.
  /// One stick figure every `frame_interval` seconds of simulated time (> 0).
  explicit GaitRecording(double frame_interval);

  /// Makes room for `steps` samples and the frames of `steps * time_step` seconds.
  void reserve(std::size_t steps, double time_step, std::size_t joints);
  /// The simulated time the recording's clock starts at (0 unless set: a run that first
  /// takes a start pose counts from the end of it). Set before the first add.
  void set_clock_start(double seconds) { clock_start_ = seconds; }
  /// Appends the state after a step; takes a frame when its time has come.
  void add(const ArticulatedModel& model, const BipedData& data, double fitness_so_far);

  std::size_t size() const { return time_.size(); }
  std::size_t num_frames() const { return frame_time_.size(); }
  double time(std::size_t i) const { return time_[i]; }
  double head_height(std::size_t i) const { return head_height_[i]; }
  const Vec3& foot(Side side, std::size_t i) const {
    return foot_[static_cast<std::size_t>(side)][i];
  }
  double torso_forward(std::size_t i) const { return torso_forward_[i]; }
  /// Degrees the torso has turned since the first sample, positive to the left.
  double torso_heading(std::size_t i) const;
  double energy(std::size_t i) const { return energy_[i]; }
  /// Frame f's bones as (forward, z) pairs: 4 numbers per bone.
  const std::vector<double>& frame_bones(std::size_t f) const { return frame_bones_[f]; }
  double frame_time(std::size_t f) const { return frame_time_[f]; }

 private:
  double frame_interval_;
  double next_frame_{0.0};
  double clock_start_{0.0};
  std::vector<double> time_;                     // (samples)
  std::vector<double> head_height_;              // (samples)
  std::array<std::vector<Vec3>, 2> foot_;        // (2 x samples) by Side
  std::vector<double> torso_forward_;            // (samples)
  std::vector<double> torso_heading_;            // (samples) rad, link_heading of the torso
  std::vector<double> energy_;                   // (samples)
  std::vector<double> fitness_;                  // (samples)
  std::vector<double> frame_time_;               // (frames)
  std::vector<std::vector<double>> frame_bones_;  // (frames x 4 * 2 * joints)

  friend void write_csv(const GaitRecording& recording, std::ostream& out);
};

/// CSV: time,head_height,left_x,left_y,left_z,right_x,right_y,right_z,torso_forward,
/// energy,fitness,torso_heading (degrees turned since the start, positive to the left).
void write_csv(const GaitRecording& recording, std::ostream& out);

/// The side-view strip of stick figures (at most `max_frames`, evenly chosen) above a plot
/// of both feet's heights against time; `title` goes on top.
void write_gait_svg(const GaitRecording& recording, const std::string& title, std::ostream& out,
                    std::size_t max_frames = 12);

}  // namespace evo::sim
