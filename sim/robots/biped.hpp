#pragma once
// BipedData: one evaluation of an articulated robot (an ArticulatedModel, e.g. the bipeds of
// Papers II and III in examples/lgp-bipeds/models/) in its own ODE World, with a floor plane, joint
// motors, the sensors the papers use and the measures their fitness functions need.
//
// Use (the model is loaded once per job and shared const; a BipedData per evaluation):
//   const ArticulatedModel model = load_articulated_model("lgp-bipeds/models/biped26_adult.model");
//   BipedData data(model, paper3_world_config());
//   for (int t = 0; t < 4000 && !data.fallen(); ++t) {
//     set_direction_commands(model, data, directions);  // or set_servo_targets
//     if (step_biped(model, data) == StepStatus::kBlownUp) break;  // flag the result
//     ... data.joint_angle(), data.head_acceleration(), data.foot_position(Side::kLeft),
//         data.head_height(), data.step_energy(), forward_coordinate(model, p) ...
//   }
//
// Motors: every DOF has an ODE velocity motor with the model's max torque. Direction mode
// (Paper III): command +1 or -1 sets the motor speed to plus or minus the DOF's preset
// speed; 0 holds the joint at the angle it had when the hold began (speed
// clamp(servo_gain (hold - angle), -preset, +preset): a plain speed-0 motor creeps under
// load with QuickStep's iterative solver, and the robot would sag and fall). Servo-target
// mode (Paper II): speed = clamp(servo_gain (target - angle), -preset, +preset), recomputed
// every step, so the joint moves to the target at the preset speed and settles there; with
// BipedOptions::pd_stiffness > 0 a PD regulator follows the target instead. The
// last command stays in force until the next one; after construction or reset every joint
// holds the start pose.
//
// Sensors, after every step: joint angles (hinge: dJointGetHingeAngle; universal:
// dJointGetUniversalAngle1/2, both 0 in the start pose); a head IMU, i.e. the specific force
// an accelerometer at the IMU site reads, (v(t) - v(t - dt)) / dt - g, from the site's
// velocity difference over the step, and the angular velocity, both in the IMU link's frame
// (standing still upright: (0, 0, +9.81) and (0, 0, 0)); the same accelerometer at each
// foot link's centre of mass in the foot's frame; feet positions, head height.
//
// Energy (Paper III): the step's work sum_j |M_j| |dphi_j| over every DOF, with M_j the
// joint's actuation torque about the DOF's axis (motor plus limit stop, from the joint
// forces: the torque on the parent about the anchor) and dphi_j the DOF's angle change. The
// angle change is counted in steps of BipedOptions::energy_angle_resolution (2 degrees), as
// an encoder would: once a DOF has moved that far from where it was last counted, M times
// that change is added. Held joints jitter by up to about 0.03 rad from step to step under
// QuickStep; counted per step that jitter would cost a standing adult 100 J in 10 s.
//
// Fall rule: the robot has fallen when the head site is below fall_height_fraction (model
// file, default 0.6) times its start height, or when a link that is neither a foot nor
// listed with one (toes) comes within BipedOptions::fall_contact_height of the floor.
//
// Solver: with StepMethod::kQuick, a share of the last step's joint forces is applied as
// external forces before each step (a warm start, which ODE's QuickStep lacks), so the
// iterative solver only finds the change; each motor's max torque is reduced by the part of
// its torque applied ahead, so the sum stays within the model's limit.
// BipedOptions::warm_start turns it off. Even so, QuickStep at 20 iterations leaves held leg
// joints jittering by a few milliradians from step to step (up to about 0.03 rad), the
// limit stops give a little (a joint pushed against one may pass it by a few degrees), and
// single accelerometer readings jitter by up to about 2 m/s^2 around the true value.
//
// Blow-up: a step that yields a NaN or a runaway body returns StepStatus::kBlownUp and sets
// blown_up(); later steps do nothing and return kBlownUp. The sensors are then unspecified;
// end the evaluation with a flagged result. Nothing throws or aborts on bad physics.
//
// Determinism: the same model, config, options, seed and commands give a bit-identical
// trajectory, fresh or after reset_biped. With StepMethod::kQuick this holds while one
// thread per process steps QuickStep worlds (the World reseeds ODE's global dRand); that is
// the worker's execution model. The step loop allocates nothing.

