#pragma once
// The wheeled robot of Papers IV and V: a cylindrical, differentially steered robot with two
// DC motors, five IR proximity sensors, a battery and (Paper IV) an IR-beacon sensor.
//
// Physics: the body is one ODE rigid body moving in the floor plane (gravity is off; the
// floor is lumped into the wheel model). Each step the two motors' torques, from a simple DC
// circuit (no inductance): i = (u V_max - k_e w_wheel) / R, tau = k_t i, push the body along
// its heading and turn it; lumped rolling/bearing damping brakes it; the wheels do not slip
// sideways (the lateral velocity is removed each step). Collisions are not resolved: the
// papers end an evaluation at the first collision, so the robot's collision sphere (radius =
// the cylinder's, centred at sensor height: in a floor plan of vertical walls and pillars it
// touches exactly when the cylinder would) is only tested for touching.
//
// IR sensors (Paper V, "ray-tracing technique ... diffuse reading"): each sensor casts
// `ir_rays_per_sensor` ODE rays spread evenly over its opening angle gamma. Ray j at angle
// delta_j off the sensor axis that hits at distance d (from the robot's rim) contributes
//   rho_j = cos(kappa delta_j) * clamp(c1 / d^2 + c2, 0, 1),  kappa = pi / (2 gamma),
// with c1, c2 chosen so the reading is 1 at `ir_saturation_distance` and 0 at the range; the
// reading is sum rho_j / sum cos(kappa delta_j), in [0, 1]. (1/d^2: diffuse reflection; the
// cosine weighting: a sensor is most sensitive on its axis.) Sensor k points at
// ir_sensor_angle[k] counter-clockwise from the heading, so s1 (-60 deg) is front-right.
//
// Battery (Paper V eq. 6): dE/dt = -k_r - k_m |v| while not charging, dE/dt = k_c while
// charging; E in [0, 1] of the capacity. k_m is set so a full battery lasts 25 s driving
// straight at full signal (k_r is a choice: 1 % per second at rest), k_c so that empty ->
// full takes 10 s.
//
// Model/data split (STYLE.md): WheeledRobotModel is immutable and shared; a
// WheeledRobotData belongs to one evaluation and its World.

#include <array>
#include <cstddef>
#include <vector>

#include <ode/ode.h>

#include "sim/arena.hpp"
#include "sim/world.hpp"

namespace evo::sim {

inline constexpr int kNumIrSensors = 5;

/// Everything fixed about the robot; paper values by default (see paper_wheeled_robot()).
struct WheeledRobotModel {
  // Body: a solid cylinder.
  double radius{0.15};       // m
  double height{0.10};       // m
  double mass{3.0};          // kg
  double wheel_radius{0.05};  // m
  double half_axle{0.15};    // m, wheel to centre
  // DC motors, both alike (armature inductance neglected: the electrical time constant is
  // far below the time step).
  double motor_max_voltage{1.4};       // V at signal 1
  double motor_resistance{2.0};        // ohm
  double motor_torque_constant{0.15};  // N m / A
  double motor_emf_constant{0.15};     // V s / rad
  double linear_damping{3.0};          // N s / m, rolling resistance lumped
  double angular_damping{0.05};        // N m s / rad
  // IR proximity sensors (Paper V).
  std::array<double, kNumIrSensors> ir_sensor_angle{};  // (num_ir_sensors) rad from heading
  double ir_opening_angle{0.5};       // rad
  double ir_range{0.5};               // m, from the rim
  double ir_saturation_distance{0.1};  // m: reading 1 at and below this distance
  int ir_rays_per_sensor{5};
  double sensor_height{0.05};         // m, also the body's centre height
  // IR beacon sensor (Paper IV): omnidirectional, needs a line of sight.
  double beacon_range{4.0};  // m
  // Battery (Paper V eq. 6); fractions of the capacity per second.
  double battery_drain_at_rest{0.01};     // k_r, 1/s
  double battery_drain_per_metre{0.0};    // k_m, 1/m (set by paper_wheeled_robot)
  double battery_charge_rate{0.1};        // k_c, 1/s: empty -> full in 10 s
};

/// The paper robot: sensors at -60, -30, 0, 30, 60 degrees, opening 0.5 rad, range 0.5 m;
/// k_m so that a full battery lasts kBatteryDrivingSeconds at top speed.
WheeledRobotModel paper_wheeled_robot();

inline constexpr double kBatteryDrivingSeconds = 25.0;  // Paper V: "approximately 25 s"
inline constexpr double kBatteryChargingSeconds = 10.0;  // Paper V: empty -> full in 10 s

/// Steady forward speed with both motor signals at `signal` (from the motor model).
double steady_speed(const WheeledRobotModel& model, double signal);

/// What the robot senses and is, for one evaluation. Move-only: owns ODE geoms.
struct WheeledRobotData {
  WheeledRobotData() = default;
  WheeledRobotData(const WheeledRobotData&) = delete;
  WheeledRobotData& operator=(const WheeledRobotData&) = delete;
  WheeledRobotData(WheeledRobotData&& other) noexcept;
  WheeledRobotData& operator=(WheeledRobotData&& other) noexcept;
  ~WheeledRobotData();

  dBodyID body{nullptr};          // owned by the World
  dGeomID collision{nullptr};     // sphere, in no space; owned here
  dGeomID ray{nullptr};           // one ray reused for every cast; owned here
  std::vector<int> nearby;        // (num_obstacles) scratch for culling
  std::array<double, kNumIrSensors> ir_reading{};  // (num_ir_sensors) in [0, 1]
  double beacon_intensity{0.0};   // 1 - d / beacon_range of the best visible beacon, else 0
  double beacon_bearing{0.0};     // rad, counter-clockwise from the heading
  bool on_station{false};         // the centre is inside a charging station's disc
  double energy{1.0};             // fraction of the capacity
  double forward_speed{0.0};      // m/s, signed
  double angular_speed{0.0};      // rad/s
  double distance{0.0};           // m travelled (path length)
};

/// Creates the robot's body in `world` at `start`, with `energy` in the battery.
WheeledRobotData make_wheeled_robot(const WheeledRobotModel& model, const ArenaScene& scene,
                                    World& world, const Pose2& start, double energy);

/// The robot's current planar pose.
Pose2 robot_pose(const WheeledRobotData& data);

/// Reads the IR sensors (and, if `stations` is non-empty, the beacon sensor) at the current
/// pose: pose, arena => ir_reading, beacon_*, on_station.
void sense(const WheeledRobotModel& model, const ArenaScene& scene,
           const std::vector<ChargingStation>& stations, WheeledRobotData& data);

/// Applies the motor torques for signals in [-1, 1] (clamped) plus damping, as forces on the
/// body for the next world step: signals, velocities => body force and torque.
void drive(const WheeledRobotModel& model, double left_signal, double right_signal,
           WheeledRobotData& data);

/// After a world step: removes sideways slip, updates speeds, distance and the battery
/// (charging or draining over `time_step`).
void update_after_step(const WheeledRobotModel& model, double time_step, bool charging,
                       WheeledRobotData& data);

/// True if the robot's body touches a wall or pillar.
bool touches_obstacle(const WheeledRobotModel& model, const ArenaScene& scene,
                      WheeledRobotData& data);

/// Reading of one IR ray that hits at `distance` (m from the rim) `offset` rad off the
/// sensor axis, before normalisation (see the file comment); 0 beyond the range.
double ir_ray_reading(const WheeledRobotModel& model, double distance, double offset);

}  // namespace evo::sim
