#include "sim/robots/biped.hpp"

// BipedData's sensors after each step (joint angles and rates, the IMU and foot
// accelerometers, energy, contacts and the fall rule) and the link measures.

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "algorithms/contracts.hpp"
#include "sim/robots/detail/biped_ode.hpp"

namespace evo::sim {
namespace {

using namespace detail;  // sim/robots/detail/biped_ode.hpp

// Lowest z of a part's geom in its current pose.
double geom_bottom(const ArticulatedModel& model, std::size_t part, dGeomID geom) {
  const dReal* center = dGeomGetPosition(geom);
  const dReal* rotation = dGeomGetRotation(geom);  // row-major 3x4: row 2 = world z
  const Vec3& size = model.part_size[part];
  if (model.part_shape[part] == PartShape::kBox) {
    return center[2] - 0.5 * (std::abs(rotation[8]) * size[0] + std::abs(rotation[9]) * size[1] +
                              std::abs(rotation[10]) * size[2]);
  }
  // ODE capsules lie along their local z.
  return center[2] - 0.5 * std::abs(rotation[10]) * size[1] - size[0];
}

double dof_angle(dJointID joint, JointType type, int axis) {
  if (type == JointType::kHinge) return dJointGetHingeAngle(joint);
  return axis == 0 ? dJointGetUniversalAngle1(joint) : dJointGetUniversalAngle2(joint);
}

double dof_rate(dJointID joint, JointType type, int axis) {
  if (type == JointType::kHinge) return dJointGetHingeAngleRate(joint);
  return axis == 0 ? dJointGetUniversalAngle1Rate(joint) : dJointGetUniversalAngle2Rate(joint);
}

// Specific force at a body point: (v - v_previous) / dt - g, in the body's frame.
Vec3 accelerometer(dBodyID body, const Vec3& velocity, const Vec3& previous, double time_step,
                   double gravity) {
  const Vec3 world{(velocity[0] - previous[0]) / time_step, (velocity[1] - previous[1]) / time_step,
                   (velocity[2] - previous[2]) / time_step - gravity};
  dVector3 local;
  dBodyVectorFromWorld(body, world[0], world[1], world[2], local);
  return to_vec3(local);
}

Vec3 point_velocity(dBodyID body, const Vec3& offset) {
  dVector3 position;
  dBodyGetRelPointPos(body, offset[0], offset[1], offset[2], position);
  dVector3 velocity;
  dBodyGetPointVel(body, position[0], position[1], position[2], velocity);
  return to_vec3(velocity);
}

}  // namespace

void BipedData::read_sensors(const ArticulatedModel& model, bool first) {
  const double dt = config_.time_step;
  step_energy_ = 0.0;
  for (std::size_t d = 0; d < model.num_dofs(); ++d) {
    previous_angle_[d] = angle_[d];
    if (dof_axis(d) < 0) continue;  // welded: 0
    angle_[d] = dof_angle(dof_joint(model, d), dof_type(model, d), dof_axis(d));
    rate_[d] = dof_rate(dof_joint(model, d), dof_type(model, d), dof_axis(d));
  }
  if (!first) {
    for (std::size_t j = 0; j < model.num_joints(); ++j) {
      if (joints_[j] == nullptr) continue;
      double torques[2];
      const std::size_t axes = actuation_torques(joint_hinge_[j] != 0, joints_[j],
                                                 body(model.joint_parent[j]), joint_force_[j], torques);
      for (std::size_t a = 0; a < axes; ++a) {
        // The angle change counts once it reaches the encoder resolution (see the header).
        const auto d = static_cast<std::size_t>(joint_axis_dof_[j][a]);
        axial_torque_[d] = torques[a];
        const double change =
            std::abs(std::remainder(angle_[d] - counted_angle_[d], 2.0 * std::numbers::pi));
        if (change < options_.energy_angle_resolution) continue;
        step_energy_ += std::abs(axial_torque_[d]) * change;
        counted_angle_[d] = angle_[d];
      }
    }
  }
  total_energy_ += step_energy_;

  const double sensed_gravity = options_.accelerometer_gravity ? config_.gravity : 0.0;
  const dBodyID imu = body(model.imu_link);
  const Vec3 head_velocity = point_velocity(imu, imu_offset_);
  if (first) previous_head_velocity_ = head_velocity;
  head_acceleration_ =
      accelerometer(imu, head_velocity, previous_head_velocity_, dt, sensed_gravity);
  previous_head_velocity_ = head_velocity;
  const dReal* spin = dBodyGetAngularVel(imu);
  dVector3 local_spin;
  dBodyVectorFromWorld(imu, spin[0], spin[1], spin[2], local_spin);
  head_angular_rate_ = to_vec3(local_spin);

  const dBodyID head = body(model.head_link);
  dVector3 head_point;
  dBodyGetRelPointPos(head, head_offset_[0], head_offset_[1], head_offset_[2], head_point);
  head_position_ = to_vec3(head_point);

  for (std::size_t side = 0; side < 2; ++side) {
    const int link = model.foot_link[side];
    const Vec3 velocity = link_velocity(link);
    if (first) previous_foot_velocity_[side] = velocity;
    foot_acceleration_[side] =
        accelerometer(body(link), velocity, previous_foot_velocity_[side], dt, sensed_gravity);
    previous_foot_velocity_[side] = velocity;
    foot_position_[side] = link_position(link);
    foot_on_floor_[side] = false;
  }

  bool body_down = false;
  for (std::size_t p = 0; p < model.num_parts(); ++p) {
    const int link = model.part_link[p];
    const bool low = geom_bottom(model, p, part_geoms_[p]) < options_.fall_contact_height;
    if (!low) continue;
    if (link == model.foot_link[0]) foot_on_floor_[0] = true;
    if (link == model.foot_link[1]) foot_on_floor_[1] = true;
    if (!model.link_may_touch_floor[static_cast<std::size_t>(link)]) body_down = true;
  }
  const bool head_low = head_position_[2] < model.fall_height_fraction * start_head_height_;
  fallen_ = fallen_ || body_down || head_low;
}

Vec3 BipedData::link_position(int link) const {
  const auto l = static_cast<std::size_t>(link);
  if (link_alone_[l] != 0) return to_vec3(dBodyGetPosition(body(link)));
  dVector3 position;
  dBodyGetRelPointPos(body(link), link_offset_[l][0], link_offset_[l][1], link_offset_[l][2], position);
  return to_vec3(position);
}

Vec3 BipedData::link_point(int link, const Vec3& start_point) const {
  const Vec3 offset = minus(start_point, body_start_[link_body_[static_cast<std::size_t>(link)]]);
  dVector3 position;
  dBodyGetRelPointPos(body(link), offset[0], offset[1], offset[2], position);
  return to_vec3(position);
}

Vec3 BipedData::link_velocity(int link) const {
  const auto l = static_cast<std::size_t>(link);
  if (link_alone_[l] != 0) return to_vec3(dBodyGetLinearVel(body(link)));
  return point_velocity(body(link), link_offset_[l]);
}

void BipedData::add_link_force(int link, const Vec3& force) {
  const auto l = static_cast<std::size_t>(link);
  if (link_alone_[l] != 0) {
    dBodyAddForce(body(link), force[0], force[1], force[2]);
    return;
  }
  dBodyAddForceAtRelPos(body(link), force[0], force[1], force[2], link_offset_[l][0], link_offset_[l][1],
                        link_offset_[l][2]);
}

double forward_coordinate(const ArticulatedModel& model, const Vec3& point) {
  return dot(model.forward, point);
}

double heading_turn(double from, double to) { return std::remainder(to - from, 2.0 * std::numbers::pi); }

double link_heading(const ArticulatedModel& model, const BipedData& data, int link) {
  const dReal* r = data.link_rotation(link);  // 3x4, row-major
  const Vec3& f = model.forward;
  const Vec3 facing = {r[0] * f[0] + r[1] * f[1] + r[2] * f[2], r[4] * f[0] + r[5] * f[1] + r[6] * f[2],
                       r[8] * f[0] + r[9] * f[1] + r[10] * f[2]};
  const Vec3 left = {-f[1], f[0], 0.0};  // up (z) x forward
  return std::atan2(dot(left, facing), dot(f, facing));
}


}  // namespace evo::sim
