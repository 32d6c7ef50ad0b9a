#include "sim/problems/detail/uf_problem.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <utility>

#include <spdlog/spdlog.h>

#include "algorithms/contracts.hpp"
#include "algorithms/uf/utility_set.hpp"
#include "sim/data_files.hpp"
#include "sim/problems/detail/replay_files.hpp"
#include "sim/trajectory.hpp"

// The default time step (sim/problems/params/uf.proto) trades accuracy for speed: 0.05 s keeps
// a 100 s evaluation near 2 000 steps (the <= 20 ms target) while the fastest dynamics (the
// speed-up, tau = 0.25 s; a turn, tau = 0.13 s) stay stable and the robot moves under 2 cm a step.
namespace evo::sim::detail {

std::string find_arena_file(const std::string& name) {
  return find_data_file(name, "arena file");
}

UfEpisodeModel uf_episode_model(UfTask task, bool charge_anywhere, double time_step,
                                double max_time, double initial_energy, const std::string& arena,
                                const std::string& path) {
  if (max_time < time_step) {
    std::ostringstream msg;
    msg << path << ".max_time: " << max_time << " is below time_step " << time_step;
    throw InvalidInput(msg.str());
  }
  UfEpisodeModel model;
  model.task = task;
  model.charge_anywhere = charge_anywhere;
  model.world = make_uf_world_config(time_step);
  model.max_time = max_time;
  model.initial_energy = initial_energy;
  model.arena = load_arena(find_arena_file(arena));
  return model;
}

UfRobotProblem::UfRobotProblem(std::string name, UfEpisodeModel model, std::uint32_t degree,
                               double coefficient_range)
    : name_(std::move(name)),
      model_(std::move(model)),
      degree_(degree),
      coefficient_range_(coefficient_range) {}

proto::GenomeSchema UfRobotProblem::schema() const {
  proto::GenomeSchema schema;
  schema.set_kind(proto::GenomeSchema::UTILITY);
  auto& utility = *schema.mutable_utility();
  for (const std::uint32_t count : utility_variable_counts(model_.task)) {
    utility.add_variables(count);
  }
  utility.set_degree(degree_);
  utility.set_coefficient_range(coefficient_range_);
  return schema;
}

algorithms::Evaluation UfRobotProblem::evaluate(const proto::Genome& genome,
                                                std::uint64_t seed) const {
  return run(genome, seed, nullptr);
}

algorithms::Evaluation UfRobotProblem::evaluate_recorded(const proto::Genome& genome,
                                                         std::uint64_t seed,
                                                         Trajectory& trajectory) const {
  return run(genome, seed, &trajectory);
}

bool UfRobotProblem::write_replay(const proto::Genome& genome, std::uint64_t seed,
                                  const std::filesystem::path& out_dir,
                                  const std::string& stem) const {
  Trajectory trajectory = make_uf_trajectory();
  const algorithms::Evaluation evaluation = evaluate_recorded(genome, seed, trajectory);
  write_replay_files(
      out_dir, stem, name_, seed, evaluation,
      [&](std::ostream& out) { write_csv(trajectory, out); },
      [&](std::ostream& out) { write_svg(model_.arena, trajectory, out); });
  return true;
}

algorithms::Evaluation UfRobotProblem::run(const proto::Genome& genome, std::uint64_t seed,
                                           Trajectory* trajectory) const {
  if (genome.kind_case() != proto::Genome::kUtility) {
    throw InvalidInput(name_ + ": expected a utility genome");
  }
  const algorithms::uf::UtilitySet utilities(genome.utility(),
                                             utility_variable_counts(model_.task));
  algorithms::Evaluation evaluation;
  if (!utilities.finite()) {
    spdlog::warn("{}: a genome with a non-finite coefficient scores 0 (not simulated)", name_);
    evaluation.fitness = 0.0;
    evaluation.measures["nan_coefficients"] = 1.0;
    return evaluation;
  }
  UtilitySelector selector(model_.task, utilities);
  const UfEpisodeResult result = run_uf_episode(model_, selector, seed, trajectory);
  evaluation.fitness = result.fitness;
  auto& m = evaluation.measures;
  m["time_b1"] = result.time_in[0];
  m["time_b2"] = result.time_in[1];
  if (model_.task == UfTask::kApartment) {
    m["time_b3"] = result.time_in[2];
  } else {
    m["time_b3_1"] = result.time_in[3];
    m["time_b3_2"] = result.time_in[2];
  }
  m["time"] = result.time;
  m["distance"] = result.distance;
  m["collisions"] = result.collided ? 1.0 : 0.0;
  m["battery_empty"] = result.battery_empty ? 1.0 : 0.0;
  m["blown_up"] = result.blown_up ? 1.0 : 0.0;
  m["battery_at_end"] = result.energy_at_end;
  m["steps"] = static_cast<double>(result.steps);
  return evaluation;
}

}  // namespace evo::sim::detail
