#pragma once
// World: one evaluation's ODE world, collision space and contact group, stepped with a
// fixed time step (TOOLCHAIN.md "ODE"). Every SimData owns exactly one World; nothing in it
// is shared between evaluations, so evaluations on different threads never touch the same
// ODE object.
//
// Determinism: `dWorldStep` is reproducible on its own; `dWorldQuickStep` draws from ODE's
// process-wide dRand, so a kQuick World seeds it (dRandSetSeed) on construction and on
// reset(). (A kStandard World leaves dRand alone: writing that global from several
// evaluating threads would be a data race for nothing.)
// Concurrent QuickStep worlds in one process are therefore *not* reproducible; robots that
// need determinism under threads use StepMethod::kStandard.
//
// Blow-up: after each step every registered body is checked; a NaN, a body beyond
// `position_bound` or one faster than `speed_bound` marks the step kBlownUp, and the caller ends the evaluation with a flagged
// result (docs/design.md invariant 3: a genome that explodes the physics never crashes a worker).

#include <ode/ode.h>

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <utility>
#include <vector>

namespace evo::sim {

/// Which ODE integrator steps the world.
enum class StepMethod {
  kStandard,  // dWorldStep: exact LCP (Dantzig), reproducible under threads
  kQuick,     // dWorldQuickStep: iterative SOR, faster for many joints, uses global dRand
};

/// Surface parameters of every contact joint the world creates.
struct ContactParameters {
  double friction{1.0};  // Coulomb mu
  double bounce{0.0};    // restitution, 0 = none
  double bounce_velocity{0.1};
  double soft_erp{0.2};
  double soft_cfm{1e-5};
};

/// Fixed settings of a world, part of an immutable model.
struct WorldConfig {
  double time_step{0.02};  // s
  StepMethod method{StepMethod::kStandard};
  int quick_step_iterations{20};  // kQuick only
  double quick_step_w{1.3};       // kQuick only: over-relaxation (ODE's default)
  // The world's CFM (dWorldSetCFM, ODE's double default), set by the robot once its joints
  // exist: ODE copies the world's CFM into a joint's rows when it makes the joint.
  double joint_cfm{1e-10};
  double gravity{-9.81};          // m/s^2 along z
  ContactParameters contact;
  int max_contacts_per_pair{4};
  double position_bound{1000.0};  // m: a body beyond |x|, |y| or |z| blew up
  double speed_bound{0.0};        // m/s: a body faster than this blew up (0: no bound)
};

/// An internal error ODE reported while stepping (its dDebug/dError handlers throw this
/// instead of aborting the process); step_world turns it into StepStatus::kBlownUp.
class PhysicsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Outcome of one step.
enum class StepStatus {
  kOk,
  kBlownUp,  // a NaN or a body beyond WorldConfig::position_bound: end the evaluation
};

/// The registered bodies' states (pose, velocities, accumulated force and torque), the
/// world's clock and the last step's touches: what restore_world needs to take a step again from the same start.
struct WorldSnapshot {
  std::vector<dReal> bodies;  // (19 num_bodies) reused: no allocation after the first save
  double time{0.0};
  std::uint64_t steps{0};
  int touches{0};
};

/// The ODE objects of one evaluation. Move-only: it owns ODE handles.
class World {
 public:
  World(const World&) = delete;
  World& operator=(const World&) = delete;
  World(World&& other) noexcept;
  World& operator=(World&& other) noexcept;

  /// Creates the world, a hash space for moving geoms, a simple space for static scenery
  /// (never collided with itself) and a contact group; initialises ODE once per process.
  explicit World(const WorldConfig& config, std::uint64_t seed = 0);
  ~World();

  dWorldID world() const { return world_; }
  /// Space of moving geoms; dynamic-dynamic and dynamic-static pairs collide in step().
  dSpaceID space() const { return space_; }
  /// Space of static scenery; static-static pairs are never tested.
  dSpaceID static_space() const { return static_space_; }

  /// Creates a body and registers it for the blow-up check.
  dBodyID add_body();
  std::size_t num_bodies() const { return bodies_.size(); }

  /// Reseeds dRand and clears contacts (bodies are reset by their owners).
  void reset(std::uint64_t seed);

  /// Marks `geom` as detect-only: its touches are counted in touches(), no contact joint.
  void set_detect_only(dGeomID geom);
  /// Lets geoms `a` and `b` collide although their bodies are joined by a joint (pairs of
  /// jointed bodies are skipped otherwise): for bodies that stand for several links.
  void collide_despite_joint(dGeomID a, dGeomID b);
  /// Touches of detect-only geoms found by the last step.
  int touches() const { return touches_; }

  double time() const { return time_; }
  std::uint64_t steps() const { return steps_; }

 private:
  friend StepStatus step_world(const WorldConfig& config, World& world);
  friend bool world_is_sane(const WorldConfig& config, const World& world);
  friend void save_world(const World& world, WorldSnapshot& snapshot);
  friend void restore_world(World& world, const WorldSnapshot& snapshot);
  friend void canonicalise_space(World& world);
  static void near_callback(void* data, dGeomID first, dGeomID second);
  void release();

  dWorldID world_{nullptr};
  dSpaceID space_{nullptr};
  dSpaceID static_space_{nullptr};
  dJointGroupID contacts_{nullptr};
  dThreadingImplementationID threading_{nullptr};
  bool abandoned_step_{false};        // an ODE internal error interrupted a step (see release())
  std::vector<dBodyID> bodies_;       // (num_bodies) registered for the blow-up check
  std::vector<dGeomID> detect_only_;  // (num_detect_only) few: searched linearly
  std::vector<std::pair<dGeomID, dGeomID>> jointed_pairs_;  // collide_despite_joint; few
  std::vector<dContact> contact_scratch_;        // (max_contacts_per_pair), reused every step
  std::vector<dGeomID> geom_order_;              // canonicalise_space: their fixed order
  const WorldConfig* stepping_config_{nullptr};  // set only during step_world
  int touches_{0};
  bool quick_{false};
  double time_{0.0};
  std::uint64_t steps_{0};
};

/// One step: collide (contact joints, detect-only touches), integrate, clear contacts,
/// check for blow-up. @pre `world` was built with `config`.
StepStatus step_world(const WorldConfig& config, World& world);

/// Saves the registered bodies and the clock into `snapshot`.
void save_world(const World& world, WorldSnapshot& snapshot);
/// Puts the registered bodies and the clock back as `snapshot` holds them. The orientation
/// goes through dBodySetQuaternion, which normalises it again: a restored world may differ
/// from the saved one in the last bit. @pre `snapshot` was saved from `world`.
void restore_world(World& world, const WorldSnapshot& snapshot);

/// Re-adds the registered bodies' geoms to the moving geoms' space in a fixed order: body
/// order, each body's geoms in its own list order, all before the static space. ODE's
/// hash space keeps its geoms in the order they last moved, and that order decides the order
/// in which contact pairs are found (and which geom of a pair comes first), so two worlds
/// whose bodies are equal can still step apart in the last bits. After restore_world and this
/// call, a step depends on the restored state only: every world restored from one snapshot
/// steps the same. Allocates nothing after the first call.
void canonicalise_space(World& world);

/// True if every registered body has finite state within `position_bound` and `speed_bound`.
bool world_is_sane(const WorldConfig& config, const World& world);

}  // namespace evo::sim
