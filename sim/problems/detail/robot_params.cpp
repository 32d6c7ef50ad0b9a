#include "sim/problems/detail/robot_params.hpp"

#include "algorithms/contracts.hpp"

namespace evo::sim::detail {

WorldConfig robot_world(const proto::Physics& physics) {
  WorldConfig world = biped_world_config(
      physics.time_step(),
      physics.stepper() == proto::Physics::EXACT ? StepMethod::kStandard : StepMethod::kQuick,
      physics.iterations());
  world.contact.friction = physics.friction();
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
    const int joint = model.find_joint(name);
    if (joint < 0) {
      throw InvalidInput(field + ": the model has no joint \"" + name + "\" (joints are named in " +
                         model_file + ")");
    }
    const auto j = static_cast<std::size_t>(joint);
    const int first = model.joint_first_dof[j];
    for (int d = first; d < first + model.joint_dof_count(j); ++d) dofs.push_back(d);
  }
  return dofs;
}

}  // namespace evo::sim::detail