#include <ode/ode.h>

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "sim/robots/articulated_model.hpp"
#include "sim/world.hpp"

namespace evo::sim {

/// Paper III: 4000 steps for 36 s.
inline constexpr double kPaper3TimeStep = 0.009;
/// Paper II: 2500 steps for about 20 s.
inline constexpr double kPaper2TimeStep = 0.008;

/// A biped body faster than this blew up (WorldConfig::speed_bound), m/s.
inline constexpr double kBipedSpeedBound = 20.0;
/// A biped body this far from the origin blew up (WorldConfig::position_bound), m: far beyond
/// any walk (1 000 km: a day at 10 m/s) since the speed bound catches the solver's blow-ups;
/// the world's default 1 000 m ended a 0.59 m/s walker at 28 minutes.
inline constexpr double kBipedPositionBound = 1.0e6;

/// The world settings the bipeds are tuned and tested with: friction 1, soft contacts
/// (ERP 0.2, CFM 1e-5), up to 4 contacts per geom pair, the given stepper, bodies bounded at
/// kBipedSpeedBound and kBipedPositionBound.
WorldConfig biped_world_config(double time_step, StepMethod method = StepMethod::kQuick,
                               int quick_step_iterations = 20);

/// Paper III's biped26 (adult and child): 0.009 s, QuickStep, 20 iterations. Measured
/// (bench/biped) several times faster than dWorldStep for 19 bodies and 26 motors; with it
/// the models stand still within 0.5 % for 10 s (tests/sim/robots/biped_test.cpp).
WorldConfig paper3_world_config();

/// Paper II's biped12: 0.008 s, QuickStep, 40 iterations (its 55 g leg servos under a
/// 0.74 kg torso need more iterations than biped26 to stand still within 1 %).
WorldConfig paper2_world_config();

class BipedData;
struct BipedSnapshot;

/// How a BipedData's motor commands are read.
enum class MotorMode {
  kDirection,    // -1 / 0 / +1 times the preset speed (Paper III)
  kServoTarget,  // move towards a target angle (Paper II)
  kTorque,       // a joint torque per DOF, motors off (Paper VI's torque-generating CPGs)
};

/// Optional set-ups of Paper III and settings of the simulation; all off by default.
struct BipedOptions {
  /// Obstacle: a box across the path, `obstacle_distance` ahead of the feet's front edge,
  /// of height obstacle_height_fraction times the foot height; 0 = no obstacle.
  double obstacle_height_fraction{0.0};
  double obstacle_distance{0.05};  // m, along the forward axis
  double obstacle_depth{0.10};     // m, along the forward axis
  double obstacle_width{2.0};      // m, across
  /// Lift spring on the torso: F_z = C (z_start - z), vertical only; 0 = none. N/m.
  double lift_spring_constant{0.0};
  /// Servo-target mode and holds: speed = clamp(gain (target - angle), +-preset). 1/s;
  /// 60 keeps gain x time step near 0.5 (no overshoot) and holds biped26 within 0.5 %
  /// (10 did not: the robot sagged and fell with QuickStep at 20 iterations).
  double servo_gain{60.0};
  /// Servo-target mode: set points are kept this far inside each joint's stops (rad). ODE
  /// 0.16 powers a motor that sits on a stop with a constant fmax torque (dParamFudgeFactor
  /// times it away from the stop) instead of a velocity row, so a servo whose set point is the
  /// stop is a bang-bang actuator there: the joint chatters (biped14's knees at 16 Hz, enough
  /// to carry a robot holding one pose 4 m in 20 s). 0: set points may sit on the stops.
  double servo_stop_margin{0.0};
  /// Servo-target mode as a PD regulator (thesis §5.5.1: "a set of standard PD regulators"):
  /// > 0 makes each DOF's motor apply tau = T (pd_stiffness (target - angle) - pd_damping
  /// angle_rate), bounded by T, the DOF's max torque, instead of the velocity servo. Units: per
  /// unit of T, 1/rad and s/rad. The damping is solved implicitly (the motor row's CFM is
  /// 1 / (T pd_damping), its speed the spring's torque over that damping), so any damping is
  /// stable at any step; the spring is explicit: over a step it closes step x pd_stiffness /
  /// pd_damping of the error, which must stay below about 1 (biped14 topples from 1.3).
  /// 0: the proportional velocity servo above. The preset speed does not bound a PD joint.
  double pd_stiffness{0.0};
  double pd_damping{0.1};
  /// The PD's spring solved implicitly too (backward Euler: the torque is the regulator's at
  /// the end of the step): the motor row's damping becomes T (pd_damping + step x
  /// pd_stiffness), its speed the spring's torque over that. Stable at any gain and step.
  bool pd_implicit_spring{false};
  /// Scales every motor's preset speed (the model file's `speed`), in every mode: 0.5 runs
  /// each joint at half its model speed. Dimensionless, > 0.
  double speed_scale{1.0};
  /// Accelerometers (head IMU, feet) read the specific force, as real ones do: 9.81 m/s^2
  /// up while standing. false: the kinematic acceleration dv/dt of the body point alone
  /// (0 while standing), read "directly from the rigid body simulation".
  bool accelerometer_gravity{true};
  /// A non-foot link this close to the floor counts as a fall; a foot link this close
  /// counts as on the floor. m.
  double fall_contact_height{0.005};
  /// Energy: a DOF's angle change is counted once it reaches this, like an encoder's
  /// resolution, so the solver's step-to-step jitter of held joints costs nothing (rad,
  /// 2 degrees).
  double energy_angle_resolution{0.035};
  /// QuickStep only: carry a share of each step's joint forces into the next step (see
  /// biped_step.cpp; without it biped26 cannot hold its posture at 20 iterations).
  bool warm_start{true};
  /// dWorldStep only: a motor whose torque stayed below its limit in the last step is solved
  /// as an unbounded row in this one, which the LCP solver factorises at once instead of
  /// pivoting on it. If the step's solution then needs more than the limit from such a
  /// motor, the step is taken again from the same state with that motor bounded. The
  /// accepted solution satisfies every limit, so it is the bounded problem's solution (up
  /// to rounding): the same physics, fewer LCP pivots (bench/gait measures the gain).
  bool lazy_motor_bounds{false};
  /// DOFs welded rigidly at angle 0 (ideal locks, ours: issue 5's CPU): a joint whose DOFs
  /// are all welded is no ODE joint at all, its two links one ODE body (their masses
  /// combined about the common centre of mass, each link's geoms and sites at their offsets
  /// in it); a universal joint with one welded DOF is an ODE hinge about the other axis. So
  /// the solver has fewer bodies and rows than with the DOF servoed to 0. A welded DOF reads
  /// angle, rate and torque 0 and ignores commands. Empty: every DOF is an ODE joint axis.
  std::vector<int> welded_dofs;
};

/// What a BipedData holds besides its ODE objects and changes as it steps: commands, motor
/// states, sensors, energy and flags (BipedData's private base, so that BipedSnapshot can
/// copy it whole). Every such member of BipedData belongs here.
struct BipedState {
  std::vector<dJointFeedback> joint_force_;  // (num_joints) total joint forces of the last step
  std::vector<double> command_;              // (num_dofs) direction or target
  std::vector<double> angle_;                // (num_dofs)
  std::vector<double> previous_angle_;       // (num_dofs)
  std::vector<double> rate_;                 // (num_dofs) rad/s, ODE's joint angle rates
  std::vector<double> hold_angle_;           // (num_dofs) where a held joint is kept; NaN: moving
  std::vector<double> counted_angle_;        // (num_dofs) angle up to which work is counted
  std::vector<double> axial_torque_;         // (num_dofs) N m about the axis, last step
  std::vector<double> motor_limit_;          // (num_dofs) N m, this step's max motor torque
  std::vector<char> motor_free_;             // (num_dofs) solved unbounded in this step
  std::vector<char> motor_saturated_;        // (num_dofs) at its limit in the last step
  std::uint64_t retaken_steps_{0};           // lazy_motor_bounds: steps taken again
  MotorMode mode_{MotorMode::kDirection};
  int pushed_link_{-1};  // a push waiting for the next step
  Vec3 push_force_{};
  Vec3 previous_head_velocity_{};
  std::array<Vec3, 2> previous_foot_velocity_{};
  Vec3 head_acceleration_{};
  Vec3 head_angular_rate_{};
  std::array<Vec3, 2> foot_acceleration_{};
  std::array<Vec3, 2> foot_position_{};
  std::array<bool, 2> foot_on_floor_{};
  Vec3 head_position_{};
  double step_energy_{0.0};
  double total_energy_{0.0};
  bool fallen_{false};
  bool blown_up_{false};
};

/// One evaluation's robot: its World (floor, bodies, geoms, joints, motors), the motor
/// commands in force and the sensor readings after the last step. Made from an
/// ArticulatedModel that must outlive it and be passed to every call. Move-only: it owns
/// ODE handles.
class BipedData : private BipedState {
 public:
  BipedData(const BipedData&) = delete;
  BipedData& operator=(const BipedData&) = delete;
  BipedData(BipedData&&) noexcept = default;
  BipedData& operator=(BipedData&&) noexcept = default;
  ~BipedData();

