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

/// The biped world (biped_world_config) with `physics`'s stepper, step, iterations and
/// friction.
WorldConfig robot_world(const proto::Physics& physics);

/// Sets the servo fields of `options` (gain, stop margin, speed scale) and the physics'
/// lazy_motor_bounds.
void apply_robot_options(const proto::Physics& physics, const proto::Servos& servos,
                         BipedOptions& options);

/// The DOFs of the joints `names` of `model`, in the order given (every DOF of each joint).
/// @throws InvalidInput naming `field` and `model_file` for a joint the model lacks.
std::vector<int> joint_dofs(const ArticulatedModel& model,
                            const google::protobuf::RepeatedPtrField<std::string>& names,
                            const std::string& field, const std::string& model_file);

}  // namespace evo::sim::detail
