#pragma once
// Biped14: one evaluation of Paper VI's 14-DOF biped (examples/models/biped14.model) on top
// of BipedData, with what Paper VI adds: mass-less posture supports, joints locked per phase,
// the sensors of its feedback network (foot touch, torso, thigh and lower-leg angles to the
// vertical) and the abort on hip-ground contact.
//
// Posture supports (Paper VI §III, Fig. 2): a rigid, mass-less frame fixed to the pelvis whose
// ends are small spheres (geoms on the pelvis body, so they add no mass) at `distance` m from
// the pelvis centre, horizontally, and `height` m above the ground in the start pose: four-point
// ends forward, backward, left and right; two-point ends left and right. The robot can tilt
// until an end touches the ground, about atan(height / distance). The ends collide with the
// floor only (ODE category bits: robot parts 4, support ends 2; parts never collide with
// ends). They stay for the whole run, for the first `seconds` (Method 3: 1 s), or until the
// pelvis falls below `hip_threshold` m once (Method 2); a dropped support is disabled for the
// rest of the run. Their contacts use the world's friction (Paper VI does not say; ours).
//
// Joint locking: a locked DOF is servoed to 0 (the start pose) whatever the controller asks,
// or, welded (Biped14Physics::welded_dofs), is no joint axis at all.
// Angle mode only: the controller gives target angles and each joint's servo (BipedData's
// servo-target mode: a proportional velocity servo, or a PD regulator with
// Biped14Physics::pd_stiffness > 0) follows them.
//
// Hip-ground contact (Paper VI: aborts an evaluation, so crawling does not pay): a link other
// than the feet comes within BipedOptions::fall_contact_height of the ground, or the head
// (top of the upper body) drops below half its start height: BipedData's fall rule with the
// model's fall_height_fraction 0.5.

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "sim/robots/biped.hpp"

namespace evo::sim {

/// Which posture support is fitted.
enum class SupportKind { kNone, kFourPoint, kTwoPoint };
/// How long a posture support stays.
enum class SupportDuration { kWholeRun, kFirstSeconds, kUntilHipBelow };

// Paper VI, Methods 1-3 (SPEC §8).
inline constexpr double kPaper6TwoPointHeight = 0.25;    // Method 2: 0.25 m high
inline constexpr double kPaper6TwoPointDistance = 2.0;   // 2 m out
inline constexpr double kPaper6Method3SupportSeconds = 1.0;
/// Radius of a support end (ours: small next to the heights, large enough for stable contact).
inline constexpr double kSupportEndRadius = 0.02;

/// A posture support: kind, geometry and when it goes.
struct SupportConfig {
  SupportKind kind{SupportKind::kNone};
  double height{kPaper6TwoPointHeight};    // m above the ground, start pose
  double distance{kPaper6TwoPointDistance};  // m from the pelvis centre, horizontally
  SupportDuration duration{SupportDuration::kWholeRun};
  double seconds{kPaper6Method3SupportSeconds};  // kFirstSeconds
  double hip_threshold{0.35};  // kUntilHipBelow: m, pelvis centre height (ours; start 0.475)
};

/// The solver and collision settings of a biped14 world (all ours; issue 5: the CPU of a
/// 40 s evaluation). The defaults are the fast world cpg.biped14 uses: 16 instead of 20
/// QuickStep iterations, made possible by joints a little softer than ODE's default
/// (CFM 1e-5 instead of 1e-10: the SOR converges faster; 18 µm of give under the robot's
/// weight). reference() is the world the walkers of the earlier sessions were evolved in.
/// Measured (docs/benchmarks.md): a 5 ms step is kept (6.25 ms and 7.5 ms steps make the evolved
/// walkers fall), and so are the link-link collisions (the thigh capsules touch the pelvis
/// when the hips flex; without those contacts Method 3's phase 1 walker falls at 0.5 s).
struct Biped14Physics {
  double time_step{0.005};          // s
  int iterations{16};               // QuickStep SOR iterations per step
  bool exact{false};                // dWorldStep (ODE's exact LCP) instead of QuickStep: no
                                    // solver noise, about 2x the CPU (docs/papers/cpg.md)
  double sor_w{1.3};                // QuickStep over-relaxation (ODE's default 1.3)
  int max_contacts{4};              // contact points per geom pair (a foot sole on the floor)
  double soft_erp{0.2};             // contact ERP
  double soft_cfm{1e-5};            // contact CFM
  double world_cfm{1e-5};           // joints' CFM (dWorldSetCFM; ODE's double default 1e-10)
  double world_erp{0.2};            // joints' ERP (dWorldSetERP; ODE's default 0.2)
  int hash_min_level{-3};           // the world's hash space cells: 2^level m (ODE's -3 .. 10)
  int hash_max_level{10};
  bool self_collision{true};        // link-link pairs collided (false: every link against the
                                    // floor and the support ends only)
  double stop_margin{0.035};        // servo set points kept this far inside the stops (rad, 2
                                    // degrees; BipedOptions::servo_stop_margin)
  /// The servos (angle mode): 0 = the proportional velocity servo; > 0 = PD regulators of
  /// this stiffness and pd_damping (BipedOptions::pd_stiffness, per unit of max torque).
  double pd_stiffness{0.0};         // 1/rad
  double pd_damping{0.1};           // s/rad
  bool pd_implicit_spring{false};   // BipedOptions::pd_implicit_spring
  /// DOFs welded at 0 for the whole run (BipedOptions::welded_dofs): ideal locks with fewer
  /// bodies and solver rows than locks servoed to 0 (Biped14::set_locked). Locked from the
  /// start; they cannot be unlocked.
  std::vector<int> welded_dofs;
  /// The settings of the earlier sessions: 20 iterations, ODE's joint CFM, set points on the
  /// stops.
  static Biped14Physics reference() {
    Biped14Physics p;
    p.iterations = 20;
    p.world_cfm = 1e-10;
    p.stop_margin = 0.0;
    return p;
  }
};

/// The world biped14 runs in (ours): 5 ms steps, QuickStep with 20 iterations, the bipeds'
/// contact settings (Biped14Physics::reference()).
WorldConfig biped14_world_config();
/// The world of `physics`: its step, iterations, contacts per pair and contact softness.
WorldConfig biped14_world_config(const Biped14Physics& physics);

/// One biped14 evaluation: the BipedData plus supports, locks and Paper VI's sensors. The
/// model must outlive it; the DOF and link names of examples/models/biped14.model are
/// required (@throws InvalidInput naming the missing one).
class Biped14 {
 public:
  /// `physics` gives the collision set-up (self_collision) and QuickStep's over-relaxation;
  /// its step, iterations and contacts take effect through `config`
  /// (biped14_world_config(physics)).
  Biped14(const ArticulatedModel& model, const WorldConfig& config, const SupportConfig& support,
          std::uint64_t seed = 0, const Biped14Physics& physics = Biped14Physics::reference());

