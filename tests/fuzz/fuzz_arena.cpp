// Fuzz target: arena files (sim/arena.hpp) parsed and, when they parse, built into an ODE
// scene with the wheeled robot's obstacle queries run once over it.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "algorithms/contracts.hpp"
#include "sim/arena.hpp"
#include "sim/world.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    const auto arena = evo::sim::parse_arena(
        std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.arena");
    evo::sim::World world(evo::sim::WorldConfig{});
    const auto scene = evo::sim::build_arena_scene(arena, world);
    int nearby[16];
    (void)evo::sim::find_nearby_obstacles(scene, 0.0, 0.0, 1.0, nearby, 16);
  } catch (const evo::InvalidInput&) {
  }
  return 0;
}
