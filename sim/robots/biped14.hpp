#pragma once
// Biped14: one evaluation of Paper VI's 14-DOF biped (examples/cpg/models/biped14.model) on top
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
// or, welded (BipedOptions::welded_dofs), is no joint axis at all.
// Angle mode: the controller gives target angles and each joint's servo (BipedData's
// servo-target mode: a proportional velocity servo, or a PD regulator with
// BipedOptions::pd_stiffness > 0) follows them.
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

// Paper VI, Methods 1-3 (docs/papers/cpg.md).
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

/// The world the first biped14 walkers were evolved in (ours): 5 ms steps, QuickStep with 20
/// iterations, ODE's joint CFM, the bipeds' contact settings (biped_world_config).
/// cpg.biped14's own defaults (its physics group, sim/problems/params/cpg.proto) take 16
/// iterations with joint_cfm 1e-5 instead: the SOR converges faster with joints that give 18
/// µm under the robot's weight. Measured (docs/benchmarks.md): a 5 ms step is kept (6.25 ms
/// and 7.5 ms steps make the evolved walkers fall), and so are the link-link collisions (the
/// thigh capsules touch the pelvis when the hips flex; without those contacts Method 3's
/// phase 1 walker falls at 0.5 s).
WorldConfig biped14_world_config();

/// One biped14 evaluation: the BipedData plus supports, locks and Paper VI's sensors. The
/// model must outlive it; the DOF and link names of examples/cpg/models/biped14.model are
/// required (@throws InvalidInput naming the missing one).
class Biped14 {
 public:
  /// The world and the BipedData options as for any articulated robot (BipedData); welded
  /// DOFs (BipedOptions::welded_dofs) count as locked.
  Biped14(const ArticulatedModel& model, const WorldConfig& config, const BipedOptions& options,
          const SupportConfig& support, std::uint64_t seed = 0);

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
  std::vector<char> locked_;   // (num_dofs)
  std::vector<double> targets_;  // (num_dofs)
  bool support_active_{false};
  double dropped_at_{-1.0};
  int pelvis_{-1}, torso_{-1};
  std::array<int, 2> thigh_{-1, -1}, shank_{-1, -1};
};

}  // namespace evo::sim
