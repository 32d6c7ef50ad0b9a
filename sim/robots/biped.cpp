#include "sim/robots/biped.hpp"

// BipedData's construction (bodies, joints, collision set-up), reset, rebase, save and
// restore; the step is in biped_step.cpp, the sensors in biped_sensors.cpp.

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "algorithms/contracts.hpp"
#include "sim/robots/detail/biped_ode.hpp"

namespace evo::sim {
namespace {

using namespace detail;  // sim/robots/detail/biped_ode.hpp

// Radius of the sphere a point mass is given for ODE's mass routines: small enough that its
// own inertia is negligible against the parallel-axis term.
constexpr double kPointMassRadius = 0.005;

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

}  // namespace evo::sim
