// uf_apartment_bench: the cost of one uf.apartment evaluation (Paper V), measured in one run.
//
// (1) random SUF genomes (make_representation, fixed seed) through problem->evaluate on one
//     core: evaluations/s, CPU ms per evaluation, mean simulated time, simulation steps/s;
// (2) the same for a controller that survives the whole max_time (100 s): a random genome
//     that did (the one that drove furthest), else a scripted selector run through run_uf_episode (labelled);
// (3) the share of a step spent in IR sensing (sense(): obstacle culling + ray casts),
//     timed by replaying the 100 s run's poses through sense() against CPU per step;
// (4) the projected wall time of Paper V's Table I (350 000 evaluations) on 2 cores.
// Issue target: a 100 s evaluation in <= 20 ms CPU (>= 50 evaluations/s per core).
// Ratios only, no assertions; exit 0.

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <ctime>
#include <memory>
#include <string>
#include <vector>

#include <ode/ode.h>

#include "algorithms/problem.hpp"
#include "algorithms/representation.hpp"
#include "algorithms/rng.hpp"
#include "sim/arena.hpp"
#include "sim/controllers/utility.hpp"
#include "sim/problems/builtin.hpp"
#include "sim/problems/detail/uf_episode.hpp"
#include "sim/problems/detail/uf_problem.hpp"
#include "sim/robots/wheeled.hpp"
#include "sim/trajectory.hpp"
#include "sim/world.hpp"

namespace {

using evo::sim::Behaviour;

constexpr std::uint64_t kSeed = 20240611;
constexpr int kMaxRandomGenomes = 3000;
constexpr double kRandomBudgetSeconds = 15.0;  // wall, for part (1)
constexpr double kLongBudgetSeconds = 8.0;     // wall, for part (2)
constexpr double kTableIEvaluations = 350000.0;
constexpr double kCores = 2.0;
constexpr double kTargetCpuMs = 20.0;

double cpu_seconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }
double wall_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

struct Stats {
  int evaluations{0};
  double cpu{0.0}, wall{0.0}, sim_time{0.0}, steps{0.0};
  void row(const char* label) const {
    const double n = evaluations > 0 ? evaluations : 1;
    std::printf("| %-44s | %6d | %9.1f | %9.3f | %8.2f | %10.0f | %10.4f |\n", label,
                evaluations, evaluations / cpu, 1e3 * cpu / n, sim_time / n, steps / cpu,
                1e6 * cpu / (steps > 0 ? steps : 1));
    (void)wall;
  }
};

// Drives with obstacle avoidance (B2) and charges (B3, anywhere in Paper V) from 20 % to 80 %.
class ScriptedSurvivor final : public evo::sim::BehaviourSelector {
 public:
  Behaviour select(const evo::sim::WheeledRobotData& robot, const evo::sim::Hormones&) override {
    if (robot.energy < 0.2) charging_ = true;
    if (robot.energy > 0.8) charging_ = false;
    return charging_ ? Behaviour::kBatteryCharging : Behaviour::kObstacleAvoidance;
  }

 private:
  bool charging_{false};
};

// Always B3: stands still and charges; survives trivially (still senses every step).
class AlwaysCharge final : public evo::sim::BehaviourSelector {
 public:
  Behaviour select(const evo::sim::WheeledRobotData&, const evo::sim::Hormones&) override {
    return Behaviour::kBatteryCharging;
  }
};

}  // namespace

