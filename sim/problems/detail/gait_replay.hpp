#pragma once
// Replay files of the servo-gait problems beyond the common three (replay_files.hpp):
// <stem>_states.csv, the gait's states as a table (state, the set values phi1..phiK, R), and
// <stem>_joints.svg, the leg pitch joints' angles against time above the phase portraits
// (angle against angular velocity) of the left and right knee and ankle (thesis Fig. 5.2).

#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "proto/evo.pb.h"
#include "sim/robots/articulated_model.hpp"
#include "sim/robots/biped.hpp"
#include "sim/robots/servo_gait.hpp"

namespace evo::sim::detail {

/// Joint angles of the leg pitch DOFs (hips, knees, ankles) after every step of one walk.
class GaitJointTrace {
 public:
  /// Traces the DOFs named {left,right}_{hip_pitch,knee,ankle_pitch} that `model` has.
  GaitJointTrace(const ArticulatedModel& model, const ServoMapping& mapping);
  void add(const BipedData& data, std::span<const double> set_values);

  const std::vector<std::string>& names() const { return names_; }
  const std::vector<double>& time() const { return time_; }
  /// (names) x (samples), rad.
  const std::vector<std::vector<double>>& angle() const { return angle_; }

 private:
  std::vector<std::string> names_;
  std::vector<int> dofs_;
  std::vector<double> time_;
  std::vector<std::vector<double>> angle_;
};

/// Writes <stem>_states.csv and <stem>_joints.svg into `out_dir` (see the file comment).
/// @throws std::runtime_error naming a file that cannot be written.
void write_gait_extras(const std::filesystem::path& out_dir, const std::string& stem,
                       const proto::GaitGenome& gait, const GaitJointTrace& trace,
                       const std::string& title);

}  // namespace evo::sim::detail
