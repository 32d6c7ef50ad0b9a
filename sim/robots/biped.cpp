#include "sim/robots/biped.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "algorithms/contracts.hpp"

namespace evo::sim {
namespace {

// `value` clamped to DOF d's range less options.servo_stop_margin at each end (BipedOptions);
// a range narrower than two margins clamps to its middle.
double clamp_inside_stops(const ArticulatedModel& model, const BipedOptions& options, std::size_t d,
                          double value) {
  double lo = model.dof_lower_limit[d] + options.servo_stop_margin;
  double hi = model.dof_upper_limit[d] - options.servo_stop_margin;
  if (lo > hi) lo = hi = 0.5 * (model.dof_lower_limit[d] + model.dof_upper_limit[d]);
  return std::clamp(value, lo, hi);
}

// Radius of the sphere a point mass is given for ODE's mass routines: small enough that its
// own inertia is negligible against the parallel-axis term.
constexpr double kPointMassRadius = 0.005;

Vec3 to_vec3(const dReal* v) { return {v[0], v[1], v[2]}; }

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

// Sets a universal joint's axes without passing through parallel axes (ODE complains and
// computes a degenerate reference rotation in between): ODE starts from axis1 = x, axis2 = y.
void set_universal_axes(dJointID joint, const Vec3& axis1, const Vec3& axis2) {
  auto set1 = [&](const Vec3& a) { dJointSetUniversalAxis1(joint, a[0], a[1], a[2]); };
  auto set2 = [&](const Vec3& a) { dJointSetUniversalAxis2(joint, a[0], a[1], a[2]); };
  if (std::abs(axis1[1]) < 0.9) {  // axis1 is not along the default axis2 (y)
    set1(axis1);
    set2(axis2);
  } else if (std::abs(axis2[0]) < 0.9) {  // axis2 is not along the default axis1 (x)
    set2(axis2);
    set1(axis1);
  } else {  // (y, x): go through z
    set2({0.0, 0.0, 1.0});
    set1(axis1);
    set2(axis2);
  }
}

Vec3 minus(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }

double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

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

// The ODE mass of one link about its centre of mass, world-aligned axes (start pose).
dMass link_mass(const ArticulatedModel& model, std::size_t link) {
  dMass total;
  dMassSetZero(&total);
  const Vec3& center = model.link_center[link];
  for (std::size_t p = 0; p < model.num_parts(); ++p) {
    if (static_cast<std::size_t>(model.part_link[p]) != link) continue;
    dMass mass;
    const Vec3& size = model.part_size[p];
    if (model.part_shape[p] == PartShape::kBox) {
      dMassSetBoxTotal(&mass, model.part_mass[p], size[0], size[1], size[2]);
    } else {
      dMassSetCapsuleTotal(&mass, model.part_mass[p], model.part_axis[p] + 1, size[0], size[1]);
    }
    const Vec3 offset = minus(model.part_center[p], center);
    dMassTranslate(&mass, offset[0], offset[1], offset[2]);
    dMassAdd(&total, &mass);
  }
  for (std::size_t m = 0; m < model.num_point_masses(); ++m) {
    if (static_cast<std::size_t>(model.point_mass_link[m]) != link) continue;
    dMass mass;
    dMassSetSphereTotal(&mass, model.point_mass_mass[m], kPointMassRadius);
    const Vec3 offset = minus(model.point_mass_position[m], center);
    dMassTranslate(&mass, offset[0], offset[1], offset[2]);
    dMassAdd(&total, &mass);
  }
  // The parts were placed about the link's centre of mass: c is 0 up to rounding, and ODE
  // requires exactly the body origin.
  dMassTranslate(&total, -total.c[0], -total.c[1], -total.c[2]);
  return total;
}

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

// The actuation torques of an ODE joint about its axes (1 for a hinge, 2 for a universal
// joint) from its solved force `feedback`: the torque on the parent body minus the moment of
// the constraint force about the parent's centre of mass. Returns the number of axes.
std::size_t actuation_torques(bool hinge, dJointID joint, dBodyID parent,
                              const dJointFeedback& feedback, double torques[2]) {
  dVector3 anchor;
  dVector3 axes[2];
  if (hinge) {
    dJointGetHingeAnchor(joint, anchor);
    dJointGetHingeAxis(joint, axes[0]);
  } else {
    dJointGetUniversalAnchor(joint, anchor);
    dJointGetUniversalAxis1(joint, axes[0]);
    dJointGetUniversalAxis2(joint, axes[1]);
  }
  const Vec3 lever = minus(to_vec3(anchor), to_vec3(dBodyGetPosition(parent)));
  const Vec3 torque = minus(to_vec3(feedback.t1), cross(lever, to_vec3(feedback.f1)));
  const std::size_t count = hinge ? 1 : 2;
  for (std::size_t a = 0; a < count; ++a) torques[a] = dot(torque, to_vec3(axes[a]));
  return count;
}

// Sets one DOF's max motor torque only.
void set_motor_limit(dJointID joint, JointType type, int axis, double torque) {
  if (type == JointType::kHinge) {
    dJointSetHingeParam(joint, dParamFMax, torque);
  } else {
    dJointSetUniversalParam(joint, axis == 0 ? dParamFMax : dParamFMax2, torque);
  }
}

double dof_angle(dJointID joint, JointType type, int axis) {
  if (type == JointType::kHinge) return dJointGetHingeAngle(joint);
  return axis == 0 ? dJointGetUniversalAngle1(joint) : dJointGetUniversalAngle2(joint);
}

double dof_rate(dJointID joint, JointType type, int axis) {
  if (type == JointType::kHinge) return dJointGetHingeAngleRate(joint);
  return axis == 0 ? dJointGetUniversalAngle1Rate(joint) : dJointGetUniversalAngle2Rate(joint);
}

// Sets one DOF's motor CFM (ODE: the motor row's softness while the joint is off its stops).
void set_motor_cfm(dJointID joint, JointType type, int axis, double cfm) {
  if (type == JointType::kHinge) {
    dJointSetHingeParam(joint, dParamCFM, cfm);
  } else {
    dJointSetUniversalParam(joint, axis == 0 ? dParamCFM : dParamCFM2, cfm);
  }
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

WorldConfig biped_world_config(double time_step, StepMethod method, int quick_step_iterations) {
  WorldConfig config;
  config.time_step = time_step;
  config.method = method;
  config.quick_step_iterations = quick_step_iterations;
  config.gravity = -9.81;
  config.contact.friction = 1.0;
  config.contact.bounce = 0.0;
  config.contact.soft_erp = 0.2;
  config.contact.soft_cfm = 1e-5;
  config.max_contacts_per_pair = 4;
  config.position_bound = kBipedPositionBound;
  // No link of a walking or falling biped comes near 20 m/s (a 0.75 m robot falling over
  // reaches about 4 m/s); faster is the solver injecting energy, e.g. biped14's 2 m support
  // ends driven deep into the floor in one step, which launched a robot 27 m up at 23 m/s.
  config.speed_bound = kBipedSpeedBound;
  return config;
}

WorldConfig paper3_world_config() {
  return biped_world_config(kPaper3TimeStep, StepMethod::kQuick, 20);
}

WorldConfig paper2_world_config() {
  return biped_world_config(kPaper2TimeStep, StepMethod::kStandard);
}

// The ODE bodies: one per group of links that welded joints join (union-find), its mass the
// links' about their common centre of mass; the joints' ODE types and axes (BipedOptions::welded_dofs).
void BipedData::build_bodies(const ArticulatedModel& model, const std::vector<int>& welded_dofs) {
  // Welds: links joined by joints whose DOFs are all welded share a body (union-find).
  dof_ode_axis_.assign(model.num_dofs(), 0);
  for (const int d : welded_dofs) {
    EVO_DEMAND(d >= 0 && static_cast<std::size_t>(d) < model.num_dofs());
    dof_ode_axis_[static_cast<std::size_t>(d)] = -1;
  }
  std::vector<std::size_t> group(model.num_links());
  for (std::size_t l = 0; l < group.size(); ++l) group[l] = l;
  auto root = [&](std::size_t l) {
    while (group[l] != l) l = group[l] = group[group[l]];
    return l;
  };
  joint_hinge_.assign(model.num_joints(), 0);
  joint_axis_dof_.assign(model.num_joints(), {-1, -1});
  for (std::size_t j = 0; j < model.num_joints(); ++j) {
    const int first = model.joint_first_dof[j];
    const int count = model.joint_dof_count(j);
    int axis = 0;
    for (int d = first; d < first + count; ++d) {
      if (dof_ode_axis_[static_cast<std::size_t>(d)] < 0) continue;
      dof_ode_axis_[static_cast<std::size_t>(d)] = axis;
      joint_axis_dof_[j][static_cast<std::size_t>(axis++)] = d;
    }
    joint_hinge_[j] = axis == 1 ? 1 : 0;
    if (axis == 0) {
      group[root(static_cast<std::size_t>(model.joint_parent[j]))] =
          root(static_cast<std::size_t>(model.joint_child[j]));
    }
  }
  // One body per group, in the order of the groups' first links.
  link_body_.assign(model.num_links(), 0);
  link_offset_.assign(model.num_links(), Vec3{});
  link_alone_.assign(model.num_links(), 1);
  std::vector<int> group_body(model.num_links(), -1);
  for (std::size_t l = 0; l < model.num_links(); ++l) {
    const std::size_t r = root(l);
    if (group_body[r] < 0) {
      group_body[r] = static_cast<int>(bodies_.size());
      bodies_.push_back(world_.add_body());
    }
    link_body_[l] = static_cast<std::size_t>(group_body[r]);
  }
  body_start_.assign(bodies_.size(), Vec3{});
  for (std::size_t b = 0; b < bodies_.size(); ++b) {
    std::vector<std::size_t> links;
    for (std::size_t l = 0; l < model.num_links(); ++l) {
      if (link_body_[l] == b) links.push_back(l);
    }
    if (links.size() == 1) {
      const dMass mass = link_mass(model, links[0]);
      dBodySetMass(bodies_[b], &mass);
      body_start_[b] = model.link_center[links[0]];
      continue;
    }
    // The links' masses about their common centre of mass.
    std::vector<dMass> masses;
    double total_mass = 0.0;
    Vec3 center{};
    for (const std::size_t l : links) {
      masses.push_back(link_mass(model, l));
      total_mass += masses.back().mass;
      for (int k = 0; k < 3; ++k) center[k] += masses.back().mass * model.link_center[l][k];
    }
    for (int k = 0; k < 3; ++k) center[k] /= total_mass;
    dMass sum;
    dMassSetZero(&sum);
    for (std::size_t i = 0; i < links.size(); ++i) {
      const std::size_t l = links[i];
      dMass& mass = masses[i];
      link_offset_[l] = minus(model.link_center[l], center);
      link_alone_[l] = 0;
      dMassTranslate(&mass, link_offset_[l][0], link_offset_[l][1], link_offset_[l][2]);
      dMassAdd(&sum, &mass);
    }
    dMassTranslate(&sum, -sum.c[0], -sum.c[1], -sum.c[2]);
    dBodySetMass(bodies_[b], &sum);
    body_start_[b] = center;
  }
}

// ODE skips pairs of jointed bodies; a body standing for welded links keeps the model's
// pairs: parts of links that no model joint joins collide, as without welds.
void BipedData::keep_model_collision_pairs(const ArticulatedModel& model) {
  auto joined = [&](int a, int b) {
    for (std::size_t j = 0; j < model.num_joints(); ++j) {
      const int p = model.joint_parent[j], c = model.joint_child[j];
      if ((p == a && c == b) || (p == b && c == a)) return true;
    }
    return false;
  };
  auto jointed = [&](std::size_t a, std::size_t b) {
    for (std::size_t j = 0; j < model.num_joints(); ++j) {
      if (joints_[j] == nullptr) continue;
      const std::size_t p = link_body_[static_cast<std::size_t>(model.joint_parent[j])];
      const std::size_t c = link_body_[static_cast<std::size_t>(model.joint_child[j])];
      if ((p == a && c == b) || (p == b && c == a)) return true;
    }
    return false;
  };
  for (std::size_t p = 0; p < model.num_parts(); ++p) {
    for (std::size_t q = p + 1; q < model.num_parts(); ++q) {
      const int lp = model.part_link[p], lq = model.part_link[q];
      const std::size_t bp = link_body_[static_cast<std::size_t>(lp)];
      const std::size_t bq = link_body_[static_cast<std::size_t>(lq)];
      if (bp != bq && jointed(bp, bq) && !joined(lp, lq)) world_.collide_despite_joint(part_geoms_[p], part_geoms_[q]);
    }
  }
}

BipedData::~BipedData() = default;

BipedData::BipedData(const ArticulatedModel& model, const WorldConfig& config,
                     const BipedOptions& options, std::uint64_t seed)
    : model_(&model), config_(config), options_(options), world_(config, seed) {
  EVO_DEMAND(model.num_links() > 0 && model.num_joints() + 1 == model.num_links());
  // The floor.
  dCreatePlane(world_.static_space(), 0.0, 0.0, 1.0, 0.0);
  build_bodies(model, options.welded_dofs);
  part_geoms_.reserve(model.num_parts());
  for (std::size_t p = 0; p < model.num_parts(); ++p) {
    const Vec3& size = model.part_size[p];
    const dGeomID geom = model.part_shape[p] == PartShape::kBox
                             ? dCreateBox(world_.space(), size[0], size[1], size[2])
                             : dCreateCapsule(world_.space(), size[0], size[1]);
    const std::size_t b = link_body_[static_cast<std::size_t>(model.part_link[p])];
    dGeomSetBody(geom, bodies_[b]);
    const Vec3 offset = minus(model.part_center[p], body_start_[b]);
    dGeomSetOffsetPosition(geom, offset[0], offset[1], offset[2]);
    if (model.part_shape[p] == PartShape::kCapsule && model.part_axis[p] != 2) {
      // Turn the capsule's local z onto the world x (about y) or y (about x).
      dMatrix3 rotation;
      if (model.part_axis[p] == 0) {
        dRFromAxisAndAngle(rotation, 0.0, 1.0, 0.0, 0.5 * std::numbers::pi);
      } else {
        dRFromAxisAndAngle(rotation, 1.0, 0.0, 0.0, 0.5 * std::numbers::pi);
      }
      dGeomSetOffsetRotation(geom, rotation);
    }
    part_geoms_.push_back(geom);
  }
  // Bodies must be in the start pose before the joints are attached: ODE takes the pose at
  // attach time as angle 0.
  for (std::size_t b = 0; b < bodies_.size(); ++b) {
    const Vec3& center = body_start_[b];
    dBodySetPosition(bodies_[b], center[0], center[1], center[2]);
  }
  joints_.reserve(model.num_joints());
  feedback_.resize(model.num_joints());
  joint_force_.resize(model.num_joints());
  for (std::size_t j = 0; j < model.num_joints(); ++j) {
    const int free_dof = joint_axis_dof_[j][0];
    if (free_dof < 0) {  // welded away
      joints_.push_back(nullptr);
      continue;
    }
    const bool hinge = joint_hinge_[j] != 0;
    const dJointID joint = hinge ? dJointCreateHinge(world_.world(), nullptr)
                                 : dJointCreateUniversal(world_.world(), nullptr);
    dJointAttach(joint, bodies_[link_body_[static_cast<std::size_t>(model.joint_parent[j])]],
                 bodies_[link_body_[static_cast<std::size_t>(model.joint_child[j])]]);
    const Vec3& anchor = model.joint_anchor[j];
    const auto first = static_cast<std::size_t>(model.joint_first_dof[j]);
    if (hinge) {
      // A hinge, or a universal joint's free axis when the other is welded.
      const auto d = static_cast<std::size_t>(free_dof);
      const Vec3& axis = d == first ? model.joint_axis1[j] : model.joint_axis2[j];
      dJointSetHingeAnchor(joint, anchor[0], anchor[1], anchor[2]);
      dJointSetHingeAxis(joint, axis[0], axis[1], axis[2]);
      dJointSetHingeParam(joint, dParamLoStop, model.dof_lower_limit[d]);
      dJointSetHingeParam(joint, dParamHiStop, model.dof_upper_limit[d]);
    } else {
      const Vec3& axis1 = model.joint_axis1[j];
      const Vec3& axis2 = model.joint_axis2[j];
      dJointSetUniversalAnchor(joint, anchor[0], anchor[1], anchor[2]);
      set_universal_axes(joint, axis1, axis2);
      dJointSetUniversalParam(joint, dParamLoStop, model.dof_lower_limit[first]);
      dJointSetUniversalParam(joint, dParamHiStop, model.dof_upper_limit[first]);
      dJointSetUniversalParam(joint, dParamLoStop2, model.dof_lower_limit[first + 1]);
      dJointSetUniversalParam(joint, dParamHiStop2, model.dof_upper_limit[first + 1]);
    }
    dJointSetFeedback(joint, &feedback_[j]);
    joints_.push_back(joint);
  }
  if (bodies_.size() < model.num_links()) keep_model_collision_pairs(model);
  const auto imu = static_cast<std::size_t>(model.imu_link);
  const auto head = static_cast<std::size_t>(model.head_link);
  imu_offset_ = minus(model.imu_position, body_start_[link_body_[imu]]);
  head_offset_ = minus(model.head_position, body_start_[link_body_[head]]);
  start_head_height_ = model.head_position[2];
  torso_start_height_ = model.link_center[static_cast<std::size_t>(model.torso_link)][2];
  if (options.obstacle_height_fraction > 0.0) {
    // Foot height: the vertical extent of the left foot link's parts; front edge: the
    // farthest point of the links that may touch the floor (feet, toes) along the forward
    // axis.
    double bottom = 1e9;
    double top = -1e9;
    double front = -1e9;
    for (std::size_t p = 0; p < model.num_parts(); ++p) {
      const int link = model.part_link[p];
      if (!model.link_may_touch_floor[static_cast<std::size_t>(link)]) continue;
      if (link == model.foot_link[0]) {
        bottom = std::min(bottom, model.part_bottom(p));
        top = std::max(top, model.part_top(p));
      }
      const Vec3& c = model.part_center[p];
      const Vec3& s = model.part_size[p];
      const double reach =
          model.part_shape[p] == PartShape::kBox
              ? 0.5 * (std::abs(model.forward[0]) * s[0] + std::abs(model.forward[1]) * s[1])
              : s[0] + 0.5 * s[1];
      front = std::max(front, dot(c, model.forward) + reach);
    }
    const double height = options.obstacle_height_fraction * (top - bottom);
    const double along = front + options.obstacle_distance + 0.5 * options.obstacle_depth;
    const dGeomID box =
        dCreateBox(world_.static_space(), options.obstacle_depth, options.obstacle_width, height);
    dGeomSetPosition(box, along * model.forward[0], along * model.forward[1], 0.5 * height);
    dMatrix3 rotation;
    dRFromAxisAndAngle(rotation, 0.0, 0.0, 1.0, std::atan2(model.forward[1], model.forward[0]));
    dGeomSetRotation(box, rotation);
  }
  command_.assign(model.num_dofs(), 0.0);
  angle_.assign(model.num_dofs(), 0.0);
  previous_angle_.assign(model.num_dofs(), 0.0);
  rate_.assign(model.num_dofs(), 0.0);
  hold_angle_.assign(model.num_dofs(), 0.0);
  counted_angle_.assign(model.num_dofs(), 0.0);
  axial_torque_.assign(model.num_dofs(), 0.0);
  motor_limit_.assign(model.num_dofs(), 0.0);
  motor_free_.assign(model.num_dofs(), 0);
  motor_saturated_.assign(model.num_dofs(), 0);
  reset_biped(model, *this, seed);
  // The world's CFM once the joints exist, which keep the CFM they were made with in their
  // limit and motor rows (WorldConfig::joint_cfm).
  if (dWorldGetCFM(world_.world()) != config.joint_cfm) dWorldSetCFM(world_.world(), config.joint_cfm);
}

void BipedData::check(const ArticulatedModel& model) const {
  // A BipedData is tied to the model it was built from (its ODE objects mirror it).
  EVO_DEMAND(&model == model_);
}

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

void reset_biped(const ArticulatedModel& model, BipedData& data, std::uint64_t seed) {
  data.check(model);
  data.world_.reset(seed);
  const dMatrix3 identity = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0};
  for (std::size_t b = 0; b < data.bodies_.size(); ++b) {
    const dBodyID body = data.bodies_[b];
    const Vec3& center = data.body_start_[b];
    dBodySetPosition(body, center[0], center[1], center[2]);
    dBodySetRotation(body, identity);
    dBodySetLinearVel(body, 0.0, 0.0, 0.0);
    dBodySetAngularVel(body, 0.0, 0.0, 0.0);
    dBodySetForce(body, 0.0, 0.0, 0.0);
    dBodySetTorque(body, 0.0, 0.0, 0.0);
  }
  for (dJointFeedback& feedback : data.feedback_) feedback = dJointFeedback{};
  for (dJointFeedback& force : data.joint_force_) force = dJointFeedback{};
  data.mode_ = MotorMode::kDirection;
  std::fill(data.command_.begin(), data.command_.end(), 0.0);
  std::fill(data.angle_.begin(), data.angle_.end(), 0.0);
  std::fill(data.rate_.begin(), data.rate_.end(), 0.0);
  std::fill(data.hold_angle_.begin(), data.hold_angle_.end(), 0.0);
  std::fill(data.counted_angle_.begin(), data.counted_angle_.end(), 0.0);
  std::fill(data.axial_torque_.begin(), data.axial_torque_.end(), 0.0);
  std::fill(data.motor_saturated_.begin(), data.motor_saturated_.end(), 0);
  data.retaken_steps_ = 0;
  data.pushed_link_ = -1;
  data.start_head_height_ = model.head_position[2];
  data.torso_start_height_ = model.link_center[static_cast<std::size_t>(model.torso_link)][2];
  data.total_energy_ = 0.0;
  data.fallen_ = false;
  data.blown_up_ = false;
  data.read_sensors(model, true);
  data.step_energy_ = 0.0;
  data.total_energy_ = 0.0;
}

void rebase_biped_start(const ArticulatedModel& model, BipedData& data) {
  data.check(model);
  data.start_head_height_ = data.head_position_[2];
  data.torso_start_height_ = data.link_position(model.torso_link)[2];
  data.step_energy_ = 0.0;
  data.total_energy_ = 0.0;
}

void save_biped(const BipedData& data, BipedSnapshot& snapshot) {
  save_world(data.world_, snapshot.world);
  snapshot.feedback.assign(data.feedback_.begin(), data.feedback_.end());
  snapshot.state = static_cast<const BipedState&>(data);
}

void restore_biped(BipedData& data, const BipedSnapshot& snapshot) {
  EVO_DEMAND(snapshot.feedback.size() == data.feedback_.size());
  restore_world(data.world_, snapshot.world);
  canonicalise_space(data.world_);
  // Element by element: ODE holds the feedback structs' addresses.
  std::copy(snapshot.feedback.begin(), snapshot.feedback.end(), data.feedback_.begin());
  static_cast<BipedState&>(data) = snapshot.state;
}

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
