#include "sim/robots/articulated_model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "algorithms/contracts.hpp"

namespace evo::sim {
namespace {

constexpr double kDegree = std::numbers::pi / 180.0;

// Two feet and a body on two ankle joints, written as a file would be, lifted 1 cm above
// the floor and shifted 1 m along x so the parser's placement shows.
const char* const kTiny = R"(# a tiny robot
name tiny
forward 0 1 0

link left_foot            # comment after a directive
box left_sole link left_foot size 0.2 0.1 0.02 mass 1 at 1 0.1 0.02
link right_foot
box right_sole link right_foot size 0.2 0.1 0.02 mass 1 at 1 -0.1 0.02
link body
capsule trunk link body axis z radius 0.05 length 0.3 mass 2 at 1 0 0.3
point_mass battery link body mass 2 at 1.1 0 0.3

universal left_ankle parent left_foot child body anchor 1 0.1 0.05 axis1 1 0 0 axis2 0 1 0 limits1 -30 30 limits2 -45 45 speed1 60 speed2 90 torque1 2 torque2 3
hinge right_ankle parent right_foot child body anchor 1 -0.1 0.05 axis 0 2 0 limits -10 20 speed 45 torque 4
imu body
head body at 1 0 0.5
torso body
foot left left_foot
foot right right_foot
fall_height_fraction 0.5
)";

std::string replace(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// The message of the InvalidInput that parsing `text` throws ("" if none).
std::string parse_error(const std::string& text) {
  try {
    parse_articulated_model(text, "m.model");
  } catch (const InvalidInput& error) {
    return error.what();
  }
  return "";
}

TEST(ArticulatedModel, ParsesLinksPartsJointsAndSites) {
  const ArticulatedModel model = parse_articulated_model(kTiny, "tiny.model");
  EXPECT_EQ(model.name, "tiny");
  EXPECT_EQ(model.num_links(), 3u);
  EXPECT_EQ(model.num_parts(), 3u);
  EXPECT_EQ(model.num_point_masses(), 1u);
  EXPECT_EQ(model.num_joints(), 2u);
  ASSERT_EQ(model.num_dofs(), 3u);
  EXPECT_EQ(model.dof_name[0], "left_ankle.1");
  EXPECT_EQ(model.dof_name[1], "left_ankle.2");
  EXPECT_EQ(model.dof_name[2], "right_ankle");
  EXPECT_EQ(model.joint_type[0], JointType::kUniversal);
  EXPECT_EQ(model.joint_type[1], JointType::kHinge);
  EXPECT_EQ(model.joint_first_dof[1], 2);
  EXPECT_DOUBLE_EQ(model.dof_lower_limit[1], -45.0 * kDegree);
  EXPECT_DOUBLE_EQ(model.dof_upper_limit[2], 20.0 * kDegree);
  EXPECT_DOUBLE_EQ(model.dof_speed[1], 90.0 * kDegree);
  EXPECT_DOUBLE_EQ(model.dof_max_torque[2], 4.0);
  // Axes are normalised.
  EXPECT_DOUBLE_EQ(model.joint_axis1[1][1], 1.0);
  EXPECT_EQ(model.part_shape[2], PartShape::kCapsule);
  EXPECT_EQ(model.part_axis[2], 2);
  EXPECT_EQ(model.foot_link[0], model.find_link("left_foot"));
  EXPECT_EQ(model.imu_link, model.find_link("body"));
  EXPECT_DOUBLE_EQ(model.fall_height_fraction, 0.5);
  EXPECT_DOUBLE_EQ(model.forward[1], 1.0);
  EXPECT_DOUBLE_EQ(model.total_mass(), 6.0);
}

TEST(ArticulatedModel, PointMassesMoveTheLinkCentreOfMass) {
  const ArticulatedModel model = parse_articulated_model(kTiny, "tiny.model");
  const auto body = static_cast<std::size_t>(model.find_link("body"));
  EXPECT_DOUBLE_EQ(model.link_mass[body], 4.0);
  // Trunk at x = 0, battery at x = 0.1 (after centring the feet at the origin): 0.05.
  EXPECT_NEAR(model.link_center[body][0], 0.05, 1e-12);
  // Without `at`, the IMU sits at its link's centre of mass.
  EXPECT_NEAR(model.imu_position[0], 0.05, 1e-12);
}

TEST(ArticulatedModel, StartPoseStandsOnTheFloorWithTheFeetAtTheOrigin) {
  const ArticulatedModel model = parse_articulated_model(kTiny, "tiny.model");
  // Written with the soles 1 cm above the floor, 1 m along x.
  EXPECT_NEAR(model.part_bottom(0), 0.0, 1e-12);
  EXPECT_NEAR(model.part_bottom(1), 0.0, 1e-12);
  EXPECT_NEAR(model.link_center[0][0], 0.0, 1e-12);
  EXPECT_NEAR(model.link_center[0][1] + model.link_center[1][1], 0.0, 1e-12);
  EXPECT_NEAR(model.joint_anchor[1][2], 0.04, 1e-12);
  EXPECT_NEAR(model.head_position[2], 0.49, 1e-12);
  // The capsule: centre 0.29, half length 0.15 + radius 0.05.
  EXPECT_NEAR(model.height(), 0.49, 1e-12);
}

TEST(ArticulatedModel, ErrorsNameTheLineAndTheField) {
  EXPECT_EQ(parse_error(replace(kTiny, "torque 4", "torque -3")),
            "m.model:14: hinge right_ankle: torque '-3' must be positive");
  EXPECT_EQ(parse_error(replace(kTiny, "mass 2 at 1 0 0.3", "mass two at 1 0 0.3")),
            "m.model:10: capsule trunk: mass 'two' is not a number");
  EXPECT_EQ(parse_error(replace(kTiny, "anchor 1 -0.1 0.05", "anchor 1 -0.1")),
            "m.model:14: hinge right_ankle: field 'anchor' expects 3 values, got 2");
  EXPECT_EQ(parse_error(replace(kTiny, " axis 0 2 0", "")),
            "m.model:14: hinge right_ankle: missing field 'axis'");
  EXPECT_EQ(parse_error(replace(kTiny, "parent right_foot", "parent rigth_foot")),
            "m.model:14: hinge right_ankle: parent 'rigth_foot' is not a declared link");
  EXPECT_EQ(parse_error(replace(kTiny, "axis z radius", "axis w radius")),
            "m.model:10: capsule trunk: axis 'w' must be x, y or z");
  EXPECT_EQ(parse_error(replace(kTiny, "speed 45", "sped 45")),
            "m.model:14: hinge right_ankle: unknown field 'sped' (expected parent, child, "
            "anchor, axis, limits, speed, torque)");
  EXPECT_EQ(parse_error(replace(kTiny, "limits -10 20", "limits 20 -10")),
            "m.model:14: hinge right_ankle: limits: lower 20 must be below upper -10");
  EXPECT_EQ(parse_error(replace(kTiny, "limits -10 20", "limits 10 20")),
            "m.model:14: hinge right_ankle: limits must include 0 (the start pose's angle)");
  EXPECT_EQ(parse_error(replace(kTiny, "axis2 0 1 0", "axis2 1 1 0")),
            "m.model:13: universal left_ankle: axis1 and axis2 must be perpendicular");
  EXPECT_EQ(parse_error(replace(kTiny, "link body\n", "link body\nlink body\n")),
            "m.model:10: link body: the name 'body' is used twice");
  EXPECT_EQ(parse_error(replace(kTiny, "name tiny", "wheel 3")),
            "m.model:2: wheel: unknown directive (expected name, forward, link, box, capsule, "
            "point_mass, hinge, universal, imu, head, torso, foot or fall_height_fraction)");
  EXPECT_EQ(parse_error(replace(kTiny, "fall_height_fraction 0.5", "fall_height_fraction 2")),
            "m.model:20: fall_height_fraction: '2' must lie in (0, 1)");
}

TEST(ArticulatedModel, WholeModelErrorsSayWhatIsMissing) {
  EXPECT_EQ(parse_error(replace(kTiny, "foot right right_foot\n", "")),
            "m.model: both feet are needed (add 'foot left <link>' and 'foot right <link>')");
  EXPECT_EQ(parse_error(replace(kTiny, "head body at 1 0 0.5\n", "")),
            "m.model: no head site (add 'head <link> at <x> <y> <z>')");
  // The right ankle re-attached to the left foot: right_foot is loose, left_foot doubled.
  EXPECT_EQ(
      parse_error(replace(kTiny, "parent right_foot child body", "parent left_foot child body")),
      "m.model: joint right_ankle closes a loop (the joints must form a tree over the "
      "links)");
  EXPECT_EQ(parse_error(replace(kTiny, "hinge right_ankle", "# hinge right_ankle")),
            "m.model: 3 links need 2 joints to form a tree, found 1");
}

TEST(ArticulatedModel, LoadFindsModelFilesAmongTheDataFiles) {
  const ArticulatedModel model = load_articulated_model("lgp-bipeds/models/biped12.model");
  EXPECT_EQ(model.name, "biped12");
  try {
    load_articulated_model("models/no_such.model");
    FAIL() << "no exception";
  } catch (const InvalidInput& error) {
    EXPECT_NE(std::string(error.what()).find("model file 'models/no_such.model' not found"),
              std::string::npos)
        << error.what();
  }
}

}  // namespace
}  // namespace evo::sim
