#include "sim/trajectory.hpp"

#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace evo::sim {
namespace {

using ::testing::HasSubstr;

Trajectory two_behaviours() {
  Trajectory trajectory({"B1", "B2"}, {"s1", "energy"});
  const double a[2] = {0.0, 0.5};
  const double b[2] = {0.25, 0.4};
  trajectory.add(0.0, Pose2{0.0, 0.0, 0.0}, 0, a);
  trajectory.add(0.1, Pose2{1.0, 0.0, 0.5}, 0, a);
  trajectory.add(0.2, Pose2{1.0, 1.0, 1.0}, 1, b);
  return trajectory;
}

TEST(Trajectory, WritesCsvWithBehaviourNames) {
  std::ostringstream out;
  write_csv(two_behaviours(), out);
  EXPECT_EQ(out.str(),
            "time,x,y,heading,behaviour,s1,energy\n"
            "0,0,0,0,B1,0,0.5\n"
            "0.1,1,0,0.5,B1,0,0.5\n"
            "0.2,1,1,1,B2,0.25,0.4\n");
}

TEST(Trajectory, DrawsArenaAndPathByBehaviour) {
  const ArenaModel arena =
      parse_arena("wall 0 0 2 0 0.1 0.5\npillar 1 1 0.2 0.5\ncharger 0.5 0.5 0.2\nstart 0 0 0\n",
                  "a");
  std::ostringstream out;
  write_svg(arena, two_behaviours(), out);
  const std::string svg = out.str();
  EXPECT_THAT(svg, HasSubstr("<svg"));
  EXPECT_THAT(svg, HasSubstr("#1f77b4"));  // B1's colour
  EXPECT_THAT(svg, HasSubstr("#d62728"));  // B2's colour
  EXPECT_THAT(svg, HasSubstr(">B2</text>"));
  EXPECT_THAT(svg, HasSubstr("</svg>"));
}

}  // namespace
}  // namespace evo::sim
