#pragma once
// ClosedLoopSignumController: Paper III's closed-loop LGP controller (lgp.biped26; the file
// comment of lgp_biped.hpp). Every control_interval steps the joint angles go into the io
// and calculation registers and the sensors (head IMU, the feet's accelerometers) into the
// sensor registers; the modified signum (kappa) of each final calculation register sets its
// DOF's motor direction. With two programs (dual controllers) the second runs from
// dual_switch_time on. With a SagittalMirror (param mirror) the program runs a second time
// on the mirror image of the inputs and that run drives the right DOFs.
#include <cstddef>
#include <vector>

#include "sim/problems/detail/lgp_biped_settings.hpp"
#include "sim/problems/detail/lgp_controller.hpp"

namespace evo::sim::detail {

/// The sensor registers the closed loop fills (0 or this many): head acceleration 3, head
/// angular rate 3, left foot acceleration 3, right foot acceleration 3.
inline constexpr std::size_t kLgpImuSensors = 12;

/// A model's DOFs mirrored across its sagittal (x-z) plane: each DOF's partner (left_ and
/// right_ names swapped; itself if unpaired), the sign that maps an angle of the partner onto
/// it, and whether it is a right DOF (1: it takes the mirrored run's output).
struct SagittalMirror {
  std::vector<std::size_t> partner;
  std::vector<double> sign;
  std::vector<char> right;
};

/// @throws InvalidInput naming problem.params["mirror"] if the model's forward axis is not +x,
/// a DOF has no partner or a partner's axis is not its mirror image.
SagittalMirror sagittal_mirror(const ArticulatedModel& model);

/// The modified signum xi: +1 above kappa, -1 below -kappa, else 0; 0 for a non-finite x.
int signum_direction(double x, double kappa);

class ClosedLoopSignumController final : public LgpBipedController {
 public:
  /// In the start pose (`data`, the dual switch's clock starts now): `programs` (1 or 2,
  /// effective) on registers of `file`; `mirror` null unless settings.mirror. The arguments
  /// must outlive the controller. @pre file.sensor_count() is 0 or kLgpImuSensors.
  ClosedLoopSignumController(const LgpBipedSettings& settings, const algorithms::lgp::RegisterFile& file,
                             const std::vector<algorithms::lgp::Program>& programs,
                             const SagittalMirror* mirror, const BipedData& data);

  /// Every control_interval steps: runs the program and sets the motor directions.
  void before_step(long step, BipedData& data) override;
  void after_step(const BipedData&) override {}
  /// The directions follow the sensors: never a fixed point.
  bool at_fixed_point() const override { return false; }

 private:
  const LgpBipedSettings& settings_;
  const algorithms::lgp::RegisterFile& file_;
  const std::vector<algorithms::lgp::Program>& programs_;
  const SagittalMirror* mirror_;
  double start_time_;
  std::vector<double> registers_;
  std::vector<double> mirrored_;  // mirror: the second run's registers
  std::vector<int> directions_;
};

}  // namespace evo::sim::detail
