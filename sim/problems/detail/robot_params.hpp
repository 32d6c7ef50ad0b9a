#pragma once
// The shared robot parameter groups of sim/problems/params/robot.proto turned into the sim
// layer's settings: one reading of each group for every robot problem.

#include <string>
#include <vector>

#include <google/protobuf/repeated_ptr_field.h>

#include "sim/problems/params/robot.pb.h"
#include "sim/robots/articulated_model.hpp"
#include "sim/robots/biped.hpp"
#include "sim/world.hpp"

namespace evo::sim::detail {

/// The biped world (biped_world_config) with `physics`'s stepper, step, iterations, friction,
/// contacts, over-relaxation and joint CFM.
WorldConfig robot_world(const proto::Physics& physics);

/// Sets the servo fields of `options` (gain, stop margin, speed scale) and the physics'
/// lazy_motor_bounds.
void apply_robot_options(const proto::Physics& physics, const proto::Servos& servos,
                         BipedOptions& options);

/// The DOFs of `names` in `model`, in the order given: every DOF of a joint name, or the one
/// DOF of a DOF name. @throws InvalidInput naming `field` and `model_file` for a name the model
/// lacks.
std::vector<int> joint_dofs(const ArticulatedModel& model,
                            const google::protobuf::RepeatedPtrField<std::string>& names,
                            const std::string& field, const std::string& model_file);

/// The DOFs `joints` holds at their start angle, in order: those of `held`, or every DOF
/// `driven` leaves out (ascending); empty when neither is given. `path` names the parameter
/// message in errors ("problem.lgp_biped26"). @throws InvalidInput when both are given.
std::vector<int> held_dofs(const ArticulatedModel& model, const proto::Joints& joints,
                           const std::string& path, const std::string& model_file);

/// The DOFs `joints` welds: every held DOF with weld_held, then those of `welded` not already
/// in, in order. @throws InvalidInput naming the field when weld_held has nothing held or a
/// `welded` DOF is not held.
std::vector<int> welded_dofs(const ArticulatedModel& model, const proto::Joints& joints,
                             const std::vector<int>& held, const std::string& path,
                             const std::string& model_file);

}  // namespace evo::sim::detail
