#include "sim/arena.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

#include "algorithms/contracts.hpp"
#include "sim/text_tokens.hpp"

namespace evo::sim {
namespace {

// One directive's tokens with the line they came from, for messages.
struct Line {
  const std::string* source{nullptr};
  int number{0};
  std::vector<std::string> tokens;

  [[noreturn]] void fail(const std::string& what) const {
    throw InvalidInput(*source + ":" + std::to_string(number) + ": " + tokens[0] + ": " + what);
  }

  void expect_fields(std::size_t count, const char* usage) const {
    if (tokens.size() != count + 1) {
      fail("expected " + std::to_string(count) + " numbers (" + usage + "), got " +
           std::to_string(tokens.size() - 1));
    }
  }

  double number_at(std::size_t index, const char* field) const {
    const std::string& token = tokens[index];
    const std::optional<double> value = parse_number(token);
    if (!value) fail(std::string(field) + " '" + token + "' is not a number");
    return *value;
  }

  double positive_at(std::size_t index, const char* field) const {
    const double value = number_at(index, field);
    if (!(value > 0.0)) fail(std::string(field) + " " + tokens[index] + " must be positive");
    return value;
  }
};


void grow(Box2& box, double x, double y, double margin) {
  box.min_x = std::min(box.min_x, x - margin);
  box.min_y = std::min(box.min_y, y - margin);
  box.max_x = std::max(box.max_x, x + margin);
  box.max_y = std::max(box.max_y, y + margin);
}

Box2 wall_bounds(const Wall& wall) {
  Box2 box{wall.x0, wall.y0, wall.x0, wall.y0};
  grow(box, wall.x1, wall.y1, 0.0);
  // Half the thickness in every direction covers the box whatever its angle.
  const double half = 0.5 * wall.thickness;
  return Box2{box.min_x - half, box.min_y - half, box.max_x + half, box.max_y + half};
}

}  // namespace

ArenaModel parse_arena(std::string_view text, const std::string& source) {
  ArenaModel arena;
  arena.source = source;
  bool have_start = false;
  int line_number = 0;
  std::vector<std::string> words;
  for (DataLines lines(text); lines.next(line_number, words);) {
    Line line{&source, line_number, std::move(words)};
    if (line.tokens.empty()) {
      continue;
    }
    const std::string& directive = line.tokens[0];
    if (directive == "name") {
      if (line.tokens.size() != 2) line.fail("expected one word");
      arena.name = line.tokens[1];
    } else if (directive == "wall") {
      line.expect_fields(6, "x0 y0 x1 y1 thickness height");
      Wall wall{line.number_at(1, "x0"),         line.number_at(2, "y0"),
                line.number_at(3, "x1"),         line.number_at(4, "y1"),
                line.positive_at(5, "thickness"), line.positive_at(6, "height")};
      if (std::hypot(wall.x1 - wall.x0, wall.y1 - wall.y0) <= 0.0) {
        line.fail("the two end points coincide");
      }
      arena.walls.push_back(wall);
    } else if (directive == "pillar") {
      line.expect_fields(4, "x y radius height");
      arena.pillars.push_back(Pillar{line.number_at(1, "x"), line.number_at(2, "y"),
                                     line.positive_at(3, "radius"),
                                     line.positive_at(4, "height")});
    } else if (directive == "charger") {
      line.expect_fields(3, "x y radius");
      arena.stations.push_back(ChargingStation{line.number_at(1, "x"), line.number_at(2, "y"),
                                               line.positive_at(3, "radius")});
    } else if (directive == "start") {
      line.expect_fields(3, "x y heading_degrees");
      if (have_start) line.fail("the start pose is given twice");
      arena.start = Pose2{line.number_at(1, "x"), line.number_at(2, "y"),
                          line.number_at(3, "heading_degrees") * std::numbers::pi / 180.0};
      have_start = true;
    } else {
      line.fail("unknown directive (expected name, wall, pillar, charger or start)");
    }
  }
  if (!have_start) {
    throw InvalidInput(source + ": no start pose (add 'start <x> <y> <heading_degrees>')");
  }
  Box2 bounds{arena.start.x, arena.start.y, arena.start.x, arena.start.y};
  for (const Wall& wall : arena.walls) {
    const Box2 box = wall_bounds(wall);
    grow(bounds, box.min_x, box.min_y, 0.0);
    grow(bounds, box.max_x, box.max_y, 0.0);
  }
  for (const Pillar& pillar : arena.pillars) grow(bounds, pillar.x, pillar.y, pillar.radius);
  for (const ChargingStation& station : arena.stations) {
    grow(bounds, station.x, station.y, station.radius);
  }
  arena.bounds = bounds;
  return arena;
}

ArenaModel load_arena(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw InvalidInput(path + ": cannot open the arena file");
  std::ostringstream text;
  text << file.rdbuf();
  return parse_arena(text.str(), path);
}

ArenaScene build_arena_scene(const ArenaModel& arena, World& world) {
  ArenaScene scene;
  const std::size_t count = arena.walls.size() + arena.pillars.size();
  scene.geoms.reserve(count);
  scene.bounds.reserve(count);
  for (const Wall& wall : arena.walls) {
    const double length = std::hypot(wall.x1 - wall.x0, wall.y1 - wall.y0);
    const dGeomID box = dCreateBox(world.static_space(), length, wall.thickness, wall.height);
    dGeomSetPosition(box, 0.5 * (wall.x0 + wall.x1), 0.5 * (wall.y0 + wall.y1),
                     0.5 * wall.height);
    dMatrix3 rotation;
    dRFromAxisAndAngle(rotation, 0.0, 0.0, 1.0, std::atan2(wall.y1 - wall.y0, wall.x1 - wall.x0));
    dGeomSetRotation(box, rotation);
    scene.geoms.push_back(box);
    scene.bounds.push_back(wall_bounds(wall));
  }
  for (const Pillar& pillar : arena.pillars) {
    // ODE cylinders lie along their local z axis: upright without a rotation.
    const dGeomID cylinder = dCreateCylinder(world.static_space(), pillar.radius, pillar.height);
    dGeomSetPosition(cylinder, pillar.x, pillar.y, 0.5 * pillar.height);
    scene.geoms.push_back(cylinder);
    scene.bounds.push_back(Box2{pillar.x - pillar.radius, pillar.y - pillar.radius,
                                pillar.x + pillar.radius, pillar.y + pillar.radius});
  }
  return scene;
}

int find_nearby_obstacles(const ArenaScene& scene, double x, double y, double reach, int* out,
                          int capacity) {
  int found = 0;
  for (std::size_t i = 0; i < scene.bounds.size() && found < capacity; ++i) {
    const Box2& box = scene.bounds[i];
    if (box.max_x >= x - reach && box.min_x <= x + reach && box.max_y >= y - reach &&
        box.min_y <= y + reach) {
      out[found++] = static_cast<int>(i);
    }
  }
  return found;
}

}  // namespace evo::sim
