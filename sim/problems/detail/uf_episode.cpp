#include "sim/problems/detail/uf_episode.hpp"

#include <algorithm>
#include <cmath>

namespace evo::sim::detail {

WorldConfig make_uf_world_config(double time_step) {
  WorldConfig config;
  config.time_step = time_step;
  config.gravity = 0.0;
  config.method = StepMethod::kStandard;
  config.position_bound = 1000.0;
  return config;
}

Trajectory make_uf_trajectory() {
  return Trajectory({"B1 navigation", "B2 avoidance", "B3 charging", "B3.1 corner seeking"},
                    {"s1", "s2", "s3", "s4", "s5", "energy", "fear", "inverse_satiation",
                     "beacon"});
}

UfEpisodeResult run_uf_episode(const UfEpisodeModel& model, BehaviourSelector& selector,
                               std::uint64_t seed, Trajectory* trajectory) {
  const WorldConfig& config = model.world;
  const double dt = config.time_step;
  World world(config, seed);
  const ArenaScene scene = build_arena_scene(model.arena, world);
  WheeledRobotData robot =
      make_wheeled_robot(model.robot, scene, world, model.arena.start, model.initial_energy);
  const std::vector<ChargingStation> no_stations;
  const std::vector<ChargingStation>& stations =
      model.task == UfTask::kGuard ? model.arena.stations : no_stations;
  const auto steps = static_cast<std::uint64_t>(std::llround(model.max_time / dt));
  if (trajectory != nullptr) trajectory->reserve(trajectory->size() + steps);

  UfEpisodeResult result;
  Hormones hormones;
  BehaviourMemory memory;
  bool charged_last_step = false;
  bool in_navigation = false;
  double navigation_time = 0.0;  // t1: time since B1 last became active
  const auto close_navigation_stay = [&] {
    if (in_navigation) result.fitness += std::max(0.0, navigation_time - model.navigation_threshold);
    in_navigation = false;
    navigation_time = 0.0;
  };

  for (std::uint64_t step = 0; step < steps; ++step) {
    sense(model.robot, scene, stations, robot);
    const double strongest = *std::max_element(robot.ir_reading.begin(), robot.ir_reading.end());
    update_hormones(model.hormones, strongest, charged_last_step, dt, hormones);
    const Behaviour behaviour = selector.select(robot, hormones);

    if (behaviour == Behaviour::kStraightLine) {
      in_navigation = true;
      navigation_time += dt;
    } else {
      close_navigation_stay();
    }
    result.time_in[static_cast<std::size_t>(behaviour)] += dt;

    const MotorSignals signals = behaviour_signals(model.behaviours, behaviour, robot, memory);
    drive(model.robot, signals.left, signals.right, robot);
    const StepStatus status = step_world(config, world);
    result.steps = step + 1;
    result.time = static_cast<double>(step + 1) * dt;
    if (status == StepStatus::kBlownUp) {
      result.blown_up = true;
      break;
    }
    const bool charging = behaviour == Behaviour::kBatteryCharging &&
                          (model.charge_anywhere || robot.on_station);
    update_after_step(model.robot, dt, charging, robot);
    charged_last_step = charging;
    if (trajectory != nullptr) {
      const double channels[9] = {robot.ir_reading[0], robot.ir_reading[1], robot.ir_reading[2],
                                  robot.ir_reading[3], robot.ir_reading[4], robot.energy,
                                  hormones.fear,       hormones.inverse_satiation,
                                  robot.beacon_intensity};
      trajectory->add(result.time, robot_pose(robot), static_cast<int>(behaviour), channels);
    }
    if (touches_obstacle(model.robot, scene, robot)) {
      result.collided = true;
      break;
    }
    if (robot.energy <= 0.0) {
      result.battery_empty = true;
      break;
    }
  }
  close_navigation_stay();
  // A genome that blows up the physics earns nothing from it.
  if (result.blown_up) result.fitness = 0.0;
  result.distance = robot.distance;
  result.energy_at_end = std::max(0.0, robot.energy);
  return result;
}

}  // namespace evo::sim::detail
