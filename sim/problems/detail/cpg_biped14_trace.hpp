#pragma once
// cpg.biped14's replay trace: after every step of a replayed walk, the left leg's joint
// angles and commands, the feet's contacts, the schedule's bias and time scale, the network
// and the pelvis' forward distance; written as <stem>_joints.csv/.svg (the angles against
// time beside the left knee's phase portrait, θ̇ against θ: thesis Figures 4.4, 5.7, 5.8) and
// <stem>_speed.csv/.svg (the forward speed over the last second against time), the
// schedule's events marked on both pictures (sim/time_plot.hpp draws and writes them).
//
// <stem>_joints.csv: t, left_hip1, left_knee, left_knee_rate, left_ankle, bias_scale,
// left_contact, right_contact (the touch sensors at the step's start, 0 or 1),
// left_hip1_command, left_knee_command (rad; N m in TORQUE mode).
// <stem>_speed.csv: t, x (m), speed (m/s over the trailing second, or the time so far),
// bias_scale, time_scale, network (0 the genome's, 1 after a switch).

#include <filesystem>
#include <string>
#include <vector>

#include "algorithms/cpg/gait_schedule.hpp"
#include "sim/problems/detail/cpg_biped14_controller.hpp"
#include "sim/robots/biped14.hpp"

namespace evo::sim::detail {

/// The samples of one replayed walk (see the file comment).
class CpgBiped14Trace {
 public:
  /// `dofs`: the controller's (must outlive the trace); `time_step`: the world's (s).
  CpgBiped14Trace(const CpgJointDofs& dofs, double time_step)
      : dofs_(dofs), time_step_(time_step) {}

  /// The state after a step: `robot`'s joints, `controller`'s last step, the pelvis'
  /// forward distance `forward` (m).
  void add(const Biped14& robot, const CpgBiped14Controller& controller, double forward);

  /// Writes <stem>_joints.csv/.svg and <stem>_speed.csv/.svg into `dir` (which exists),
  /// marking `schedule`'s events.
  /// @throws std::runtime_error naming a file that cannot be written.
  void write_files(const std::filesystem::path& dir, const std::string& stem,
                   const algorithms::cpg::GaitSchedule& schedule) const;

 private:
  // Forward speed over the trailing second (or the time so far) at sample i.
  double trailing_speed(std::size_t i) const;

  const CpgJointDofs& dofs_;
  double time_step_;
  std::vector<double> time_, hip_, knee_, knee_rate_, ankle_, bias_;
  std::vector<double> forward_, time_scale_, network_;
  std::vector<double> left_contact_, right_contact_;
  std::vector<double> hip_target_, knee_target_;  // the left hip1 and knee commands
};

}  // namespace evo::sim::detail
