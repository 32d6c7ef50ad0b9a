// Paper VI's biped14: the model's structure, standing with held joints, the posture supports
// (hold the robot up when pushed; appear and disappear as configured), joint locking, the
// feedback sensors and the hip-ground abort.
#include "sim/robots/biped14.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

namespace evo::sim {
namespace {

const ArticulatedModel& model() {
  static const ArticulatedModel m =
      load_articulated_model(std::string(EVO_TEST_SOURCE_DIR) + "/examples/cpg/models/biped14.model");
  return m;
}

int steps(double seconds) { return static_cast<int>(std::lround(seconds / biped14_world_config().time_step)); }

// Runs `seconds`; returns false if the physics blew up.
bool run(Biped14& robot, double seconds) {
  for (int i = 0; i < steps(seconds); ++i) {
    if (robot.step() != StepStatus::kOk) return false;
  }
  return true;
}

// A sideways shove of the upper body hard enough to topple the unsupported robot.
void robot_shove(Biped14& robot) { robot.push(robot.model().find_link("torso"), {0.0, 6.0, 0.0}); }

TEST(Biped14Model, HasPaper6MassHeightHipsAndFourteenDofs) {
  const ArticulatedModel& m = model();
  EXPECT_EQ(m.num_dofs(), 14u);
  EXPECT_NEAR(m.total_mass(), 7.0, 1e-9);
  EXPECT_NEAR(m.height(), 0.75, 1e-9);
  EXPECT_NEAR(m.joint_anchor[static_cast<std::size_t>(m.find_joint("left_hip"))][2], 0.45, 1e-9);
  EXPECT_NEAR(m.joint_anchor[static_cast<std::size_t>(m.find_joint("right_hip"))][2], 0.45, 1e-9);
  for (const char* dof : {"waist.1", "waist.2", "left_hip.1", "left_hip.2", "left_hip3", "left_knee",
                          "left_ankle.1", "left_ankle.2", "right_hip.1", "right_hip.2", "right_hip3",
                          "right_knee", "right_ankle.1", "right_ankle.2"}) {
    EXPECT_GE(m.find_dof(dof), 0) << dof;
  }
}

TEST(Biped14Standing, HoldingItsJointsItStandsUprightWithBothFeetDown) {
  Biped14 robot(model(), biped14_world_config(), BipedOptions{}, {});
  ASSERT_TRUE(run(robot, 5.0));
  EXPECT_FALSE(robot.hip_on_ground());
  EXPECT_NEAR(robot.hip_height(), 0.475, 0.01);
  EXPECT_TRUE(robot.foot_contact(Side::kLeft));
  EXPECT_TRUE(robot.foot_contact(Side::kRight));
  EXPECT_NEAR(robot.torso_angle(), 0.0, 0.02);
  EXPECT_NEAR(robot.thigh_angle(Side::kLeft), 0.0, 0.02);
}

TEST(Biped14Supports, AFourPointSupportKeepsAShovedRobotUpThatFallsWithout) {
  Biped14 bare(model(), biped14_world_config(), BipedOptions{}, {});
  robot_shove(bare);
  ASSERT_TRUE(run(bare, 3.0));
  EXPECT_TRUE(bare.hip_on_ground());

  SupportConfig four_point;  // Method 1's (0.1 m, 1 m)
  four_point.kind = SupportKind::kFourPoint;
  four_point.height = 0.1;
  four_point.distance = 1.0;
  Biped14 supported(model(), biped14_world_config(), BipedOptions{}, four_point);
  EXPECT_TRUE(supported.support_active());
  robot_shove(supported);
  ASSERT_TRUE(run(supported, 3.0));
  EXPECT_FALSE(supported.hip_on_ground());
  EXPECT_TRUE(supported.support_active());
  EXPECT_GT(supported.hip_height(), 0.4);
}

TEST(Biped14Supports, ASupportForTheFirstSecondIsGoneAfterIt) {
  SupportConfig first_second;
  first_second.kind = SupportKind::kFourPoint;
  first_second.height = 0.1;
  first_second.distance = 1.0;
  first_second.duration = SupportDuration::kFirstSeconds;
  first_second.seconds = 1.0;
  Biped14 robot(model(), biped14_world_config(), BipedOptions{}, first_second);
  ASSERT_TRUE(run(robot, 0.5));
  EXPECT_TRUE(robot.support_active());
  ASSERT_TRUE(run(robot, 0.6));
  EXPECT_FALSE(robot.support_active());
  EXPECT_NEAR(robot.support_dropped_at(), 1.0, 0.006);
  robot_shove(robot);  // no support any more: it falls
  ASSERT_TRUE(run(robot, 3.0));
  EXPECT_TRUE(robot.hip_on_ground());
}

TEST(Biped14Supports, ASupportDroppedWhenTheHipFallsBelowTheThresholdStaysDropped) {
  SupportConfig until;  // Method 2: two-point, dropped for the rest of the run
  until.kind = SupportKind::kTwoPoint;
  until.duration = SupportDuration::kUntilHipBelow;
  until.hip_threshold = 0.3;  // standing: the pelvis stays at 0.475
  Biped14 standing(model(), biped14_world_config(), BipedOptions{}, until);
  ASSERT_TRUE(run(standing, 2.0));
  EXPECT_TRUE(standing.support_active());

  // The two-point support holds sideways only: shoved, the robot sags and topples backwards,
  // its hip passes the threshold and the support goes for good.
  Biped14 shoved(model(), biped14_world_config(), BipedOptions{}, until);
  robot_shove(shoved);
  ASSERT_TRUE(run(shoved, 3.0));
  EXPECT_FALSE(shoved.support_active());
  const double dropped = shoved.support_dropped_at();
  EXPECT_GT(dropped, 0.0);
  EXPECT_LT(shoved.hip_height(), 0.3);
  ASSERT_TRUE(run(shoved, 0.5));
  EXPECT_EQ(shoved.support_dropped_at(), dropped);
}

TEST(Biped14Joints, ALockedJointStaysAtZeroWhatEverItIsAsked) {
  SupportConfig four;
  four.kind = SupportKind::kFourPoint;
  four.height = 0.3;
  Biped14 robot(model(), biped14_world_config(), BipedOptions{}, four);
  const int knee = model().find_dof("left_knee");
  const int other = model().find_dof("right_knee");
  robot.set_locked(knee, true);
  std::vector<double> bend(model().num_dofs(), 0.0);
  bend[static_cast<std::size_t>(knee)] = 0.5;
  bend[static_cast<std::size_t>(other)] = 0.5;
  robot.set_targets(bend);
  ASSERT_TRUE(run(robot, 1.0));
  EXPECT_NEAR(robot.data().joint_angle()[static_cast<std::size_t>(knee)], 0.0, 0.03);
  EXPECT_NEAR(robot.data().joint_angle()[static_cast<std::size_t>(other)], 0.5, 0.05);
}

// Method 3's phase-1 locks: hip roll, hip yaw and both ankle axes of each leg.
std::vector<int> phase1_locks() {
  std::vector<int> dofs;
  for (const char* name : {"left_hip.2", "right_hip.2", "left_hip3", "right_hip3", "left_ankle.1",
                           "left_ankle.2", "right_ankle.1", "right_ankle.2"}) {
    dofs.push_back(model().find_dof(name));
  }
  return dofs;
}

TEST(Biped14Welds, WeldingPhaseOnesLocksLeavesSixBodiesOfTheSameMass) {
  BipedOptions options;
  options.welded_dofs = phase1_locks();
  Biped14 robot(model(), biped14_world_config(), options, {});
  // feet with shanks, thighs with hip blocks, pelvis, torso.
  EXPECT_EQ(robot.data().num_bodies(), 6u);
  double mass = 0.0;
  for (std::size_t b = 0; b < robot.data().num_bodies(); ++b) {
    dMass m;
    dBodyGetMass(robot.data().body_at(b), &m);
    mass += m.mass;
  }
  EXPECT_NEAR(mass, 7.0, 1e-9);
  // Each link's own centre of mass is where the model puts it.
  for (std::size_t l = 0; l < model().num_links(); ++l) {
    const Vec3 p = robot.data().link_position(static_cast<int>(l));
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(p[k], model().link_center[l][k], 1e-12) << l;
  }
  for (const int dof : phase1_locks()) {
    EXPECT_TRUE(robot.data().welded(dof));
    EXPECT_TRUE(robot.locked(dof));
  }
  EXPECT_FALSE(robot.data().welded(model().find_dof("left_hip.1")));
  // Torque mode: the free DOFs move, the welded ones read 0.
  std::vector<double> torques(model().num_dofs(), 5.0);
  robot.set_torques(torques);
  ASSERT_TRUE(run(robot, 0.3));
  EXPECT_GT(std::abs(robot.data().joint_angle()[static_cast<std::size_t>(model().find_dof("left_knee"))]), 0.05);
  for (const int dof : phase1_locks()) EXPECT_EQ(robot.data().joint_angle()[static_cast<std::size_t>(dof)], 0.0);
}

// Two robots in the exact world without gravity (no load on the servos) that followed
// `targets` for `seconds`: Method 3's phase-1 locks servoed to 0 (first), and welded (second).
std::pair<std::unique_ptr<Biped14>, std::unique_ptr<Biped14>> servoed_and_welded(const std::vector<double>& targets,
                                                                                double seconds) {
  const BipedOptions servoed;
  BipedOptions welded;
  welded.welded_dofs = phase1_locks();
  WorldConfig weightless = biped14_world_config();
  weightless.method = StepMethod::kStandard;
  weightless.gravity = 0.0;
  auto a = std::make_unique<Biped14>(model(), weightless, servoed, SupportConfig{});
  auto b = std::make_unique<Biped14>(model(), weightless, welded, SupportConfig{});
  for (const int dof : phase1_locks()) a->set_locked(dof, true);
  a->set_targets(targets);
  b->set_targets(targets);
  EXPECT_TRUE(run(*a, seconds));
  EXPECT_TRUE(run(*b, seconds));
  return {std::move(a), std::move(b)};
}

// The welded robot and the robot with the same DOFs servoed to 0 take the same pose: the
// hips flexed (their pitch left as hinges of universal joints), the knees bent, the upper body
// bent forward and sideways, without gravity so that no load is on the servos.
TEST(Biped14Welds, AWeldedRobotTakesThePoseOfTheServoLockedOne) {
  std::vector<double> targets(model().num_dofs(), 0.0);
  targets[static_cast<std::size_t>(model().find_dof("left_hip.1"))] = -0.15;
  targets[static_cast<std::size_t>(model().find_dof("right_hip.1"))] = -0.15;
  targets[static_cast<std::size_t>(model().find_dof("left_knee"))] = 0.5;
  targets[static_cast<std::size_t>(model().find_dof("right_knee"))] = 0.5;
  targets[static_cast<std::size_t>(model().find_dof("waist.1"))] = 0.2;
  targets[static_cast<std::size_t>(model().find_dof("waist.2"))] = 0.1;
  targets[static_cast<std::size_t>(model().find_dof("left_ankle.1"))] = 0.3;  // locked: ignored
  const auto [servoed, welded] = servoed_and_welded(targets, 2.0);
  const Biped14& a = *servoed;
  const Biped14& b = *welded;
  for (const char* name : {"left_hip.1", "right_hip.1", "left_knee", "right_knee", "waist.1", "waist.2"}) {
    const auto d = static_cast<std::size_t>(model().find_dof(name));
    EXPECT_NEAR(b.data().joint_angle()[d], targets[d], 0.02) << name;
    EXPECT_NEAR(b.data().joint_angle()[d], a.data().joint_angle()[d], 0.02) << name;
  }
  for (const int dof : phase1_locks()) {
    EXPECT_EQ(b.data().joint_angle()[static_cast<std::size_t>(dof)], 0.0);
    EXPECT_NEAR(a.data().joint_angle()[static_cast<std::size_t>(dof)], 0.0, 0.01);
  }
  // The robots float off (the floor's contacts push them up at the start): every link's
  // place in the pelvis's frame.
  const int pelvis = model().find_link("pelvis");
  auto in_pelvis_frame = [&](const Biped14& robot, std::size_t link) {
    const Vec3 p = robot.data().link_position(static_cast<int>(link));
    const Vec3 o = robot.data().link_position(pelvis);
    dVector3 local;
    dBodyVectorFromWorld(robot.data().body(pelvis), p[0] - o[0], p[1] - o[1], p[2] - o[2], local);
    return Vec3{local[0], local[1], local[2]};
  };
  for (std::size_t l = 0; l < model().num_links(); ++l) {
    const Vec3 pa = in_pelvis_frame(a, l);
    const Vec3 pb = in_pelvis_frame(b, l);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(pb[k], pa[k], 0.005) << model().link_name[l] << " " << k;
  }
}

// Welding the hip block into the thigh leaves the thigh jointed to the pelvis in ODE, which
// skips jointed pairs; the model's pair (thigh, pelvis) must still collide: the thigh capsule
// stops a deep hip flexion at the pelvis as it does without welds.
TEST(Biped14Welds, AWeldedThighStillMeetsThePelvis) {
  std::vector<double> targets(model().num_dofs(), 0.0);
  const auto hip = static_cast<std::size_t>(model().find_dof("left_hip.1"));
  targets[hip] = -0.6;
  const auto [servoed, welded] = servoed_and_welded(targets, 1.0);
  const Biped14& a = *servoed;
  const Biped14& b = *welded;
  EXPECT_GT(a.data().joint_angle()[hip], -0.3);
  EXPECT_NEAR(b.data().joint_angle()[hip], a.data().joint_angle()[hip], 0.03);
}

TEST(Biped14Sensors, LinkPitchFollowsALeaningTorso) {
  SupportConfig four;
  four.kind = SupportKind::kFourPoint;
  four.height = 0.3;
  Biped14 robot(model(), biped14_world_config(), BipedOptions{}, four);
  std::vector<double> lean(model().num_dofs(), 0.0);
  const int waist = model().find_dof("waist.1");
  lean[static_cast<std::size_t>(waist)] = -0.3;
  robot.set_targets(lean);
  ASSERT_TRUE(run(robot, 1.0));
  // The waist angle is the pelvis' rotation relative to the torso: the torso leans by the
  // opposite amount relative to the (nearly upright) pelvis.
  const double pelvis = robot.link_pitch(model().find_link("pelvis"));
  EXPECT_NEAR(std::abs(robot.torso_angle() - pelvis), 0.3, 0.03);
}

// The pelvis' horizontal travel from 1 s to `seconds` of the robot holding `pose` (angle-mode
// targets) in `world` with `options`, and the largest step of the left knee's angle after the first second.
struct Held {
  double travel{0.0};
  double knee_jump{0.0};
  bool fell{false};
};
Held hold_pose(const std::vector<double>& pose, double seconds, const WorldConfig& world,
               const BipedOptions& options) {
  Biped14 robot(model(), world, options, {});
  robot.set_targets(pose);
  const int pelvis = model().find_link("pelvis");
  const auto knee = static_cast<std::size_t>(model().find_dof("left_knee"));
  const dReal* p = dBodyGetPosition(robot.data().body(pelvis));
  double x0 = p[0], y0 = p[1];
  Held held;
  double last = robot.data().joint_angle()[knee];
  for (int i = 0; i < steps(seconds); ++i) {
    EXPECT_EQ(robot.step(), StepStatus::kOk);
    if (i == steps(1.0)) {  // from when the pose is reached
      x0 = p[0];
      y0 = p[1];
    }
    const double a = robot.data().joint_angle()[knee];
    if (i > steps(1.0)) held.knee_jump = std::max(held.knee_jump, std::abs(a - last));
    last = a;
    if (robot.hip_on_ground()) {
      held.fell = true;
      break;
    }
  }
  p = dBodyGetPosition(robot.data().body(pelvis));
  held.travel = std::hypot(p[0] - x0, p[1] - y0);
  return held;
}

TEST(Biped14Servos, APoseHeldWithTheKneesCommandedPastTheirStopStaysWhereItStands) {
  std::vector<double> pose(model().num_dofs(), 0.0);
  for (const char* dof : {"left_hip.1", "right_hip.1"}) pose[static_cast<std::size_t>(model().find_dof(dof))] = -0.25;
  for (const char* dof : {"left_knee", "right_knee"}) pose[static_cast<std::size_t>(model().find_dof(dof))] = -0.25;
  // The default world keeps servo set points 2 degrees inside the stops: the knees rest
  // beside theirs and the robot stands (3 mm of creep in 19 s).
  WorldConfig fast = biped14_world_config();
  fast.quick_step_iterations = 16;
  fast.joint_cfm = 1e-5;
  BipedOptions inside_stops;
  inside_stops.servo_stop_margin = 0.035;
  const Held held = hold_pose(pose, 20.0, fast, inside_stops);
  EXPECT_FALSE(held.fell);
  EXPECT_LT(held.travel, 0.01);
  EXPECT_LT(held.knee_jump, 0.01);
  // Set points on the stops (the reference world of the earlier walkers): ODE drives a motor
  // on a stop with its full torque, the knees chatter and the held pose travels metres.
  const Held on_stops = hold_pose(pose, 20.0, biped14_world_config(), BipedOptions{});
  EXPECT_GT(on_stops.travel, 1.0);
  EXPECT_GT(on_stops.knee_jump, 0.1);
}

}  // namespace
}  // namespace evo::sim
