#pragma once
// cpg.biped14's controller: Paper VI's CPG network (algorithms/cpg/paper6_network.hpp) driving
// the 14 joint DOFs of examples/cpg/models/biped14.model. Every physics step it reads the
// network's sensors from the robot, applies the gait schedule's events that are due (a `time=`
// event rebuilds the network with its time scale, a `switch` rebuilds it from the switch
// genome; the integrator keeps its state across them, thesis §5.5.2), adds the schedule's bias
// scale to the feedback, integrates the network in RK4 substeps of about kCpgTimeStep, and
// turns the joint CPGs' outputs into the joints' commands: in ANGLE mode ψ times the joint's
// gain times angle_gain plus the joint's offset is the target angle, in TORQUE mode ψ times the
// joint's gain times torque_gain times the DOF's max torque is the torque (thesis §5.5.1,
// Paper VI). Outputs and offsets of the mirrored right-side DOFs change sign. The steering
// reflex (ours, steer_gain g) adds g times the heading to both hips' yaw targets.
//
// Also here: the parsers of the controller's own options (joint_gains / joint_offsets and the
// switch genome file).

#include <google/protobuf/map.h>

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "algorithms/cpg/gait_schedule.hpp"
#include "algorithms/cpg/paper6_network.hpp"
#include "sim/robots/articulated_model.hpp"
#include "sim/robots/biped14.hpp"

namespace evo::sim::detail {

/// Ours: the CPG network is integrated with 5 ms RK4 steps whatever the physics step (a 10 ms
/// world step takes two of them, with the sensors of the step's start).
inline constexpr double kCpgTimeStep = 0.005;

/// The controller's settings (CpgBiped14Params; sim/problems/params/cpg.proto).
struct CpgControlSettings {
  bool feedback{true};
  double angle_gain{1.0};
  /// Ours: a factor on angle_gain (torque_gain) per joint CPG, from joint_gains
  /// ("hip2=0.3,ankle=0.5": the joint on both sides); 1 = Paper VI.
  std::array<double, algorithms::cpg::kPaper6Joints> joint_gain{1, 1, 1, 1, 1, 1, 1,
                                                                1, 1, 1, 1, 1, 1, 1};
  /// Ours: radians added to a joint CPG's target angle, from joint_offsets (ANGLE mode).
  std::array<double, algorithms::cpg::kPaper6Joints> joint_offset{};
  double initial_state_noise{0.0};  // thesis §5.5.2 robustness test; 0: fixed initial states
  /// Ours: rad of hip yaw (both hips, in the joints' own sense) per rad of heading; 0: off.
  double steer_gain{0.0};
  bool torque_mode{false};
  double torque_gain{1.0};
  std::vector<double> switch_genes;  // the network a `switch` event changes to (empty: none)
};

/// The model's DOFs the joint CPGs drive, and the hips' yaw DOFs.
struct CpgJointDofs {
  std::array<int, algorithms::cpg::kPaper6Joints> dof{};  // by Paper6Joint
  std::array<int, 2> hip3{};                              // left_hip3, right_hip3
};

/// Looks the joint CPGs' DOFs up in `model`.
/// @throws InvalidInput naming the model and a DOF it lacks.
CpgJointDofs cpg_joint_dofs(const ArticulatedModel& model);

/// The network of one walk and its state (see the file comment). The settings, model, dofs
/// and schedule must outlive it.
class CpgBiped14Controller {
 public:
  /// `genes`: the genome's (within its bounds); `time_step`: the world's; `seed` draws the
  /// random initial state when settings.initial_state_noise > 0.
  CpgBiped14Controller(const CpgControlSettings& settings, const ArticulatedModel& model,
                       const CpgJointDofs& dofs, std::vector<double> genes,
                       const algorithms::cpg::GaitSchedule& schedule, double time_step,
                       std::uint64_t seed);

  /// The control of the step starting at `now` (s): sensors, due events, network, then the
  /// targets (or torques) set on `robot`; `heading` (rad, for the steering reflex) is the
  /// robot's heading so far. Returns false, commanding nothing, when the network diverged.
  bool step(Biped14& robot, double now, double heading);

  /// Of the last step: the sensors read at its start, the bias scale, the networks' time
  /// scale, the network (0 the genome's, 1 after a switch) and the commands (num_dofs).
  const algorithms::cpg::Paper6Sensors& sensors() const { return sensors_; }
  double bias() const { return bias_; }
  double time_scale() const { return time_scale_; }
  int network_index() const { return network_index_; }
  const std::vector<double>& targets() const { return targets_; }

 private:
  const CpgControlSettings& settings_;
  const ArticulatedModel& model_;
  const CpgJointDofs& dofs_;
  std::vector<double> genes_;
  const algorithms::cpg::GaitSchedule& schedule_;
  // The networks the schedule moves through (a time-scale change or a switch adds one).
  std::vector<std::unique_ptr<const algorithms::cpg::Paper6Network>> networks_;
  const algorithms::cpg::Paper6Network* net_;
  int substeps_;  // RK4 steps per physics step
  algorithms::cpg::Rk4Integrator rk4_;
  std::size_t next_event_{0};
  double time_scale_;
  int network_index_{0};
  double bias_{1.0};
  algorithms::cpg::Paper6Sensors sensors_{};
  std::vector<double> external_;
  std::vector<double> targets_;
};

/// joint_gains and joint_offsets: NAME -> VALUE with NAME a joint CPG of both sides (hip1,
/// hip2, hip3, knee, ankle, foot) or waist1, waist2, and VALUE in [lo, hi]; joints not named
/// get `fallback`.
/// @throws InvalidInput naming `field` and the entry that is not one.
std::array<double, algorithms::cpg::kPaper6Joints> joint_values(
    const google::protobuf::Map<std::string, double>& given, const std::string& field,
    double fallback, double lo, double hi);

/// The 84 genes of the BestIndividual or Genome text file `path` for option `field`, each
/// within [lo, hi].
/// @throws InvalidInput naming `field` and `path` when it cannot be read or holds no such genome.
std::vector<double> read_switch_genes(const std::string& path, const std::string& field,
                                      const std::vector<double>& lo, const std::vector<double>& hi);

}  // namespace evo::sim::detail
