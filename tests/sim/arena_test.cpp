#include "sim/arena.hpp"

#include <cmath>
#include <cstdlib>
#include <numbers>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "algorithms/contracts.hpp"

namespace evo::sim {
namespace {

using ::testing::HasSubstr;

std::string examples_dir() {
  if (const char* dir = std::getenv("EVO_SOURCE_DIR")) return std::string(dir) + "/examples";
  return std::string(EVO_TEST_SOURCE_DIR) + "/examples";
}

std::string error_of(const std::string& text) {
  try {
    parse_arena(text, "arena.txt");
  } catch (const InvalidInput& error) {
    return error.what();
  }
  return "(no error)";
}

TEST(Arena, ParsesEveryDirective) {
  const ArenaModel arena = parse_arena(
      "# a comment\n"
      "name box\n"
      "wall 0 0 2 0 0.1 0.5   # trailing comment\n"
      "pillar 1 1 0.2 0.4\n"
      "charger 1.5 1.5 0.3\n"
      "start 0.5 0.5 90\n",
      "box.arena");
  EXPECT_EQ(arena.name, "box");
  ASSERT_EQ(arena.walls.size(), 1u);
  EXPECT_DOUBLE_EQ(arena.walls[0].x1, 2.0);
  EXPECT_DOUBLE_EQ(arena.walls[0].thickness, 0.1);
  ASSERT_EQ(arena.pillars.size(), 1u);
  EXPECT_DOUBLE_EQ(arena.pillars[0].radius, 0.2);
  ASSERT_EQ(arena.stations.size(), 1u);
  EXPECT_DOUBLE_EQ(arena.start.heading, std::numbers::pi / 2);
  EXPECT_DOUBLE_EQ(arena.bounds.min_y, -0.05);
  EXPECT_DOUBLE_EQ(arena.bounds.max_x, 2.05);
  EXPECT_DOUBLE_EQ(arena.bounds.max_y, 1.8);
}

TEST(Arena, ErrorsNameTheFileAndLine) {
  EXPECT_EQ(error_of("start 0 0 0\n\n# x\n\n\n\npillar 1 1 -1 0.5\n"),
            "arena.txt:7: pillar: radius -1 must be positive");
  EXPECT_EQ(error_of("start 0 0 0\nwall 0 0 1\n"),
            "arena.txt:2: wall: expected 6 numbers (x0 y0 x1 y1 thickness height), got 3");
  EXPECT_EQ(error_of("start 0 0 0\ncharger 1 x 0.3\n"), "arena.txt:2: charger: y 'x' is not a number");
  EXPECT_EQ(error_of("start 0 0 0\nwall 1 1 1 1 0.1 0.1\n"),
            "arena.txt:2: wall: the two end points coincide");
  EXPECT_THAT(error_of("start 0 0 0\nsofa 1 2\n"), HasSubstr("arena.txt:2: sofa: unknown directive"));
  EXPECT_EQ(error_of("start 0 0 0\nstart 1 1 0\n"), "arena.txt:2: start: the start pose is given twice");
  EXPECT_THAT(error_of("pillar 1 1 1 1\n"), HasSubstr("arena.txt: no start pose"));
}

TEST(Arena, AMissingFileIsNamed) {
  EXPECT_THROW(
      {
        try {
          load_arena("/nonexistent/x.arena");
        } catch (const InvalidInput& error) {
          EXPECT_THAT(error.what(), HasSubstr("/nonexistent/x.arena: cannot open"));
          throw;
        }
      },
      InvalidInput);
}

TEST(Arena, ShippedArenasLoad) {
  const ArenaModel guard = load_arena(examples_dir() + "/uf/arenas/guard.arena");
  EXPECT_EQ(guard.stations.size(), 3u);
  EXPECT_EQ(guard.pillars.size(), 8u);
  EXPECT_EQ(guard.walls.size(), 4u);
  const ArenaModel apartment = load_arena(examples_dir() + "/uf/arenas/apartment.arena");
  EXPECT_EQ(apartment.name, "apartment");
  EXPECT_EQ(apartment.walls.size(), 8u);
  EXPECT_TRUE(apartment.stations.empty());
}

TEST(Arena, SceneCullsByBounds) {
  const ArenaModel arena = parse_arena(
      "wall 0 0 4 0 0.1 0.5\npillar 3 3 0.2 0.5\nstart 1 1 0\n", "a");
  World world(WorldConfig{});
  const ArenaScene scene = build_arena_scene(arena, world);
  ASSERT_EQ(scene.geoms.size(), 2u);
  int found[2] = {-1, -1};
  EXPECT_EQ(find_nearby_obstacles(scene, 1.0, 1.0, 0.5, found, 2), 0);
  EXPECT_EQ(find_nearby_obstacles(scene, 1.0, 0.5, 0.5, found, 2), 1);
  EXPECT_EQ(found[0], 0);
  EXPECT_EQ(find_nearby_obstacles(scene, 3.0, 0.5, 2.5, found, 2), 2);
}

}  // namespace
}  // namespace evo::sim