  /// Builds the robot in the start pose; dRand is seeded with `seed` (kQuick).
  BipedData(const ArticulatedModel& model, const WorldConfig& config,
            const BipedOptions& options = {}, std::uint64_t seed = 0);

  const WorldConfig& config() const { return config_; }
  const BipedOptions& options() const { return options_; }
  const World& world() const { return world_; }
  std::size_t num_joints() const { return joints_.size(); }
  std::size_t num_geoms() const { return part_geoms_.size(); }
  /// ODE bodies: one per link, less one per joint welded away (BipedOptions::welded_dofs).
  std::size_t num_bodies() const { return bodies_.size(); }
  /// ODE body `b` (< num_bodies), in the order of the links they carry first.
  dBodyID body_at(std::size_t b) const { return bodies_[b]; }
  /// The ODE body that carries `link` (shared by links welded together; its position is
  /// then their common centre of mass: use link_position for the link's own).
  dBodyID body(int link) const { return bodies_[link_body_[static_cast<std::size_t>(link)]]; }
  /// World position of `link`'s centre of mass.
  Vec3 link_position(int link) const;
  /// World position now of the point of `link` that was at `start_point` in the start pose.
  Vec3 link_point(int link, const Vec3& start_point) const;
  /// World velocity of `link`'s centre of mass.
  Vec3 link_velocity(int link) const;
  /// `link`'s rotation (ODE row-major 3x4): its body's, as every link starts world-aligned.
  const dReal* link_rotation(int link) const { return dBodyGetRotation(body(link)); }
  /// The ODE joint of model joint `joint`, or nullptr when all its DOFs are welded.
  dJointID joint(int joint) const { return joints_[static_cast<std::size_t>(joint)]; }
  /// DOF `dof` is welded at 0 (BipedOptions::welded_dofs).
  bool welded(int dof) const { return dof_ode_axis_[static_cast<std::size_t>(dof)] < 0; }

