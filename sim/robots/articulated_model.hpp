#pragma once
// ArticulatedModel: an articulated robot (links, their rigid-body parts and point masses,
// hinge and universal joints with motors, sensor sites) read from a text model file. It is
// immutable once parsed and shared const by every evaluation; each evaluation builds its own
// ODE bodies, geoms and joints from it (BipedData in sim/robots/biped.hpp).
//
// Terms. A *part* is one rigid-body primitive (a box or a capped cylinder) with a mass
// spread evenly over its volume. A *link* is one ODE body: one or more parts fused rigidly
// plus optional *point masses* (servos, batteries, a computer: mass without a shape). A
// joint connects two links; the joints form a tree over all links. A *DOF* is one motor
// axis: a hinge has one, a universal joint two (axis1 then axis2).
//
// File format: one directive per line, `#` starts a comment, lengths in metres, masses in
// kg, angles in degrees, speeds in degrees per second, torques in N m. Every position is
// the world position in the start pose, in which every link has the world's orientation
// (so all joint angles are 0 at the start); z is up. Fields after a directive's name are
// `key values...` pairs in any order.
//   name <word>                                    the model's label
//   forward <x> <y> <z>                            forward axis (normalised, in the floor
//                                                  plane)
//   link <name>                                    declares a link (an ODE body)
//   box <name> link <l> size <sx> <sy> <sz> mass <kg> at <x> <y> <z>
//   capsule <name> link <l> axis <x|y|z> radius <r> length <cylinder length between the
//           caps> mass <kg> at <x> <y> <z>
//   point_mass <name> link <l> mass <kg> at <x> <y> <z>
//   hinge <name> parent <l> child <l> anchor <x> <y> <z> axis <x> <y> <z>
//         limits <lo> <hi> speed <deg/s> torque <N m>
//   universal <name> parent <l> child <l> anchor <x> <y> <z> axis1 <x> <y> <z>
//         axis2 <x> <y> <z> limits1 <lo> <hi> limits2 <lo> <hi> speed1 <deg/s>
//         speed2 <deg/s> torque1 <N m> torque2 <N m>
//   imu <link> [at <x> <y> <z>]                    head IMU (default: the link's centre of
//                                                  mass)
//   head <link> at <x> <y> <z>                     the point whose height is the head height
//   torso <link>                                   where lift springs and pushes act
//   foot <left|right> <link> [<link>...]           the foot link (its accelerometer sits at
//                                                  its centre of mass), then other links that
//                                                  may touch the floor without a fall (toes)
//   fall_height_fraction <f>                       fallen when the head is below f times its
//                                                  start height (default 0.6)
// Joint conventions (ODE's): the parent is body 1, the child body 2; a DOF's angle is the
// rotation of the parent relative to the child about the axis (right-hand rule), and a
// positive motor speed increases it. DOFs are numbered in the order of the joint lines.
// After parsing the model is moved so that its lowest point is on the floor (z = 0) and the
// midpoint of the two feet links is at x = y = 0.
//
// Errors name the file, line and field: "biped.model:12: hinge left_knee: torque '-3' must
// be positive".

#include <array>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace evo::sim {

using Vec3 = std::array<double, 3>;

/// Shape of a rigid-body part.
enum class PartShape {
  kBox,      // size = edge lengths along x, y, z
  kCapsule,  // ODE capped cylinder: radius, cylinder length between the caps, along an axis
};

/// Kind of an articulated joint.
enum class JointType {
  kHinge,      // one DOF
  kUniversal,  // two DOFs: axis1 (fixed in the parent), axis2 (fixed in the child)
};

/// Which foot.
enum class Side { kLeft = 0, kRight = 1 };

/// The parsed, validated contents of a model file (see the file comment). Per-object arrays
/// are indexed by link, part, point mass, joint or DOF number as their shape comments say.
struct ArticulatedModel {
  std::string name;
  std::string source;           // file name, for messages
  Vec3 forward{1.0, 0.0, 0.0};  // unit vector in the floor plane

  // Links (ODE bodies).
  std::vector<std::string> link_name;      // (num_links)
  std::vector<double> link_mass;           // (num_links) kg: parts plus point masses
  std::vector<Vec3> link_center;           // (num_links) centre of mass in the start pose
  std::vector<bool> link_may_touch_floor;  // (num_links) feet and the extra foot links

