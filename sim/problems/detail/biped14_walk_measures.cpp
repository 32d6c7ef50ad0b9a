#include "sim/problems/detail/biped14_walk_measures.hpp"

#include <algorithm>
#include <cmath>

namespace evo::sim::detail {

Biped14WalkMeasures::Biped14WalkMeasures(const ArticulatedModel& model, const Biped14& robot,
                                         double time_step, double swing_time, double swing_height)
    : model_(model),
      pelvis_(model.find_link("pelvis")),
      x0_(robot.data().link_position(pelvis_)[0]),
      y0_(robot.data().link_position(pelvis_)[1]),
      foot_start_{robot.data().foot_position(Side::kLeft)[2],
                  robot.data().foot_position(Side::kRight)[2]},
      swings_(swing_time, swing_height, foot_start_),
      jitter_(robot.data().joint_angle()),
      coast_(std::lround(kCoastWindow / time_step), kCoastJointMotion, robot.data().joint_angle(),
             robot.data().feet_midpoint()),
      heading_weight_(time_step / 1.0) {
  const dReal* r0 = robot.data().link_rotation(pelvis_);
  const Vec3& fwd = model_.forward;
  for (int i = 0; i < 3; ++i) {
    pelvis_forward_[static_cast<std::size_t>(i)] =
        r0[i] * fwd[0] + r0[4 + i] * fwd[1] + r0[8 + i] * fwd[2];
  }
}

void Biped14WalkMeasures::update(const Biped14& robot) {
  ++steps_;
  if (robot.support_touching()) ++steps_on_support_;
  const int feet_down =
      (robot.foot_contact(Side::kLeft) ? 1 : 0) + (robot.foot_contact(Side::kRight) ? 1 : 0);
  if (feet_down == 1) ++steps_single_;
  if (feet_down == 0) ++steps_airborne_;
  foot_lift_ = std::max({foot_lift_, robot.data().foot_position(Side::kLeft)[2] - foot_start_[0],
                         robot.data().foot_position(Side::kRight)[2] - foot_start_[1]});
  jitter_.update(robot.data().joint_angle());
  coast_.update(robot.data().joint_angle(), robot.data().feet_midpoint());
  const double turned = yaw(robot);
  heading_cos_ += heading_weight_ * (std::cos(turned) - heading_cos_);
  heading_sin_ += heading_weight_ * (std::sin(turned) - heading_sin_);
  heading_sum_ += std::abs(std::atan2(heading_sin_, heading_cos_));
  const Vec3& fwd = model_.forward;
  for (const Side side : {Side::kLeft, Side::kRight}) {
    const Vec3& foot = robot.data().foot_position(side);
    const double forward = (foot[0] - x0_) * fwd[0] + (foot[1] - y0_) * fwd[1];
    swings_.update(side, robot.foot_contact(side), forward, foot[2], robot.data().time());
  }
}

void Biped14WalkMeasures::progress(const Biped14& robot, double& x, double& y) const {
  const Vec3 p = robot.data().link_position(pelvis_);
  const Vec3& fwd = model_.forward;
  const double dx = p[0] - x0_, dy = p[1] - y0_;
  x = dx * fwd[0] + dy * fwd[1];
  y = -dx * fwd[1] + dy * fwd[0];
}

double Biped14WalkMeasures::heading() const { return std::atan2(heading_sin_, heading_cos_); }

double Biped14WalkMeasures::on_support() const {
  return steps_ > 0 ? static_cast<double>(steps_on_support_) / static_cast<double>(steps_) : 0.0;
}

double Biped14WalkMeasures::single_support() const {
  return static_cast<double>(steps_single_) / std::max<double>(1.0, static_cast<double>(steps_));
}

void Biped14WalkMeasures::write(algorithms::Evaluation& e) const {
  const double run_steps = std::max<double>(1.0, static_cast<double>(steps_));
  e.measures["on_support"] = on_support();
  e.measures["single_support"] = single_support();
  e.measures["airborne"] = static_cast<double>(steps_airborne_) / run_steps;
  e.measures["foot_lift"] = foot_lift_;
  e.measures["jitter"] = jitter();
  e.measures["coast_travel"] = coast_.travel();
  e.measures["swings"] = swings_.steps();
  e.measures["swing_travel"] = swings_.swing_travel();
  e.measures["heading"] = heading();
  e.measures["heading_mean_abs"] = steps_ > 0 ? heading_sum_ / static_cast<double>(steps_) : 0.0;
}

void Biped14WalkMeasures::write_unmeasured(algorithms::Evaluation& e) {
  for (const char* name :
       {"jitter", "coast_travel", "swings", "swing_travel", "heading", "heading_mean_abs"}) {
    e.measures[name] = 0.0;
  }
}

double Biped14WalkMeasures::yaw(const Biped14& robot) const {
  const dReal* r = dBodyGetRotation(robot.data().body(pelvis_));
  const auto& f = pelvis_forward_;
  const double wx = r[0] * f[0] + r[1] * f[1] + r[2] * f[2];
  const double wy = r[4] * f[0] + r[5] * f[1] + r[6] * f[2];
  const Vec3& fwd = model_.forward;
  return std::atan2(fwd[0] * wy - fwd[1] * wx, fwd[0] * wx + fwd[1] * wy);
}

}  // namespace evo::sim::detail