  MotorMode motor_mode() const { return mode_; }
  /// (num_dofs) rad, after the last step (0 in the start pose).
  const std::vector<double>& joint_angle() const { return angle_; }
  /// (num_dofs) rad/s, ODE's angle rates after the last step.
  const std::vector<double>& joint_rate() const { return rate_; }
  /// Specific force at the IMU site in the IMU link's frame, m/s^2.
  const Vec3& head_acceleration() const { return head_acceleration_; }
  /// Angular velocity of the IMU link in its frame, rad/s.
  const Vec3& head_angular_rate() const { return head_angular_rate_; }
  /// Specific force at the foot link's centre of mass in the foot's frame, m/s^2.
  const Vec3& foot_acceleration(Side side) const { return foot_acceleration_[index(side)]; }
  /// World position of the foot link's centre of mass.
  const Vec3& foot_position(Side side) const { return foot_position_[index(side)]; }
  /// The midpoint of the two feet's positions.
  Vec3 feet_midpoint() const {
    return {0.5 * (foot_position_[0][0] + foot_position_[1][0]), 0.5 * (foot_position_[0][1] + foot_position_[1][1]),
            0.5 * (foot_position_[0][2] + foot_position_[1][2])};
  }
  /// A part of the foot link is within fall_contact_height of the floor.
  bool foot_on_floor(Side side) const { return foot_on_floor_[index(side)]; }
  const Vec3& head_position() const { return head_position_; }
  double head_height() const { return head_position_[2]; }
  double start_head_height() const { return start_head_height_; }
  /// Work of the joints in the last step and since the start, J.
  double step_energy() const { return step_energy_; }
  double total_energy() const { return total_energy_; }
  bool fallen() const { return fallen_; }
  bool blown_up() const { return blown_up_; }
  /// Steps taken again because a motor solved unbounded needed more than its limit
  /// (BipedOptions::lazy_motor_bounds).
  std::uint64_t retaken_steps() const { return retaken_steps_; }
  double time() const { return world_.time(); }
  std::uint64_t steps() const { return world_.steps(); }

