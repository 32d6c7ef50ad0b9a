#include "sim/world.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <mutex>
#include <string>
#include <utility>

#include "algorithms/contracts.hpp"

namespace evo::sim {
namespace {

// dInitODE2 once per process; ODE's per-thread data (collision caches) once per thread.
// ODE reports internal errors (e.g. "assertion !bSafeNormalize4Fault" when a body's
// orientation turns to NaN) through dDebug/dError, which abort the process after calling the
// handler. A handler that throws turns them into an exception that step_world catches: the
// evaluation ends as blown up and the process lives on (the world is destroyed after it).
[[noreturn]] void throw_physics_error(int number, const char* message, va_list arguments) {
  char text[512];
  std::vsnprintf(text, sizeof text, message, arguments);
  throw PhysicsError("ODE error " + std::to_string(number) + ": " + text);
}

void log_ode_message(int number, const char* message, va_list arguments) {
  char text[512];
  std::vsnprintf(text, sizeof text, message, arguments);
  spdlog::debug("ODE message {}: {}", number, text);
}

void ensure_ode_ready() {
  static std::once_flag once;
  std::call_once(once, [] {
    dInitODE2(0);
    dSetErrorHandler(&throw_physics_error);
    dSetDebugHandler(&throw_physics_error);
    dSetMessageHandler(&log_ode_message);
  });
  thread_local const bool thread_ready = dAllocateODEDataForThread(dAllocateMaskAll) != 0;
  (void)thread_ready;
}

bool finite3(const dReal* v) {
  return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}

}  // namespace

World::World(const WorldConfig& config, std::uint64_t seed) {
  ensure_ode_ready();
  world_ = dWorldCreate();
  dWorldSetGravity(world_, 0.0, 0.0, config.gravity);
  dWorldSetQuickStepNumIterations(world_, config.quick_step_iterations);
  // Set only when it differs from ODE's own default, so a default world is ODE's exactly.
  if (dWorldGetQuickStepW(world_) != config.quick_step_w) dWorldSetQuickStepW(world_, config.quick_step_w);
  // Each world gets its own threading implementation: the shared built-in one crashes when
  // several threads step worlds at once (TOOLCHAIN.md).
  threading_ = dThreadingAllocateSelfThreadedImplementation();
  dWorldSetStepThreadingImplementation(world_, dThreadingImplementationGetFunctions(threading_),
                                       threading_);
  space_ = dHashSpaceCreate(nullptr);
  static_space_ = dSimpleSpaceCreate(space_);
  dSpaceSetCleanup(static_space_, 1);
  contacts_ = dJointGroupCreate(0);
  contact_scratch_.resize(static_cast<std::size_t>(config.max_contacts_per_pair));
  quick_ = config.method == StepMethod::kQuick;
  if (quick_) dRandSetSeed(static_cast<unsigned long>(seed));
}

World::World(World&& other) noexcept { *this = std::move(other); }

World& World::operator=(World&& other) noexcept {
  if (this != &other) {
    release();
    world_ = std::exchange(other.world_, nullptr);
    space_ = std::exchange(other.space_, nullptr);
    static_space_ = std::exchange(other.static_space_, nullptr);
    contacts_ = std::exchange(other.contacts_, nullptr);
    threading_ = std::exchange(other.threading_, nullptr);
    abandoned_step_ = std::exchange(other.abandoned_step_, false);
    bodies_ = std::move(other.bodies_);
    detect_only_ = std::move(other.detect_only_);
    jointed_pairs_ = std::move(other.jointed_pairs_);
    contact_scratch_ = std::move(other.contact_scratch_);
    geom_order_ = std::move(other.geom_order_);
    touches_ = other.touches_;
    quick_ = other.quick_;
    time_ = other.time_;
    steps_ = other.steps_;
  }
  return *this;
}

World::~World() { release(); }

void World::release() {
  if (contacts_ != nullptr) dJointGroupDestroy(contacts_);
  if (space_ != nullptr) dSpaceDestroy(space_);  // cleanup mode: destroys its geoms too
  if (world_ != nullptr) {
    dWorldSetStepThreadingImplementation(world_, nullptr, nullptr);
    dWorldDestroy(world_);
  }
  // After an abandoned step (an ODE internal error) the threading implementation still holds
  // that step's jobs and cannot be freed: it is left behind (a few hundred bytes per event).
  if (threading_ != nullptr && !abandoned_step_) dThreadingFreeImplementation(threading_);
  abandoned_step_ = false;
  contacts_ = nullptr;
  space_ = nullptr;
  static_space_ = nullptr;
  world_ = nullptr;
  threading_ = nullptr;
  bodies_.clear();
}

dBodyID World::add_body() {
  const dBodyID body = dBodyCreate(world_);
  bodies_.push_back(body);
  return body;
}

void World::reset(std::uint64_t seed) {
  dJointGroupEmpty(contacts_);
  if (quick_) dRandSetSeed(static_cast<unsigned long>(seed));
  touches_ = 0;
  time_ = 0.0;
  steps_ = 0;
}

void World::set_detect_only(dGeomID geom) { detect_only_.push_back(geom); }

void World::collide_despite_joint(dGeomID a, dGeomID b) { jointed_pairs_.emplace_back(a, b); }

void World::near_callback(void* data, dGeomID first, dGeomID second) {
  World& self = *static_cast<World*>(data);
  if (dGeomIsSpace(first) || dGeomIsSpace(second)) {
    // The static space against a moving geom (never the static space against itself).
    dSpaceCollide2(first, second, data, &World::near_callback);
    return;
  }
  const dBodyID first_body = dGeomGetBody(first);
  const dBodyID second_body = dGeomGetBody(second);
  if (first_body == nullptr && second_body == nullptr) return;
  if (first_body != nullptr && second_body != nullptr &&
      dAreConnectedExcluding(first_body, second_body, dJointTypeContact) &&
      std::none_of(self.jointed_pairs_.begin(), self.jointed_pairs_.end(), [&](const auto& pair) {
        return (pair.first == first && pair.second == second) || (pair.first == second && pair.second == first);
      })) {
    return;
  }
  const WorldConfig& config = *self.stepping_config_;
  const int found = dCollide(first, second, config.max_contacts_per_pair,
                             &self.contact_scratch_[0].geom, sizeof(dContact));
  if (found == 0) return;
  const bool detect_only =
      std::find_if(self.detect_only_.begin(), self.detect_only_.end(), [&](dGeomID geom) {
        return geom == first || geom == second;
      }) != self.detect_only_.end();
  if (detect_only) {
    ++self.touches_;
    return;
  }
  for (int i = 0; i < found; ++i) {
    dContact& contact = self.contact_scratch_[static_cast<std::size_t>(i)];
    contact.surface.mode = dContactSoftERP | dContactSoftCFM | dContactApprox1;
    if (config.contact.bounce > 0.0) contact.surface.mode |= dContactBounce;
    contact.surface.mu = config.contact.friction;
    contact.surface.bounce = config.contact.bounce;
    contact.surface.bounce_vel = config.contact.bounce_velocity;
    contact.surface.soft_erp = config.contact.soft_erp;
    contact.surface.soft_cfm = config.contact.soft_cfm;
    const dJointID joint = dJointCreateContact(self.world_, self.contacts_, &contact);
    dJointAttach(joint, first_body, second_body);
  }
}

StepStatus step_world(const WorldConfig& config, World& world) {
  if (world.abandoned_step_) return StepStatus::kBlownUp;  // never step a broken world again
  world.touches_ = 0;
  world.stepping_config_ = &config;
  dSpaceCollide(world.space_, &world, &World::near_callback);
  world.stepping_config_ = nullptr;
  try {
    if (config.method == StepMethod::kQuick) {
      dWorldQuickStep(world.world_, config.time_step);
    } else {
      dWorldStep(world.world_, config.time_step);
    }
  } catch (const PhysicsError& error) {
    spdlog::debug("physics blew up at step {}: {}", world.steps_, error.what());
    // The step was abandoned half-way: its jobs stay queued on this world's threading
    // implementation, whose destructor would assert; the world is not stepped again.
    world.abandoned_step_ = true;
    dJointGroupEmpty(world.contacts_);
    return StepStatus::kBlownUp;
  }
  dJointGroupEmpty(world.contacts_);
  world.time_ += config.time_step;
  ++world.steps_;
  return world_is_sane(config, world) ? StepStatus::kOk : StepStatus::kBlownUp;
}

namespace {
// Position 3, quaternion 4, linear and angular velocity 3 + 3, force and torque 3 + 3.
constexpr std::size_t kSnapshotValuesPerBody = 19;
}  // namespace

void save_world(const World& world, WorldSnapshot& snapshot) {
  snapshot.bodies.resize(kSnapshotValuesPerBody * world.bodies_.size());
  dReal* out = snapshot.bodies.data();
  const auto put = [&out](const dReal* values, int count) {
    out = std::copy(values, values + count, out);
  };
  for (const dBodyID body : world.bodies_) {
    put(dBodyGetPosition(body), 3);
    put(dBodyGetQuaternion(body), 4);
    put(dBodyGetLinearVel(body), 3);
    put(dBodyGetAngularVel(body), 3);
    put(dBodyGetForce(body), 3);
    put(dBodyGetTorque(body), 3);
  }
  snapshot.time = world.time_;
  snapshot.steps = world.steps_;
  snapshot.touches = world.touches_;
}

void restore_world(World& world, const WorldSnapshot& snapshot) {
  EVO_DEMAND(snapshot.bodies.size() == kSnapshotValuesPerBody * world.bodies_.size());
  const dReal* in = snapshot.bodies.data();
  for (const dBodyID body : world.bodies_) {
    dBodySetPosition(body, in[0], in[1], in[2]);
    dBodySetQuaternion(body, in + 3);
    dBodySetLinearVel(body, in[7], in[8], in[9]);
    dBodySetAngularVel(body, in[10], in[11], in[12]);
    dBodySetForce(body, in[13], in[14], in[15]);
    dBodySetTorque(body, in[16], in[17], in[18]);
    in += kSnapshotValuesPerBody;
  }
  world.time_ = snapshot.time;
  world.steps_ = snapshot.steps;
  world.touches_ = snapshot.touches;
}

void canonicalise_space(World& world) {
  const dSpaceID space = world.space_;
  world.geom_order_.clear();
  for (const dBodyID body : world.bodies_) {
    for (dGeomID geom = dBodyGetFirstGeom(body); geom != nullptr; geom = dBodyGetNextGeom(geom)) {
      if (dGeomGetSpace(geom) == space) world.geom_order_.push_back(geom);
    }
  }
  // Re-added geoms go to the front, dirty, as ODE's hash space expects of moved geoms; the
  // static space stays behind them. (Re-adding it too trips ODE's AABB assertion.)
  for (const dGeomID geom : world.geom_order_) dSpaceRemove(space, geom);
  for (const dGeomID geom : world.geom_order_) dSpaceAdd(space, geom);
}

bool world_is_sane(const WorldConfig& config, const World& world) {
  for (const dBodyID body : world.bodies_) {
    const dReal* position = dBodyGetPosition(body);
    if (!finite3(position) || !finite3(dBodyGetLinearVel(body)) ||
        !finite3(dBodyGetAngularVel(body))) {
      return false;
    }
    for (int axis = 0; axis < 3; ++axis) {
      if (std::abs(position[axis]) > config.position_bound) return false;
    }
    if (config.speed_bound > 0.0) {
      const dReal* v = dBodyGetLinearVel(body);
      if (v[0] * v[0] + v[1] * v[1] + v[2] * v[2] > config.speed_bound * config.speed_bound) return false;
    }
  }
  return true;
}

}  // namespace evo::sim
