#include "sim/robots/biped.hpp"

// BipedData's motor commands and step: direction, servo-target, PD and torque modes, the
// QuickStep warm start, dWorldStep's lazy motor bounds.

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "algorithms/contracts.hpp"
#include "sim/robots/detail/biped_ode.hpp"

namespace evo::sim {
namespace {

using namespace detail;  // sim/robots/detail/biped_ode.hpp

// `value` clamped to DOF d's range less options.servo_stop_margin at each end (BipedOptions);
// a range narrower than two margins clamps to its middle.
double clamp_inside_stops(const ArticulatedModel& model, const BipedOptions& options, std::size_t d,
                          double value) {
  double lo = model.dof_lower_limit[d] + options.servo_stop_margin;
  double hi = model.dof_upper_limit[d] - options.servo_stop_margin;
  if (lo > hi) lo = hi = 0.5 * (model.dof_lower_limit[d] + model.dof_upper_limit[d]);
  return std::clamp(value, lo, hi);
}

// Warm start (QuickStep only): the share of last step's total joint forces applied as
// external forces before the next step. ODE's QuickStep starts every step from zero
// impulses; without a warm start 20 iterations do not carry a 70 kg body down the leg
// chains (the hips give way). Keeping all of it (1.0) integrates the solver's errors and
// blows up; 0.3 measured best: held joints jitter least (a quarter of the cold-start
// jitter) and the robot stays up while swinging its arms or nodding.
constexpr double kWarmStartShare = 0.3;
// lazy_motor_bounds: a motor is bounded in a step if the last step used this share of its
// limit, or if its joint is this close to a stop (rad); a free motor's solved torque may
// exceed its limit by this relative tolerance (rounding) before the step is taken again.
constexpr double kSaturatedShare = 0.98;
constexpr double kStopMargin = 1e-6;
constexpr double kLimitTolerance = 1e-9;

// Sets one DOF's motor: speed and max torque.
void set_motor(dJointID joint, JointType type, int axis, double speed, double torque) {
  if (type == JointType::kHinge) {
    dJointSetHingeParam(joint, dParamVel, speed);
    dJointSetHingeParam(joint, dParamFMax, torque);
  } else if (axis == 0) {
    dJointSetUniversalParam(joint, dParamVel, speed);
    dJointSetUniversalParam(joint, dParamFMax, torque);
  } else {
    dJointSetUniversalParam(joint, dParamVel2, speed);
    dJointSetUniversalParam(joint, dParamFMax2, torque);
  }
}

// Sets one DOF's max motor torque only.
void set_motor_limit(dJointID joint, JointType type, int axis, double torque) {
  if (type == JointType::kHinge) {
    dJointSetHingeParam(joint, dParamFMax, torque);
  } else {
    dJointSetUniversalParam(joint, axis == 0 ? dParamFMax : dParamFMax2, torque);
  }
}

// Sets one DOF's motor CFM (ODE: the motor row's softness while the joint is off its stops).
void set_motor_cfm(dJointID joint, JointType type, int axis, double cfm) {
  if (type == JointType::kHinge) {
    dJointSetHingeParam(joint, dParamCFM, cfm);
  } else {
    dJointSetUniversalParam(joint, axis == 0 ? dParamCFM : dParamCFM2, cfm);
  }
}

}  // namespace

void set_direction_commands(const ArticulatedModel& model, BipedData& data,
                            std::span<const int> directions) {
  data.check(model);
  EVO_DEMAND(directions.size() == model.num_dofs());
  if (data.mode_ != MotorMode::kDirection) {
    // Held joints stay where they are when the mode changes.
    std::fill(data.hold_angle_.begin(), data.hold_angle_.end(),
              std::numeric_limits<double>::quiet_NaN());
  }
  data.mode_ = MotorMode::kDirection;
  for (std::size_t d = 0; d < directions.size(); ++d) {
    EVO_DEMAND(directions[d] >= -1 && directions[d] <= 1);
    data.command_[d] = directions[d];
  }
}

void set_servo_targets(const ArticulatedModel& model, BipedData& data,
                       std::span<const double> targets) {
  data.check(model);
  EVO_DEMAND(targets.size() == model.num_dofs());
  data.mode_ = MotorMode::kServoTarget;
  for (std::size_t d = 0; d < targets.size(); ++d) {
    // Targets come from evolved programs: NaN holds, infinities clamp to the limits (less
    // the stop margin).
    data.command_[d] = std::isnan(targets[d]) ? std::numeric_limits<double>::quiet_NaN()
                                              : clamp_inside_stops(model, data.options_, d, targets[d]);
  }
}

void set_joint_torques(const ArticulatedModel& model, BipedData& data,
                       std::span<const double> torques) {
  data.check(model);
  EVO_DEMAND(torques.size() == model.num_dofs());
  data.mode_ = MotorMode::kTorque;
  for (std::size_t d = 0; d < torques.size(); ++d) {
    const double limit = model.dof_max_torque[d];
    data.command_[d] = std::isnan(torques[d]) ? std::numeric_limits<double>::quiet_NaN()
                                              : std::clamp(torques[d], -limit, limit);
  }
}

void push_link(const ArticulatedModel& model, BipedData& data, int link, const Vec3& impulse) {
  data.check(model);
  EVO_DEMAND(link >= 0 && static_cast<std::size_t>(link) < model.num_links());
  const double dt = data.config_.time_step;
  data.pushed_link_ = link;
  data.push_force_ = {impulse[0] / dt, impulse[1] / dt, impulse[2] / dt};
}

StepStatus BipedData::step_with_lazy_bounds(const ArticulatedModel& model) {
  save_world(world_, step_start_);
  for (;;) {
    const StepStatus status = step_world(config_, world_);
    bool retake = false;
    for (std::size_t j = 0; j < model.num_joints(); ++j) {
      const auto& dofs = joint_axis_dof_[j];
      auto is_free = [&](int d) { return d >= 0 && motor_free_[static_cast<std::size_t>(d)] != 0; };
      if (!is_free(dofs[0]) && !is_free(dofs[1])) continue;
      double torques[2] = {0.0, 0.0};
      // A blown-up step may have been the free motors' doing: bound them all and retake it.
      if (status == StepStatus::kOk) {
        actuation_torques(joint_hinge_[j] != 0, joints_[j], body(model.joint_parent[j]),
                          feedback_[j], torques);
      }
      for (std::size_t a = 0; a < 2; ++a) {
        if (!is_free(dofs[a])) continue;
        const auto d = static_cast<std::size_t>(dofs[a]);
        if (status == StepStatus::kOk &&
            std::abs(torques[a]) <= motor_limit_[d] * (1.0 + kLimitTolerance)) {
          continue;
        }
        motor_free_[d] = 0;
        set_motor_limit(joints_[j], dof_type(model, d), dof_axis(d), motor_limit_[d]);
        retake = true;
      }
    }
    if (!retake) return status;
    ++retaken_steps_;
    restore_world(world_, step_start_);
  }
}

// PD servo-target mode (BipedOptions::pd_stiffness): DOF d's motor row is a damper of
// coefficient kd = T pd_damping (CFM 1 / kd) towards the speed that makes its force the
// spring's torque, so tau = kp (target - angle) - kd rate_after_step, bounded by T (less the
// warm start's share applied ahead, which the speed discounts so the sum stays the PD's).
// On a stop ODE replaces the row by the stop's and applies the motor's limit as a torque
// (BipedOptions::servo_stop_margin); the limit is then the PD's explicit torque, so the joint
// is pushed off the stop with the regulator's torque, not with T.
void BipedData::set_pd_motor(const ArticulatedModel& model, std::size_t d, bool warm) {
  const double max_torque = model.dof_max_torque[d];
  const double kp = options_.pd_stiffness * max_torque;
  const double kd = options_.pd_damping * max_torque;
  // Implicit spring: kp (error - step rate') - kd rate' = kp error - (kd + step kp) rate'.
  const double row_damping = kd + (options_.pd_implicit_spring ? config_.time_step * kp : 0.0);
  const double error = command_[d] - angle_[d];
  const double ahead = warm ? kWarmStartShare * axial_torque_[d] : 0.0;
  double limit = std::max(0.0, max_torque - std::abs(ahead));
  const bool on_stop = angle_[d] <= model.dof_lower_limit[d] || angle_[d] >= model.dof_upper_limit[d];
  if (on_stop) limit = std::min(limit, std::abs(kp * error - kd * rate_[d]));
  motor_limit_[d] = limit;
  set_motor_cfm(dof_joint(model, d), dof_type(model, d), dof_axis(d), 1.0 / row_damping);
  set_motor(dof_joint(model, d), dof_type(model, d), dof_axis(d), (kp * error - ahead) / row_damping, limit);
}

StepStatus step_biped(const ArticulatedModel& model, BipedData& data) {
  data.check(model);
  if (data.blown_up_) return StepStatus::kBlownUp;
  const bool warm = data.options_.warm_start && data.config_.method == StepMethod::kQuick;
  const bool lazy = data.options_.lazy_motor_bounds && data.config_.method == StepMethod::kStandard;
  const bool pd = data.options_.pd_stiffness > 0.0;
  const double world_cfm = pd ? dWorldGetCFM(data.world_.world()) : 0.0;
  // commands, angles => motor speeds
  for (std::size_t d = 0; d < model.num_dofs(); ++d) {
    data.motor_free_[d] = 0;
    if (data.dof_axis(d) < 0) continue;  // welded
    const dJointID joint = data.dof_joint(model, d);
    const JointType type = data.dof_type(model, d);
    const int axis = data.dof_axis(d);
    const double preset = model.dof_speed[d] * data.options_.speed_scale;
    double speed = 0.0;
    if (pd && data.mode_ == MotorMode::kServoTarget && !std::isnan(data.command_[d])) {
      data.set_pd_motor(model, d, warm);
      continue;
    }
    if (pd) set_motor_cfm(joint, type, axis, world_cfm);
    if (data.mode_ == MotorMode::kDirection) {
      if (data.command_[d] != 0.0) {
        speed = data.command_[d] * preset;
        data.hold_angle_[d] = std::numeric_limits<double>::quiet_NaN();
      } else {
        // Hold: a speed-0 motor alone lets QuickStep's iterative solution creep under load,
        // so the joint is servoed back to where the hold began.
        // The hold keeps the stop margin: a servo holding on a stop chatters (BipedOptions).
        if (std::isnan(data.hold_angle_[d])) {
          data.hold_angle_[d] = data.options_.servo_stop_margin > 0.0
                                    ? clamp_inside_stops(model, data.options_, d, data.angle_[d])
                                    : data.angle_[d];
        }
        speed = std::clamp(data.options_.servo_gain * (data.hold_angle_[d] - data.angle_[d]),
                           -preset, preset);
      }
    } else if (data.mode_ == MotorMode::kTorque) {
      if (!std::isnan(data.command_[d])) {
        // The motor is off (no force); the torque acts between parent and child.
        set_motor(joint, type, axis, 0.0, 0.0);
        if (type == JointType::kHinge) {
          dJointAddHingeTorque(joint, data.command_[d]);
        } else if (axis == 0) {
          dJointAddUniversalTorques(joint, data.command_[d], 0.0);
        } else {
          dJointAddUniversalTorques(joint, 0.0, data.command_[d]);
        }
        continue;
      }
      speed = std::clamp(-data.options_.servo_gain * data.angle_[d], -preset, preset);
    } else if (!std::isnan(data.command_[d])) {
      speed = std::clamp(data.options_.servo_gain * (data.command_[d] - data.angle_[d]), -preset,
                         preset);
    }
    // With the warm start part of last step's torque is applied ahead; the motor may add
    // only what keeps the sum within the model's max torque.
    const double ahead = warm ? kWarmStartShare * std::abs(data.axial_torque_[d]) : 0.0;
    const double limit = std::max(0.0, model.dof_max_torque[d] - ahead);
    data.motor_limit_[d] = limit;
    // At a stop ODE applies the motor's limit as a torque of its own: never free there.
    const bool free = lazy && limit > 0.0 && !data.motor_saturated_[d] &&
                      data.angle_[d] > model.dof_lower_limit[d] + kStopMargin &&
                      data.angle_[d] < model.dof_upper_limit[d] - kStopMargin;
    data.motor_free_[d] = free ? 1 : 0;
    set_motor(joint, type, axis, speed, free ? dInfinity : limit);
  }
  if (data.options_.lift_spring_constant > 0.0) {
    const double drop = data.torso_start_height_ - data.link_position(model.torso_link)[2];
    data.add_link_force(model.torso_link, {0.0, 0.0, data.options_.lift_spring_constant * drop});
  }
  if (data.pushed_link_ >= 0) {
    data.add_link_force(data.pushed_link_, data.push_force_);
    data.pushed_link_ = -1;
  }
  if (warm) {
    // Last step's joint forces as external forces: the solver only finds the change.
    for (std::size_t j = 0; j < model.num_joints(); ++j) {
      if (data.joints_[j] == nullptr) continue;
      const dJointFeedback& last = data.joint_force_[j];
      const double a = kWarmStartShare;
      const dBodyID parent = data.body(model.joint_parent[j]);
      const dBodyID child = data.body(model.joint_child[j]);
      dBodyAddForce(parent, a * last.f1[0], a * last.f1[1], a * last.f1[2]);
      dBodyAddTorque(parent, a * last.t1[0], a * last.t1[1], a * last.t1[2]);
      dBodyAddForce(child, a * last.f2[0], a * last.f2[1], a * last.f2[2]);
      dBodyAddTorque(child, a * last.t2[0], a * last.t2[1], a * last.t2[2]);
    }
  }
  const StepStatus status =
      lazy ? data.step_with_lazy_bounds(model) : step_world(data.config_, data.world_);
  if (status == StepStatus::kBlownUp) {
    data.blown_up_ = true;
    return StepStatus::kBlownUp;
  }
  for (std::size_t j = 0; j < model.num_joints(); ++j) {
    dJointFeedback& total = data.joint_force_[j];
    const dJointFeedback& solved = data.feedback_[j];
    if (!warm) {
      total = solved;
      continue;
    }
    // The step's joint forces: what was applied ahead plus what the solver added.
    const double applied = kWarmStartShare;
    for (int k = 0; k < 3; ++k) {
      total.f1[k] = applied * total.f1[k] + solved.f1[k];
      total.t1[k] = applied * total.t1[k] + solved.t1[k];
      total.f2[k] = applied * total.f2[k] + solved.f2[k];
      total.t2[k] = applied * total.t2[k] + solved.t2[k];
    }
  }
  data.read_sensors(model, false);
  if (lazy) {
    for (std::size_t d = 0; d < model.num_dofs(); ++d) {
      data.motor_saturated_[d] =
          std::abs(data.axial_torque_[d]) >= kSaturatedShare * data.motor_limit_[d] ? 1 : 0;
    }
  }
  return StepStatus::kOk;
}


}  // namespace evo::sim