 private:
  friend void reset_biped(const ArticulatedModel& model, BipedData& data, std::uint64_t seed);
  friend void rebase_biped_start(const ArticulatedModel& model, BipedData& data);
  friend void set_direction_commands(const ArticulatedModel& model, BipedData& data,
                                     std::span<const int> directions);
  friend void set_servo_targets(const ArticulatedModel& model, BipedData& data,
                                std::span<const double> targets);
  friend void set_joint_torques(const ArticulatedModel& model, BipedData& data,
                                std::span<const double> torques);
  friend void push_link(const ArticulatedModel& model, BipedData& data, int link,
                        const Vec3& impulse);
  friend StepStatus step_biped(const ArticulatedModel& model, BipedData& data);
  friend void save_biped(const BipedData& data, BipedSnapshot& snapshot);
  friend void restore_biped(BipedData& data, const BipedSnapshot& snapshot);
  static std::size_t index(Side side) { return static_cast<std::size_t>(side); }
  void check(const ArticulatedModel& model) const;
  void read_sensors(const ArticulatedModel& model, bool first);
  StepStatus step_with_lazy_bounds(const ArticulatedModel& model);
  // BipedOptions::pd_stiffness: sets DOF d's motor for this step (biped_step.cpp).
  void set_pd_motor(const ArticulatedModel& model, std::size_t d, bool warm);

  // DOF d's ODE motor: joint, joint type, axis. @pre !welded(d).
  dJointID dof_joint(const ArticulatedModel& model, std::size_t d) const {
    return joints_[static_cast<std::size_t>(model.dof_joint[d])];
  }
  JointType dof_type(const ArticulatedModel& model, std::size_t d) const {
    return joint_hinge_[static_cast<std::size_t>(model.dof_joint[d])] != 0 ? JointType::kHinge
                                                                            : JointType::kUniversal;
  }
  int dof_axis(std::size_t d) const { return dof_ode_axis_[d]; }
  // Constructor parts for BipedOptions::welded_dofs (biped.cpp).
  void build_bodies(const ArticulatedModel& model, const std::vector<int>& welded_dofs);
  void keep_model_collision_pairs(const ArticulatedModel& model);
  // Adds `force` (world frame) at `link`'s centre of mass for the next step.
  void add_link_force(int link, const Vec3& force);

