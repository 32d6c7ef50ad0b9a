#pragma once
// One evaluation of a UF robot (Papers IV and V): the wheeled robot in its arena, driven by
// whatever behaviour a BehaviourSelector picks each step, scored by time in B1.
//
// Per step: sense => hormones => select => fitness bookkeeping => behaviour's motor signals
// => ODE step => battery => end checks (blow-up, collision, empty battery, time limit).
// Fitness (Papers IV and V): when B1 stops being active, or the run ends while it is,
// fitness += max(0, t1 - 1 s), t1 the time since B1 last became active. A collision or an
// empty battery ends the run (the stays so far still count); so does a physics blow-up
// (flagged). Everything an evaluation mutates lives in this call: thread-safe given a
// selector per call, and deterministic (dWorldStep, no noise).

#include <array>
#include <cstdint>

#include "sim/arena.hpp"
#include "sim/controllers/utility.hpp"
#include "sim/robots/wheeled.hpp"
#include "sim/trajectory.hpp"
#include "sim/world.hpp"

namespace evo::sim::detail {

/// Everything fixed about one UF problem; built once, shared const.
struct UfEpisodeModel {
  UfTask task{UfTask::kApartment};
  ArenaModel arena;
  WheeledRobotModel robot{paper_wheeled_robot()};
  WorldConfig world;                 // planar: gravity 0, see make_uf_world_config()
  BehaviourParameters behaviours;
  HormoneParameters hormones;
  double max_time{100.0};            // s (Papers IV and V)
  double initial_energy{0.5};        // of the capacity (Paper V: half)
  double navigation_threshold{1.0};  // s: B1 stays count beyond this (Papers IV and V)
  bool charge_anywhere{true};        // Paper V: B3 charges anywhere; Paper IV: on a station
};

/// The planar world of the wheeled robot: no gravity, dWorldStep, a bound well outside
/// any arena.
WorldConfig make_uf_world_config(double time_step);

/// The outcome of one episode.
struct UfEpisodeResult {
  double fitness{0.0};
  std::array<double, kNumBehaviours> time_in{};  // (num_behaviours) s
  double time{0.0};                              // s simulated
  double distance{0.0};                          // m
  double energy_at_end{0.0};
  bool collided{false};
  bool battery_empty{false};
  bool blown_up{false};
  std::uint64_t steps{0};
};

/// Runs one episode. `trajectory`, if given, receives one sample per step with channels
/// s1..s5, energy, fear, inverse_satiation, beacon.
UfEpisodeResult run_uf_episode(const UfEpisodeModel& model, BehaviourSelector& selector,
                               std::uint64_t seed, Trajectory* trajectory = nullptr);

/// A Trajectory with the behaviour and channel names run_uf_episode writes.
Trajectory make_uf_trajectory();

}  // namespace evo::sim::detail