int main() {
  using namespace evo;
  proto::ProblemSpec spec;
  spec.set_name("uf.apartment");
  const auto problem = sim::builtin_problems().make(spec);
  const auto* uf = dynamic_cast<const sim::detail::UfRobotProblem*>(problem.get());
  const sim::detail::UfEpisodeModel& model = uf->model();
  const double max_time = model.max_time;

  proto::VariationSpec variation;
  variation.mutable_utility()->set_method(proto::UtilityVariationSpec::SUF);
  const auto representation = algorithms::make_representation(problem->schema(), variation);
  algorithms::Rng rng(kSeed);

  std::printf("uf_apartment_bench: uf.apartment, SUF genomes, seed %llu, max_time %.0f s, "
              "time_step %.3f s, one core\n\n",
              static_cast<unsigned long long>(kSeed), max_time, model.world.time_step);

  // (1) random genomes.
  Stats random;
  int survivors = 0, collided = 0, battery = 0;
  double longest = 0.0;
  bool have_long_genome = false;
  double long_distance = 0.0;
  proto::Genome long_genome;
  const double wall_start = wall_seconds();
  while (random.evaluations < kMaxRandomGenomes &&
         wall_seconds() - wall_start < kRandomBudgetSeconds) {
    const proto::Genome genome = representation->random_genome(rng);
    const double c0 = cpu_seconds();
    const auto evaluation = problem->evaluate(genome, kSeed + static_cast<std::uint64_t>(random.evaluations));
    random.cpu += cpu_seconds() - c0;
    ++random.evaluations;
    const double t = evaluation.measures.at("time");
    random.sim_time += t;
    random.steps += evaluation.measures.at("steps");
    collided += evaluation.measures.at("collisions") > 0.0 ? 1 : 0;
    battery += evaluation.measures.at("battery_empty") > 0.0 ? 1 : 0;
    if (t > longest) longest = t;
    if (t >= max_time - 1e-9) {
      ++survivors;
      // Keep the survivor that drove furthest: many survivors just sit charging (B3).
      const double distance = evaluation.measures.at("distance");
      if (!have_long_genome || distance > long_distance) {
        have_long_genome = true;
        long_genome = genome;
        long_distance = distance;
      }
    }
  }
  random.wall = wall_seconds() - wall_start;

  // (2) a controller that lasts the whole max_time.
  Stats full;
  std::string full_label;
  sim::Trajectory trajectory = sim::detail::make_uf_trajectory();
  const double long_start = wall_seconds();
  if (have_long_genome) {
    full_label = "(2) random genome surviving 100 s";
    const auto recorded = uf->evaluate_recorded(long_genome, kSeed, trajectory);
    std::printf("(2) uses the random genome that lasted 100 s and drove furthest: distance %.2f m, "
                "time in B1/B2/B3 %.1f/%.1f/%.1f s\n\n",
                recorded.measures.at("distance"), recorded.measures.at("time_b1"),
                recorded.measures.at("time_b2"), recorded.measures.at("time_b3"));
    while (wall_seconds() - long_start < kLongBudgetSeconds) {
      const double c0 = cpu_seconds();
      const auto evaluation = problem->evaluate(long_genome, kSeed);
      full.cpu += cpu_seconds() - c0;
      ++full.evaluations;
      full.sim_time += evaluation.measures.at("time");
      full.steps += evaluation.measures.at("steps");
    }
  } else {
    ScriptedSurvivor probe;
    const bool scripted_survives =
        sim::detail::run_uf_episode(model, probe, kSeed).time >= max_time - 1e-9;
    full_label = scripted_survives ? "(2) scripted B2/B3 selector (not a genome)"
                                   : "(2) scripted always-B3 selector (no genome)";
    const auto run_once = [&](sim::Trajectory* out) {
      if (scripted_survives) {
        ScriptedSurvivor selector;
        return sim::detail::run_uf_episode(model, selector, kSeed, out);
      }
      AlwaysCharge selector;
      return sim::detail::run_uf_episode(model, selector, kSeed, out);
    };
    run_once(&trajectory);
    while (wall_seconds() - long_start < kLongBudgetSeconds) {
      const double c0 = cpu_seconds();
      const auto result = run_once(nullptr);
      full.cpu += cpu_seconds() - c0;
      ++full.evaluations;
      full.sim_time += result.time;
      full.steps += static_cast<double>(result.steps);
    }
  }
  full.wall = wall_seconds() - long_start;

  // (3) IR sensing share: replay the long run's poses through sense().
  double sense_us = 0.0;
  {
    sim::World world(model.world, kSeed);
    const sim::ArenaScene scene = sim::build_arena_scene(model.arena, world);
    sim::WheeledRobotData robot = sim::make_wheeled_robot(model.robot, scene, world,
                                                          model.arena.start, model.initial_energy);
    const std::vector<sim::ChargingStation> no_stations;
    const double z = dBodyGetPosition(robot.body)[2];
    double checksum = 0.0;
    // Five passes over the poses, timed as a whole (std::clock() is too coarse per call).
    const double c1 = cpu_seconds();
    long pass_calls = 0;
    for (int r = 0; r < 5; ++r) {
      for (std::size_t i = 0; i < trajectory.size(); ++i) {
        const sim::Pose2& pose = trajectory.pose(i);
        dBodySetPosition(robot.body, pose.x, pose.y, z);
        dMatrix3 rotation;
        dRFromAxisAndAngle(rotation, 0, 0, 1, pose.heading);
        dBodySetRotation(robot.body, rotation);
        sim::sense(model.robot, scene, no_stations, robot);
        checksum += robot.ir_reading[0];
        ++pass_calls;
      }
    }
    const double pass_cpu = cpu_seconds() - c1;
    sense_us = pass_calls > 0 ? 1e6 * pass_cpu / static_cast<double>(pass_calls) : 0.0;
    if (checksum < -1.0) std::printf("impossible\n");
  }

  std::printf("| %-44s | %6s | %9s | %9s | %8s | %10s | %10s |\n", "case", "evals", "evals/s",
              "CPU ms/ev", "sim s/ev", "steps/s", "CPU us/stp");
  std::printf("|%s|%s|%s|%s|%s|%s|%s|\n", std::string(46, '-').c_str(),
              std::string(8, '-').c_str(), std::string(11, '-').c_str(),
              std::string(11, '-').c_str(), std::string(10, '-').c_str(),
              std::string(12, '-').c_str(), std::string(12, '-').c_str());
  random.row("(1) random SUF genomes (problem->evaluate)");
  full.row(full_label.c_str());
  std::printf("\nrandom genomes: %d of %d collided, %d ran the battery empty, %d survived "
              "%.0f s; longest %.2f s simulated\n",
              collided, random.evaluations, battery, survivors, max_time, longest);

  const double step_us = full.steps > 0 ? 1e6 * full.cpu / full.steps : 0.0;
  const double full_ms = full.evaluations > 0 ? 1e3 * full.cpu / full.evaluations : 0.0;
  const double full_per_s = full_ms > 0 ? 1e3 / full_ms : 0.0;
  std::printf("\n(3) IR sensing (sense(): culling + %d sensors x %d ray casts), replayed over "
              "the %zu poses of run (2): %.3f us per call = %.1f %% of a %.3f us step\n",
              sim::kNumIrSensors, model.robot.ir_rays_per_sensor, trajectory.size(), sense_us,
              step_us > 0 ? 100.0 * sense_us / step_us : 0.0, step_us);

  const double random_ms = random.evaluations > 0 ? 1e3 * random.cpu / random.evaluations : 0.0;
  const auto hours = [](double ms) { return kTableIEvaluations * ms / 1e3 / kCores / 3600.0; };
  std::printf("\n(4) Paper V Table I, %.0f evaluations on %.0f cores (CPU-bound, no dispatch "
              "overhead):\n    at the random-genome mean (%.3f ms/ev): %.3f h wall\n"
              "    if every evaluation lasts 100 s (%.3f ms/ev): %.3f h wall\n",
              kTableIEvaluations, kCores, random_ms, hours(random_ms), full_ms, hours(full_ms));
  std::printf("\ntarget: a 100 s evaluation in <= %.0f ms CPU (>= %.0f evaluations/s per core): "
              "measured %.3f ms (%.1f evaluations/s) = %.2fx the budget%s\n",
              kTargetCpuMs, 1e3 / kTargetCpuMs, full_ms, full_per_s, full_ms / kTargetCpuMs,
              have_long_genome ? "" : " (scripted controller, see (2))");
  return 0;
}
