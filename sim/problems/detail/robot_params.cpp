#include "sim/problems/detail/robot_params.hpp"

#include <algorithm>

#include "algorithms/contracts.hpp"

namespace evo::sim::detail {

WorldConfig robot_world(const proto::Physics& physics) {
  WorldConfig world = biped_world_config(
      physics.time_step(),
      physics.stepper() == proto::Physics::EXACT ? StepMethod::kStandard : StepMethod::kQuick,
      physics.iterations());
  world.contact.friction = physics.friction();
  world.max_contacts_per_pair = physics.contacts();
  world.quick_step_w = physics.sor_w();
  world.joint_cfm = physics.joint_cfm();
  return world;
}

void apply_robot_options(const proto::Physics& physics, const proto::Servos& servos,
                         BipedOptions& options) {
  options.servo_gain = servos.gain();
  options.servo_stop_margin = servos.stop_margin();
  options.speed_scale = servos.speed_scale();
  options.lazy_motor_bounds = physics.lazy_motor_bounds();
}

std::vector<int> joint_dofs(const ArticulatedModel& model,
                            const google::protobuf::RepeatedPtrField<std::string>& names,
                            const std::string& field, const std::string& model_file) {
  std::vector<int> dofs;
  for (const std::string& name : names) {
    if (const int joint = model.find_joint(name); joint >= 0) {
      const auto j = static_cast<std::size_t>(joint);
      const int first = model.joint_first_dof[j];
      for (int d = first; d < first + model.joint_dof_count(j); ++d) dofs.push_back(d);
    } else if (const int dof = model.find_dof(name); dof >= 0) {
      dofs.push_back(dof);
    } else {
      throw InvalidInput(field + ": the model has no joint or DOF \"" + name +
                         "\" (they are named in " + model_file + ")");
    }
  }
  return dofs;
}

std::vector<int> held_dofs(const ArticulatedModel& model, const proto::Joints& joints,
                           const std::string& path, const std::string& model_file) {
  if (!joints.driven().empty() && !joints.held().empty()) {
    throw InvalidInput(path + ".joints.held: give joints.driven or joints.held, not both");
  }
  if (!joints.held().empty()) return joint_dofs(model, joints.held(), path + ".joints.held", model_file);
  std::vector<int> held;
  if (joints.driven().empty()) return held;
  std::vector<char> driven(model.num_dofs(), 0);
  for (const int d : joint_dofs(model, joints.driven(), path + ".joints.driven", model_file)) {
    driven[static_cast<std::size_t>(d)] = 1;
  }
  for (std::size_t d = 0; d < driven.size(); ++d) {
    if (driven[d] == 0) held.push_back(static_cast<int>(d));
  }
  return held;
}

std::vector<int> welded_dofs(const ArticulatedModel& model, const proto::Joints& joints,
                             const std::vector<int>& held, const std::string& path,
                             const std::string& model_file) {
  std::vector<int> welded;
  if (joints.weld_held()) {
    if (held.empty()) {
      throw InvalidInput(path + ".joints.weld_held: needs joints.driven or joints.held (the DOFs "
                         "it welds)");
    }
    welded = held;
  }
  for (const int d : joint_dofs(model, joints.welded(), path + ".joints.welded", model_file)) {
    const auto u = static_cast<std::size_t>(d);
    if (std::find(held.begin(), held.end(), d) == held.end()) {
      throw InvalidInput(path + ".joints.welded: " + model.dof_name[u] +
                         " is driven by the controller, not held");
    }
    if (std::find(welded.begin(), welded.end(), d) == welded.end()) welded.push_back(d);
  }
  return welded;
}

}  // namespace evo::sim::detail
