#include "sim/robots/wheeled.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

namespace evo::sim {
namespace {

constexpr double kDegree = std::numbers::pi / 180.0;

double wrap_angle(double angle) { return std::remainder(angle, 2.0 * std::numbers::pi); }

// Distance along `ray` to the nearest of the obstacles in data.nearby[0..count), or `limit`.
double cast(const ArenaScene& scene, const WheeledRobotData& data, int count, double limit) {
  double nearest = limit;
  dContactGeom contact;
  for (int i = 0; i < count; ++i) {
    const dGeomID obstacle = scene.geoms[static_cast<std::size_t>(data.nearby[static_cast<std::size_t>(i)])];
    if (dCollide(data.ray, obstacle, 1, &contact, sizeof(dContactGeom)) > 0) {
      nearest = std::min(nearest, contact.depth);
    }
  }
  return nearest;
}

}  // namespace

WheeledRobotModel paper_wheeled_robot() {
  WheeledRobotModel model;
  model.ir_sensor_angle = {-60.0 * kDegree, -30.0 * kDegree, 0.0, 30.0 * kDegree,
                           60.0 * kDegree};
  // dE/dt = -(k_r + k_m v_top) drains a full battery (E = 1) in 25 s.
  model.battery_drain_per_metre =
      (1.0 / kBatteryDrivingSeconds - model.battery_drain_at_rest) / steady_speed(model, 1.0);
  model.battery_charge_rate = 1.0 / kBatteryChargingSeconds;
  return model;
}

double steady_speed(const WheeledRobotModel& model, double signal) {
  // Force balance with both wheels at w = v / r: 2 k_t (u V - k_e v / r) / (R r) = c v.
  const double r = model.wheel_radius;
  const double drive_gain = 2.0 * model.motor_torque_constant / (model.motor_resistance * r);
  const double electrical_damping = drive_gain * model.motor_emf_constant / r;
  return drive_gain * signal * model.motor_max_voltage /
         (electrical_damping + model.linear_damping);
}

WheeledRobotData::WheeledRobotData(WheeledRobotData&& other) noexcept {
  *this = std::move(other);
}

WheeledRobotData& WheeledRobotData::operator=(WheeledRobotData&& other) noexcept {
  if (this != &other) {
    if (collision != nullptr) dGeomDestroy(collision);
    if (ray != nullptr) dGeomDestroy(ray);
    body = std::exchange(other.body, nullptr);
    collision = std::exchange(other.collision, nullptr);
    ray = std::exchange(other.ray, nullptr);
    nearby = std::move(other.nearby);
    ir_reading = other.ir_reading;
    beacon_intensity = other.beacon_intensity;
    beacon_bearing = other.beacon_bearing;
    on_station = other.on_station;
    energy = other.energy;
    forward_speed = other.forward_speed;
    angular_speed = other.angular_speed;
    distance = other.distance;
  }
  return *this;
}

WheeledRobotData::~WheeledRobotData() {
  if (collision != nullptr) dGeomDestroy(collision);
  if (ray != nullptr) dGeomDestroy(ray);
}

WheeledRobotData make_wheeled_robot(const WheeledRobotModel& model, const ArenaScene& scene,
                                    World& world, const Pose2& start, double energy) {
  WheeledRobotData data;
  data.body = world.add_body();
  dMass mass;
  // Direction 3: the cylinder's axis is z, upright.
  dMassSetCylinderTotal(&mass, model.mass, 3, model.radius, model.height);
  dBodySetMass(data.body, &mass);
  dBodySetPosition(data.body, start.x, start.y, model.sensor_height);
  dMatrix3 rotation;
  dRFromAxisAndAngle(rotation, 0.0, 0.0, 1.0, start.heading);
  dBodySetRotation(data.body, rotation);
  // The planar model needs no gyroscopic term (the spin stays about z).
  dBodySetGyroscopicMode(data.body, 0);
  data.collision = dCreateSphere(nullptr, model.radius);
  dGeomSetBody(data.collision, data.body);
  data.ray = dCreateRay(nullptr, model.ir_range);
  data.nearby.resize(scene.geoms.size());
  data.energy = energy;
  return data;
}

Pose2 robot_pose(const WheeledRobotData& data) {
  const dReal* position = dBodyGetPosition(data.body);
  const dReal* rotation = dBodyGetRotation(data.body);
  // Row-major 3x4: R[0] = cos(heading), R[4] = sin(heading) for a turn about z.
  return Pose2{position[0], position[1], std::atan2(rotation[4], rotation[0])};
}

double ir_ray_reading(const WheeledRobotModel& model, double distance, double offset) {
  if (distance >= model.ir_range) return 0.0;
  const double range = model.ir_range;
  const double saturation = model.ir_saturation_distance;
  const double c1 = 1.0 / (1.0 / (saturation * saturation) - 1.0 / (range * range));
  const double c2 = -c1 / (range * range);
  const double safe = std::max(distance, 1e-9);
  const double intensity = std::clamp(c1 / (safe * safe) + c2, 0.0, 1.0);
  const double kappa = std::numbers::pi / (2.0 * model.ir_opening_angle);
  return std::cos(kappa * offset) * intensity;
}

void sense(const WheeledRobotModel& model, const ArenaScene& scene,
           const std::vector<ChargingStation>& stations, WheeledRobotData& data) {
  const Pose2 pose = robot_pose(data);
  const int capacity = static_cast<int>(data.nearby.size());
  const int count = find_nearby_obstacles(scene, pose.x, pose.y, model.radius + model.ir_range,
                                          data.nearby.data(), capacity);
  const int rays = std::max(1, model.ir_rays_per_sensor);
  const double kappa = std::numbers::pi / (2.0 * model.ir_opening_angle);
  double weight_sum = 0.0;
  for (int j = 0; j < rays; ++j) {
    const double offset =
        rays == 1 ? 0.0 : model.ir_opening_angle * (static_cast<double>(j) / (rays - 1) - 0.5);
    weight_sum += std::cos(kappa * offset);
  }
  dGeomRaySetLength(data.ray, model.ir_range);
  for (int k = 0; k < kNumIrSensors; ++k) {
    const double axis = pose.heading + model.ir_sensor_angle[static_cast<std::size_t>(k)];
    const double origin_x = pose.x + model.radius * std::cos(axis);
    const double origin_y = pose.y + model.radius * std::sin(axis);
    double reading = 0.0;
    if (count > 0) {
      for (int j = 0; j < rays; ++j) {
        const double offset =
            rays == 1 ? 0.0
                      : model.ir_opening_angle * (static_cast<double>(j) / (rays - 1) - 0.5);
        const double direction = axis + offset;
        dGeomRaySet(data.ray, origin_x, origin_y, model.sensor_height, std::cos(direction),
                    std::sin(direction), 0.0);
        const double distance = cast(scene, data, count, model.ir_range);
        reading += ir_ray_reading(model, distance, offset);
      }
    }
    data.ir_reading[static_cast<std::size_t>(k)] = reading / weight_sum;
  }

  data.beacon_intensity = 0.0;
  data.beacon_bearing = 0.0;
  data.on_station = false;
  for (const ChargingStation& station : stations) {
    const double dx = station.x - pose.x;
    const double dy = station.y - pose.y;
    const double distance = std::hypot(dx, dy);
    if (distance <= station.radius) data.on_station = true;
    if (distance >= model.beacon_range) continue;
    const double intensity = 1.0 - distance / model.beacon_range;
    if (intensity <= data.beacon_intensity) continue;
    // Line of sight: one ray from the centre to the beacon against obstacles near the line.
    bool visible = true;
    if (distance > 1e-9) {
      const int blockers =
          find_nearby_obstacles(scene, pose.x + 0.5 * dx, pose.y + 0.5 * dy, 0.5 * distance,
                                data.nearby.data(), capacity);
      if (blockers > 0) {
        dGeomRaySetLength(data.ray, distance);
        dGeomRaySet(data.ray, pose.x, pose.y, model.sensor_height, dx / distance, dy / distance,
                    0.0);
        visible = cast(scene, data, blockers, distance) >= distance;
      }
    }
    if (!visible) continue;
    data.beacon_intensity = intensity;
    data.beacon_bearing = wrap_angle(std::atan2(dy, dx) - pose.heading);
  }
}

void drive(const WheeledRobotModel& model, double left_signal, double right_signal,
           WheeledRobotData& data) {
  const Pose2 pose = robot_pose(data);
  const double c = std::cos(pose.heading);
  const double s = std::sin(pose.heading);
  const double v = data.forward_speed;
  const double w = data.angular_speed;
  const double r = model.wheel_radius;
  const double b = model.half_axle;
  const double wheel_left = (v - w * b) / r;
  const double wheel_right = (v + w * b) / r;
  const auto torque = [&](double signal, double wheel_speed) {
    const double voltage = std::clamp(signal, -1.0, 1.0) * model.motor_max_voltage;
    const double current = (voltage - model.motor_emf_constant * wheel_speed) /
                           model.motor_resistance;
    return model.motor_torque_constant * current;
  };
  const double torque_left = torque(left_signal, wheel_left);
  const double torque_right = torque(right_signal, wheel_right);
  const double force = (torque_left + torque_right) / r - model.linear_damping * v;
  const double turning = (torque_right - torque_left) * b / r - model.angular_damping * w;
  dBodyAddForce(data.body, force * c, force * s, 0.0);
  dBodyAddTorque(data.body, 0.0, 0.0, turning);
}

void update_after_step(const WheeledRobotModel& model, double time_step, bool charging,
                       WheeledRobotData& data) {
  const Pose2 pose = robot_pose(data);
  const double c = std::cos(pose.heading);
  const double s = std::sin(pose.heading);
  const dReal* velocity = dBodyGetLinearVel(data.body);
  const dReal* spin = dBodyGetAngularVel(data.body);
  // Wheels do not slip sideways: keep only the velocity along the heading, the spin about z.
  data.forward_speed = velocity[0] * c + velocity[1] * s;
  data.angular_speed = spin[2];
  dBodySetLinearVel(data.body, data.forward_speed * c, data.forward_speed * s, 0.0);
  dBodySetAngularVel(data.body, 0.0, 0.0, data.angular_speed);
  data.distance += std::abs(data.forward_speed) * time_step;
  if (charging) {
    data.energy = std::min(1.0, data.energy + model.battery_charge_rate * time_step);
  } else {
    data.energy -= (model.battery_drain_at_rest +
                    model.battery_drain_per_metre * std::abs(data.forward_speed)) *
                   time_step;
  }
}

bool touches_obstacle(const WheeledRobotModel& model, const ArenaScene& scene,
                      WheeledRobotData& data) {
  const Pose2 pose = robot_pose(data);
  const int count = find_nearby_obstacles(scene, pose.x, pose.y, model.radius,
                                          data.nearby.data(),
                                          static_cast<int>(data.nearby.size()));
  dContactGeom contact;
  for (int i = 0; i < count; ++i) {
    const dGeomID obstacle =
        scene.geoms[static_cast<std::size_t>(data.nearby[static_cast<std::size_t>(i)])];
    if (dCollide(data.collision, obstacle, 1, &contact, sizeof(dContactGeom)) > 0) return true;
  }
  return false;
}

}  // namespace evo::sim