  // Parts (rigid-body primitives with geoms).
  std::vector<std::string> part_name;  // (num_parts)
  std::vector<int> part_link;          // (num_parts)
  std::vector<PartShape> part_shape;   // (num_parts)
  std::vector<Vec3> part_size;         // (num_parts) box: sx, sy, sz; capsule: r, length, 0
  std::vector<int> part_axis;          // (num_parts) capsule axis 0 = x, 1 = y, 2 = z
  std::vector<double> part_mass;       // (num_parts) kg
  std::vector<Vec3> part_center;       // (num_parts) start pose

  // Point masses (servos, batteries, computer).
  std::vector<std::string> point_mass_name;  // (num_point_masses)
  std::vector<int> point_mass_link;          // (num_point_masses)
  std::vector<double> point_mass_mass;       // (num_point_masses) kg
  std::vector<Vec3> point_mass_position;     // (num_point_masses) start pose

  // Joints.
  std::vector<std::string> joint_name;  // (num_joints)
  std::vector<JointType> joint_type;    // (num_joints)
  std::vector<int> joint_parent;        // (num_joints) link, ODE body 1
  std::vector<int> joint_child;         // (num_joints) link, ODE body 2
  std::vector<Vec3> joint_anchor;       // (num_joints) start pose
  std::vector<Vec3> joint_axis1;        // (num_joints) unit
  std::vector<Vec3> joint_axis2;        // (num_joints) unit, universal only (else 0)
  std::vector<int> joint_first_dof;     // (num_joints)

  // DOFs (motor axes), in the order of the joint lines.
  std::vector<std::string> dof_name;    // (num_dofs) hinge: joint name; universal: name.1/.2
  std::vector<int> dof_joint;           // (num_dofs)
  std::vector<int> dof_axis;            // (num_dofs) 0 = axis1, 1 = axis2
  std::vector<double> dof_lower_limit;  // (num_dofs) rad
  std::vector<double> dof_upper_limit;  // (num_dofs) rad
  std::vector<double> dof_speed;        // (num_dofs) rad/s, the preset motor speed
  std::vector<double> dof_max_torque;   // (num_dofs) N m

  // Sensor sites.
  int imu_link{-1};
  Vec3 imu_position{};  // start pose
  int head_link{-1};
  Vec3 head_position{};  // start pose; its z is the start head height
  int torso_link{-1};
  std::array<int, 2> foot_link{-1, -1};  // (2) indexed by Side
  double fall_height_fraction{0.6};

  std::size_t num_links() const { return link_name.size(); }
  std::size_t num_parts() const { return part_name.size(); }
  std::size_t num_point_masses() const { return point_mass_name.size(); }
  std::size_t num_joints() const { return joint_name.size(); }
  std::size_t num_dofs() const { return dof_name.size(); }
  /// The DOFs of joint `j`: 1 for a hinge, 2 for a universal joint (joint_first_dof[j] on).
  int joint_dof_count(std::size_t j) const { return joint_type[j] == JointType::kHinge ? 1 : 2; }
  double total_mass() const;
  /// Height of the highest point of any part in the start pose (the robot's height).
  double height() const;
  /// Lowest point of part `part` in the start pose.
  double part_bottom(std::size_t part) const;
  /// Highest point of part `part` in the start pose.
  double part_top(std::size_t part) const;
  /// Index of the link, joint or DOF called `name`, or -1.
  int find_link(std::string_view wanted) const;
  int find_joint(std::string_view wanted) const;
  int find_dof(std::string_view wanted) const;
};

/// Parses model text; `source` names it in errors.
/// @throws InvalidInput "<source>:<line>: <directive> [<name>]: <what is wrong>", or
/// "<source>: <what is missing>" for whole-model checks (no feet, joints not a tree).
ArticulatedModel parse_articulated_model(std::string_view text, const std::string& source);

/// Reads and parses a model file; a relative name is looked up like every data file
/// (sim/data_files.hpp), e.g. "lgp-bipeds/models/biped26_adult.model".
/// @throws InvalidInput if it cannot be found, read or parsed.
ArticulatedModel load_articulated_model(const std::string& name);

}  // namespace evo::sim
