#include "sim/problems/detail/lgp_closed_loop.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <utility>

#include "algorithms/contracts.hpp"

namespace evo::sim::detail {

namespace lgp = algorithms::lgp;

SagittalMirror sagittal_mirror(const ArticulatedModel& model) {
  if (std::abs(model.forward[0] - 1.0) > 1e-9) {
    throw InvalidInput("problem.params[\"mirror\"]: needs a model whose forward axis is +x (" +
                       model.source + ")");
  }
  const std::size_t dofs = model.num_dofs();
  const auto axis_of = [&](std::size_t d) {
    const auto joint = static_cast<std::size_t>(model.dof_joint[d]);
    return model.dof_axis[d] == 0 ? model.joint_axis1[joint] : model.joint_axis2[joint];
  };
  const auto swapped = [](std::string name) {
    for (const auto& [from, to] : {std::pair{"left", "right"}, std::pair{"right", "left"}}) {
      if (name.rfind(from, 0) == 0) return std::string(to) + name.substr(std::strlen(from));
    }
    return name;
  };
  SagittalMirror mirror;
  mirror.partner.assign(dofs, 0);
  mirror.sign.assign(dofs, 1.0);
  mirror.right.assign(dofs, 0);
  for (std::size_t d = 0; d < dofs; ++d) {
    const std::string partner = swapped(model.dof_name[d]);
    const auto it = std::find(model.dof_name.begin(), model.dof_name.end(), partner);
    if (it == model.dof_name.end()) {
      throw InvalidInput("problem.params[\"mirror\"]: DOF " + model.dof_name[d] + " of " + model.source +
                         " has no mirror partner " + partner);
    }
    const auto p = static_cast<std::size_t>(it - model.dof_name.begin());
    // An axis is an axial vector: its mirror image across the x-z plane is (-x, y, -z).
    const Vec3 a = axis_of(p);
    const Vec3 b = axis_of(d);
    const double sign = -a[0] * b[0] + a[1] * b[1] - a[2] * b[2];
    if (std::abs(std::abs(sign) - 1.0) > 1e-6) {
      throw InvalidInput("problem.params[\"mirror\"]: the axis of " + model.dof_name[d] +
                         " is not the mirror image of " + partner + "'s");
    }
    mirror.partner[d] = p;
    mirror.sign[d] = sign > 0.0 ? 1.0 : -1.0;
    mirror.right[d] = model.dof_name[d].rfind("right", 0) == 0 ? 1 : 0;
  }
  return mirror;
}

int signum_direction(double x, double kappa) {
  if (!std::isfinite(x)) return 0;  // no command from a non-finite register
  if (x > kappa) return 1;
  if (x < -kappa) return -1;
  return 0;
}

ClosedLoopSignumController::ClosedLoopSignumController(const LgpBipedSettings& settings,
                                                       const lgp::RegisterFile& file,
                                                       const std::vector<lgp::Program>& programs,
                                                       const SagittalMirror* mirror, const BipedData& data)
    : settings_(settings),
      file_(file),
      programs_(programs),
      mirror_(mirror),
      start_time_(data.time()),
      registers_(file.make_registers()),
      mirrored_(registers_),
      directions_(settings.model.num_dofs(), 0) {}

void ClosedLoopSignumController::before_step(long step, BipedData& data) {
  if (step % settings_.control_interval != 0) return;
  const std::size_t dofs = directions_.size();
  const std::size_t io = file_.io_begin(), calculation = file_.calculation_begin();
  const std::size_t part =
      programs_.size() > 1 && data.time() - start_time_ >= settings_.dual_switch_time ? 1 : 0;
  const auto& angle = data.joint_angle();
  for (std::size_t j = 0; j < dofs; ++j) {
    registers_[io + j] = angle[j];
    registers_[calculation + j] = settings_.calculation_angles ? angle[j] : 0.0;
  }
  if (file_.sensor_count() == kLgpImuSensors) {
    double* s = registers_.data() + file_.sensor_begin();
    for (const Vec3* v : {&data.head_acceleration(), &data.head_angular_rate(), &data.foot_acceleration(Side::kLeft),
                          &data.foot_acceleration(Side::kRight)}) {
      for (const double x : *v) *s++ = x;
    }
  }
  if (mirror_ != nullptr) mirrored_ = registers_;  // the inputs, before the run
  run(programs_[part], registers_.data());
  for (std::size_t j = 0; j < dofs; ++j) {
    directions_[j] = settings_.drives(j) ? signum_direction(registers_[calculation + j], settings_.kappa) : 0;
  }
  if (mirror_ != nullptr) {
    // The same program on the mirror image of the inputs drives the right DOFs.
    for (std::size_t j = 0; j < dofs; ++j) {
      const double image = mirror_->sign[j] * angle[mirror_->partner[j]];
      mirrored_[io + j] = image;
      mirrored_[calculation + j] = settings_.calculation_angles ? image : 0.0;
    }
    if (file_.sensor_count() == kLgpImuSensors) {
      double* m = mirrored_.data() + file_.sensor_begin();
      const Vec3& acc = data.head_acceleration();
      const Vec3& spin = data.head_angular_rate();
      const Vec3& left = data.foot_acceleration(Side::kLeft);
      const Vec3& right = data.foot_acceleration(Side::kRight);
      // Vectors mirror to (x, -y, z), axial vectors (rates) to (-x, y, -z).
      for (const double x : {acc[0], -acc[1], acc[2], -spin[0], spin[1], -spin[2], right[0], -right[1], right[2],
                             left[0], -left[1], left[2]}) {
        *m++ = x;
      }
    }
    run(programs_[part], mirrored_.data());
    for (std::size_t j = 0; j < dofs; ++j) {
      if (!mirror_->right[j] || !settings_.drives(j)) continue;
      directions_[j] = static_cast<int>(mirror_->sign[j]) *
                       signum_direction(mirrored_[calculation + mirror_->partner[j]], settings_.kappa);
    }
  }
  set_direction_commands(settings_.model, data, directions_);
}

}  // namespace evo::sim::detail