  const ArticulatedModel* model_{nullptr};  // for the same-model check only
  WorldConfig config_;
  BipedOptions options_;
  World world_;
  std::vector<dBodyID> bodies_;              // (num_bodies) owned by the World
  std::vector<Vec3> body_start_;             // (num_bodies) start-pose centre of mass
  std::vector<std::size_t> link_body_;       // (num_links) index into bodies_
  std::vector<Vec3> link_offset_;            // (num_links) its centre of mass in its body's frame
  std::vector<char> link_alone_;             // (num_links) the only link of its body
  std::vector<char> joint_hinge_;            // (num_joints) its ODE joint is a hinge
  std::vector<std::array<int, 2>> joint_axis_dof_;  // (num_joints) DOF on each ODE axis, -1: none
  std::vector<int> dof_ode_axis_;            // (num_dofs) axis in its ODE joint; -1: welded
  std::vector<dGeomID> part_geoms_;          // (num_parts) in the World's space
  std::vector<dJointID> joints_;             // (num_joints) owned by the World
  std::vector<dJointFeedback> feedback_;     // (num_joints) addresses handed to ODE: never resized
  WorldSnapshot step_start_;                 // lazy_motor_bounds: the state a step starts from
  Vec3 imu_offset_{};   // IMU site in the IMU link's frame
  Vec3 head_offset_{};  // head site in the head link's frame
  double torso_start_height_{0.0};
  double start_head_height_{0.0};
};

/// A BipedData's whole changing state: its World's bodies and clock, the joint force
/// feedback and the BipedState. Reused: no allocation after the first save.
struct BipedSnapshot {
  WorldSnapshot world;
  std::vector<dJointFeedback> feedback;
  BipedState state;
};

/// Saves `data`'s changing state into `snapshot`.
void save_biped(const BipedData& data, BipedSnapshot& snapshot);
/// Puts `data` into the state `snapshot` holds and canonicalises its space
/// (canonicalise_space): every BipedData of the same model and settings restored from one
/// snapshot steps bit for bit the same from there, whatever it did before. The restored
/// state may differ in the last bit from the one saved (restore_world), so a run that
/// restores at some step is reproducible, but not bit-identical to one that does not.
/// @pre `snapshot` was saved from a BipedData of the same model and settings.
void restore_biped(BipedData& data, const BipedSnapshot& snapshot);

/// Puts the robot back into the start pose at rest, clears commands (all hold), sensors,
/// energy and flags, and reseeds dRand (kQuick). @pre `data` was made from `model`.
void reset_biped(const ArticulatedModel& model, BipedData& data, std::uint64_t seed = 0);

/// Makes the robot's current pose its start for what is measured from the start: the head
/// height of the fall rule (start_head_height) and the torso height of the lift spring; the
/// energy count starts again at 0. For a start pose the servos reach after the robot is built
/// in the model's pose (all angles 0). @pre `data` was made from `model`.
void rebase_biped_start(const ArticulatedModel& model, BipedData& data);

/// Direction mode: `directions` (num_dofs) of -1, 0 or +1. @pre size and values as said.
void set_direction_commands(const ArticulatedModel& model, BipedData& data,
                            std::span<const int> directions);

/// Servo-target mode: target angles (num_dofs) in rad, clamped to the DOF's limits; a NaN
/// target holds that joint. @pre size num_dofs.
void set_servo_targets(const ArticulatedModel& model, BipedData& data,
                       std::span<const double> targets);

/// Torque mode: a torque (N m, num_dofs) applied about each DOF's axis in the next steps,
/// clamped to the DOF's max torque; a NaN torque servos that DOF to angle 0 instead (a
/// locked joint). @pre size num_dofs.
void set_joint_torques(const ArticulatedModel& model, BipedData& data,
                       std::span<const double> torques);

/// Adds a force impulse (N s, world frame) to `link`'s centre of mass, spread over the next
/// step (force = impulse / time_step). For tests and disturbance set-ups.
void push_link(const ArticulatedModel& model, BipedData& data, int link, const Vec3& impulse);

/// One step: motors, spring and push forces, world step, sensors, energy, fall check.
/// Returns kBlownUp (and does nothing more) once the physics has blown up.
StepStatus step_biped(const ArticulatedModel& model, BipedData& data);

/// The position `point` projected on the model's forward axis, m.
double forward_coordinate(const ArticulatedModel& model, const Vec3& point);

/// Where `link` faces in the floor plane: the angle from the model's forward axis to the
/// link's own forward axis (its body frame's image of `forward`) projected on the floor,
/// positive to the left, rad in (-pi, pi]. The torso's is the robot's heading.
double link_heading(const ArticulatedModel& model, const BipedData& data, int link);

/// The turn from heading `from` to heading `to` (both rad, e.g. link_heading's), wrapped into
/// [-pi, pi]: positive to the left.
double heading_turn(double from, double to);

}  // namespace evo::sim