  const ArticulatedModel& model() const { return *model_; }
  const BipedData& data() const { return data_; }

  /// Locks (true) or frees DOF `dof`. @pre dof < num_dofs.
  void set_locked(int dof, bool locked);
  bool locked(int dof) const { return locked_[static_cast<std::size_t>(dof)] != 0; }
  /// Angle mode: target angles (num_dofs, rad); locked DOFs get 0. @pre size num_dofs.
  void set_targets(std::span<const double> targets);
  /// Torque mode (Paper VI): joint torques (num_dofs, N m, clamped to each DOF's max); a
  /// locked DOF is servoed to 0 instead.
  void set_torques(std::span<const double> torques);
  /// A force impulse (N s, world frame) on `link`'s centre of mass over the next step.
  void push(int link, const Vec3& impulse) { push_link(*model_, data_, link, impulse); }
  /// One step: support drop rules, then the world step. kBlownUp as step_biped.
  StepStatus step();

  /// The support is fitted and not dropped yet.
  bool support_active() const { return support_active_; }
  /// Time the support was dropped (s), or -1.
  double support_dropped_at() const { return dropped_at_; }
  /// The support is active and one of its ends is on the ground (its sphere within
  /// BipedOptions::fall_contact_height of the floor).
  bool support_touching() const;
  /// A non-foot link is on the ground or the upper body is down: abort the evaluation.
  bool hip_on_ground() const { return data_.fallen(); }
  /// Pelvis centre height, m.
  double hip_height() const;
  /// Sagittal angle of a link's long axis to the vertical (rad, + leaning forward).
  double link_pitch(int link) const;
  double torso_angle() const { return link_pitch(torso_); }
  double thigh_angle(Side side) const { return link_pitch(thigh_[static_cast<std::size_t>(side)]); }
  double shank_angle(Side side) const { return link_pitch(shank_[static_cast<std::size_t>(side)]); }
  /// Touch sensor: the foot is on the ground.
  bool foot_contact(Side side) const { return data_.foot_on_floor(side); }

 private:
  void drop_support();

  const ArticulatedModel* model_;
  SupportConfig support_;
  BipedData data_;
  std::vector<dGeomID> ends_;  // support ends (geoms on the pelvis, in the world's space)
  dSpaceID robot_space_{nullptr};  // !self_collision: the links' geoms (owned by the world's space)
  std::vector<char> locked_;   // (num_dofs)
  std::vector<double> targets_;  // (num_dofs)
  bool support_active_{false};
  double dropped_at_{-1.0};
  int pelvis_{-1}, torso_{-1};
  std::array<int, 2> thigh_{-1, -1}, shank_{-1, -1};
};

}  // namespace evo::sim
