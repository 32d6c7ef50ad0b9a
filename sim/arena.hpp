#pragma once
// ArenaModel: the floor plan a wheeled robot lives in (Papers IV and V), read from a text
// file. It is immutable and shared const by every evaluation; each evaluation builds its own
// ODE geoms from it (ArenaScene), since ODE geoms cache state and must not be shared by
// threads.
//
// File format: one directive per line, `#` starts a comment, lengths in metres, angles in
// degrees, the floor is the plane z = 0 and x, y span it:
//   name <word>                                  optional label
//   wall <x0> <y0> <x1> <y1> <thickness> <height>   a box centred on the segment
//   pillar <x> <y> <radius> <height>             a vertical cylinder
//   charger <x> <y> <radius>                     a charging station (a floor disc, no
//                                                obstacle) with an IR beacon at its centre
//   start <x> <y> <heading_degrees>              the robot's start pose, exactly once
// Errors name the file and line: "guard.arena:7: pillar: radius -1 must be positive".

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include <ode/ode.h>

#include "sim/world.hpp"

namespace evo::sim {

/// A straight wall: a box of `thickness` x `height` centred on the segment.
struct Wall {
  double x0{0.0}, y0{0.0}, x1{0.0}, y1{0.0};
  double thickness{0.0};
  double height{0.0};
};

/// A vertical cylindrical pillar standing on the floor.
struct Pillar {
  double x{0.0}, y{0.0};
  double radius{0.0};
  double height{0.0};
};

/// A charging station: a disc on the floor with an IR beacon at its centre.
struct ChargingStation {
  double x{0.0}, y{0.0};
  double radius{0.0};
};

/// A planar pose: position (m) and heading (rad, counter-clockwise from +x).
struct Pose2 {
  double x{0.0}, y{0.0};
  double heading{0.0};
};

/// An axis-aligned rectangle in the floor plane.
struct Box2 {
  double min_x{0.0}, min_y{0.0}, max_x{0.0}, max_y{0.0};
};

/// The parsed contents of an arena file.
struct ArenaModel {
  std::string name;
  std::string source;                     // file name, for messages
  std::vector<Wall> walls;                // (num_walls)
  std::vector<Pillar> pillars;            // (num_pillars)
  std::vector<ChargingStation> stations;  // (num_stations)
  Pose2 start;
  Box2 bounds;                            // everything above, for pictures and sanity
};

/// Parses arena text; `source` names it in errors.
/// @throws InvalidInput "<source>:<line>: <directive>: <what is wrong>".
ArenaModel parse_arena(std::string_view text, const std::string& source);
/// Reads and parses an arena file. @throws InvalidInput if it cannot be read or parsed.
ArenaModel load_arena(const std::string& path);

/// One evaluation's ODE geoms of an arena, in the world's static space, plus the floor-plan
/// bounding box of each for cheap culling before a ray or collision test.
struct ArenaScene {
  std::vector<dGeomID> geoms;   // (num_obstacles) walls first, then pillars
  std::vector<Box2> bounds;     // (num_obstacles)
};

/// Creates the walls and pillars of `arena` as static geoms in `world`. The world owns them.
ArenaScene build_arena_scene(const ArenaModel& arena, World& world);

/// Writes the indices of obstacles whose bounds meet the square of half-width `reach` around
/// (x, y) into `out` (at most `capacity`); returns how many were written.
int find_nearby_obstacles(const ArenaScene& scene, double x, double y, double reach, int* out,
                          int capacity);

}  // namespace evo::sim
