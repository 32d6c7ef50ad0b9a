#include "sim/problems/detail/lgp_biped.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <string>

#include "algorithms/contracts.hpp"
#include "sim/problems/detail/lgp_open_loop.hpp"
#include "sim/problems/detail/replay_files.hpp"
#include "sim/problems/detail/robot_params.hpp"

namespace evo::sim::detail {
namespace {

namespace lgp = algorithms::lgp;

constexpr std::uint64_t kSimulationSeed = 0;  // every evaluation, every replay
constexpr double kStartPoseHoldCheck = 1.0;   // s a start pose must be held after settling
constexpr double kRestWindow = 0.5;           // s at rest that end a run (rest_stop)
constexpr double kRestLinkSpeed = 1e-3;       // m/s
constexpr double kRestJointRate = 1e-2;       // rad/s

// "problem.lgp_biped26" for the problem named lgp.biped26.
std::string params_path(std::string name) {
  std::replace(name.begin(), name.end(), '.', '_');
  return "problem." + name;
}

// The stop rules of an episode: the closed loop has eq. 5, the open loop the rest rule.
StopRuleSettings stop_rule_settings(const LgpBipedSettings& settings) {
  const bool closed = settings.controller == LgpController::kClosedLoopSignum;
  StopRuleSettings rules;
  rules.max_time = settings.max_time;
  rules.time_step = settings.world.time_step;
  rules.energy_budget = settings.energy_budget;
  rules.slow_progress = closed && settings.slow_progress;
  rules.slow_fc = settings.slow_fc;
  rules.slow_ic = settings.slow_ic;
  rules.coast = settings.coast_stop;
  rules.stall_progress = settings.stall_progress;
  rules.heading = settings.heading_stop;
  rules.rest_time = !closed && settings.rest_stop ? kRestWindow : 0.0;
  return rules;
}

}  // namespace

LgpBipedProblem::LgpBipedProblem(std::string name, LgpBipedSettings settings)
    : name_(std::move(name)), settings_(std::move(settings)),
      vrm_(lgp::Vrm::from_schema(settings_.schema)),
      outputs_(vrm_.registers().calculation_registers()),
      stop_rules_(stop_rule_settings(settings_), params_path(name_) + ".stop") {
  const auto dofs = settings_.model.num_dofs();
  const auto& registers = vrm_.registers();
  if (registers.io_count() != dofs || registers.calculation_count() != dofs) {
    throw InvalidInput("problem.options.model: " + settings_.model.source + " has " +
                       std::to_string(dofs) + " DOFs; the VRM needs one io and one calculation "
                       "register per DOF (" + std::to_string(registers.io_count()) + " and " +
                       std::to_string(registers.calculation_count()) + ")");
  }
  const bool closed = settings_.controller == LgpController::kClosedLoopSignum;
  if (closed && registers.sensor_count() != 0 && registers.sensor_count() != kLgpImuSensors) {
    throw InvalidInput("problem: the closed-loop VRM takes 0 or 12 sensor registers");
  }
  if (settings_.mirror) {
    if (!closed) throw InvalidInput("mirror: only for the closed-loop controller (lgp.biped26)");
    mirror_ = sagittal_mirror(settings_.model);
  }
  if (!settings_.start_angles.empty()) {
    // The same for every genome: checked once here, so a pose the robot cannot hold is a
    // job-file error, not a fitness.
    BipedData data(settings_.model, settings_.world, settings_.options, kSimulationSeed);
    std::vector<double> state(dofs, 0.0), targets(dofs, 0.0);
    // It must also hold the pose for a second afterwards: a settle_time too short for the
    // robot to come to rest shows as a fall there.
    bool holds = take_start_pose(data, state, targets);
    const auto hold_steps = std::lround(kStartPoseHoldCheck / settings_.world.time_step);
    for (long i = 0; holds && i < hold_steps; ++i) {
      holds = step_biped(settings_.model, data) != StepStatus::kBlownUp && !data.fallen();
    }
    if (!holds) {
      throw InvalidInput(params_path(name_) + ".start_pose: the robot falls while it takes this pose "
                         "(settle_time " + std::to_string(settings_.settle_time) + " s)");
    }
  }
}

bool LgpBipedProblem::take_start_pose(BipedData& data, std::vector<double>& state,
                                      std::vector<double>& targets) const {
  const ArticulatedModel& model = settings_.model;
  for (std::size_t d = 0; d < model.num_dofs(); ++d) {
    const double angle = settings_.start_angles[d];
    // In servo units the pose is the nearest set value's angle, as every later state.
    const double x = settings_.servo_units ? settings_.servo_zero + angle / settings_.servo_rad_per_unit : angle;
    const OpenLoopState start = next_open_loop_state(settings_, d, x, 0.0, 0.0);
    state[d] = start.state;
    targets[d] = start.target;
  }
  // The servos' full speed throws the robot over on the way down: the targets move there
  // evenly over the first half of settle_time, and the second half lets it come to rest.
  const auto steps = std::max<long>(2, std::lround(settings_.settle_time / settings_.world.time_step));
  const long ramp = steps / 2;
  std::vector<double> on_the_way(targets.size());
  for (long i = 0; i < steps; ++i) {
    if (i <= ramp) {
      const double share = static_cast<double>(i + 1) / static_cast<double>(ramp + 1);
      for (std::size_t d = 0; d < targets.size(); ++d) on_the_way[d] = share * targets[d];
      set_servo_targets(model, data, on_the_way);
    }
    if (step_biped(model, data) == StepStatus::kBlownUp || data.fallen()) return false;
  }
  rebase_biped_start(model, data);
  return true;
}

proto::GenomeSchema LgpBipedProblem::schema() const {
  proto::GenomeSchema schema;
  schema.set_kind(proto::GenomeSchema::LGP);
  *schema.mutable_lgp() = settings_.schema;
  return schema;
}

algorithms::Evaluation LgpBipedProblem::evaluate(const proto::Genome& genome,
                                                 std::uint64_t seed) const {
  return run(genome, seed, nullptr);
}

bool LgpBipedProblem::canonical(const proto::Genome& genome, proto::Genome& out) const {
  out = lgp::effective_genome(vrm_.decode(genome), outputs_);
  return true;
}

algorithms::Evaluation LgpBipedProblem::run(const proto::Genome& genome, std::uint64_t seed,
                                            GaitRecording* recording) const {
  // Decoding is the validation: a genome that decodes is safe to run.
  const std::vector<lgp::Program> programs = vrm_.decode(genome);
  std::vector<lgp::Program> effective;
  effective.reserve(programs.size());
  for (const lgp::Program& program : programs) effective.push_back(lgp::remove_introns(program, outputs_));
  // Paper III: "all individuals evaluated under identical conditions": the task seed is not
  // used, dRand (QuickStep's constraint order) always starts from the same state.
  (void)seed;
  algorithms::Evaluation evaluation = run_trial(programs, effective, 0, recording);
  if (settings_.push_trials == 0) return evaluation;
  const double plain = evaluation.fitness;
  // A blown-up run (fitness 0, nothing measured) counts as a fall.
  const auto fell = [](const algorithms::Evaluation& e) {
    const auto it = e.measures.find("fell");
    return it == e.measures.end() ? 1.0 : it->second;
  };
  const long plain_steps = std::lround(evaluation.measures.at("time") / settings_.world.time_step);
  double sum = plain, worst = plain, falls = 0.0;
  for (int k = 1; k <= settings_.push_trials; ++k) {
    // A plain run that ended before the push's step is what the pushed run would repeat.
    if (plain_steps <= push_step(k)) {
      sum += plain;
      falls += fell(evaluation);
      continue;
    }
    const algorithms::Evaluation pushed = run_trial(programs, effective, k, nullptr);
    sum += pushed.fitness;
    worst = std::min(worst, pushed.fitness);
    falls += fell(pushed);
  }
  evaluation.fitness = sum / static_cast<double>(settings_.push_trials + 1);
  evaluation.measures["plain_fitness"] = plain;
  evaluation.measures["push_worst"] = worst;
  evaluation.measures["push_falls"] = falls;
  return evaluation;
}

long LgpBipedProblem::push_step(int push) const {
  return episode_steps(settings_.max_time, settings_.world.time_step) * push / (settings_.push_trials + 1);
}

algorithms::Evaluation LgpBipedProblem::run_trial(const std::vector<lgp::Program>& programs,
                                                  const std::vector<lgp::Program>& effective, int push,
                                                  GaitRecording* recording) const {
  const ArticulatedModel& model = settings_.model;
  const std::size_t dofs = model.num_dofs();
  // The world and the robot in its start pose; Paper II's state registers and the servo
  // targets there.
  BipedData data(model, settings_.world, settings_.options, kSimulationSeed);
  std::vector<double> state(dofs, settings_.servo_units ? settings_.servo_zero : 0.0);
  std::vector<double> targets(dofs, 0.0);
  if (!settings_.start_angles.empty()) {
    // Deterministic, and checked by the constructor: it cannot fail here.
    EVO_DEMAND(take_start_pose(data, state, targets));
  }
  const double start_time = data.time();  // the evaluation's clock starts in the start pose
  if (recording != nullptr) recording->set_clock_start(start_time);
  StopRules rules = stop_rules_;
  const long steps = rules.steps();
  // Push trial k: one horizontal push of the torso at max_time k / (K + 1), to the left,
  // right, front and back of the forward axis in turn (push_at -1: the plain run).
  long push_at = -1;
  Vec3 push_impulse{};
  if (push > 0) {
    push_at = push_step(push);
    const Vec3& f = model.forward;
    const Vec3 left = {-f[1], f[0], 0.0};
    const double sign = ((push - 1) % 2 == 0) ? 1.0 : -1.0;
    const Vec3& axis = ((push - 1) % 4 < 2) ? left : f;
    for (std::size_t i = 0; i < 3; ++i) push_impulse[i] = sign * settings_.push_impulse * axis[i];
  }
  std::unique_ptr<LgpBipedController> controller;
  if (settings_.controller == LgpController::kClosedLoopSignum) {
    controller = std::make_unique<ClosedLoopSignumController>(settings_, vrm_.registers(), effective,
                                                              settings_.mirror ? &mirror_ : nullptr, data);
  } else {
    controller = std::make_unique<OpenLoopStatesController>(settings_, vrm_.registers(), effective[0],
                                                            std::move(state), std::move(targets), steps);
  }
  if (recording != nullptr) {
    recording->reserve(static_cast<std::size_t>(steps) + 1, settings_.world.time_step, model.num_joints());
  }
  BipedEpisodeMeasures measures(model, data, settings_.min_swing_time);
  const auto at_rest = [&] {
    return controller->at_fixed_point() && biped_at_rest(model, data, kRestLinkSpeed, kRestJointRate);
  };

  EpisodeEnd end = EpisodeEnd::kTime;
  for (long step = 0; step < steps; ++step) {
    controller->before_step(step, data);
    if (step == push_at) push_link(model, data, model.torso_link, push_impulse);
    if (step_biped(model, data) == StepStatus::kBlownUp) {
      end = EpisodeEnd::kBlowUp;
      break;
    }
    measures.after_step(data);
    controller->after_step(data);
    if (recording != nullptr) recording->add(model, data, measures.progress_sum());
    if (const auto stop = rules.after_step(measures.sample(data, step + 1, rules, at_rest))) {
      end = *stop;
      break;
    }
  }

  algorithms::Evaluation evaluation;
  auto& m = evaluation.measures;
  m["end"] = static_cast<double>(end);
  m["length"] = programs.empty() ? 0.0 : static_cast<double>(programs[0].size());
  controller->write(m);
  m["time"] = data.time() - start_time;
  if (end == EpisodeEnd::kBlowUp) {
    // The sensors are unspecified after a blow-up: a flagged result, nothing measured.
    m["blown_up"] = 1.0;
    evaluation.fitness = 0.0;
    return evaluation;
  }
  m["blown_up"] = 0.0;
  measures.write(data, data.time() - start_time, m);
  evaluation.fitness = fitness(measures, data);
  if (!std::isfinite(evaluation.fitness)) {
    m["blown_up"] = 1.0;
    evaluation.fitness = 0.0;
  }
  return evaluation;
}

double LgpBipedProblem::fitness(const BipedEpisodeMeasures& measures, const BipedData& data) const {
  // step_share: only the share of the feet's forward travel made in swings counts.
  const double share_factor = 1.0 - settings_.step_share + settings_.step_share * measures.swing_share(data);
  if (settings_.controller == LgpController::kClosedLoopSignum) {
    double sum = measures.progress_sum() * share_factor;  // eq. 2
    if (settings_.footstep_penalty) {
      sum /= std::sqrt(std::max(1.0, static_cast<double>(measures.footsteps().steps())));  // eq. 6
    }
    return sum;
  }
  const double h_stop = std::max(data.head_height(), 1e-6);  // eq. 1
  return settings_.weight_w * (1.0 - data.start_head_height() / h_stop) + measures.feet_travel(data) * share_factor;
}

bool LgpBipedProblem::write_replay(const proto::Genome& genome, std::uint64_t seed,
                                   const std::filesystem::path& out_dir,
                                   const std::string& stem) const {
  // Frames every 0.25 s (fewer for long replays); the picture picks 12 of them evenly, so a
  // run that ends early still shows its whole course.
  GaitRecording recording(std::max({0.25, settings_.max_time / 400.0, settings_.world.time_step}));
  const algorithms::Evaluation evaluation = run(genome, seed, &recording);
  const auto measure = [&](const char* key) {
    const auto it = evaluation.measures.find(key);
    return it == evaluation.measures.end() ? 0.0 : it->second;
  };
  char title[256];
  std::snprintf(title, sizeof title,
                "%s: fitness %.6g, %.3g m in %.4g s (%.3g cm/s), energy %.4g J, steps %d/%d%s",
                name_.c_str(), evaluation.fitness, measure("distance"), measure("time"),
                100.0 * measure("speed"), measure("energy"), static_cast<int>(measure("steps_left")),
                static_cast<int>(measure("steps_right")), measure("fell") > 0 ? ", fell" : "");
  write_replay_files(
      out_dir, stem, name_, seed, evaluation,
      [&](std::ostream& out) { write_csv(recording, out); },
      [&](std::ostream& out) { write_gait_svg(recording, title, out); });
  return true;
}

void read_common_lgp_biped_params(const LgpBipedGroups& groups, LgpBipedSettings& settings) {
  const std::string& path = groups.path;
  const std::string& model = groups.model;
  settings.model = load_articulated_model(model);
  settings.world = robot_world(groups.physics);
  apply_robot_options(groups.physics, groups.servos, settings.options);
  settings.max_time = groups.stop.max_time();
  settings.energy_budget = groups.stop.energy_budget();
  settings.coast_stop = groups.stop.coast();
  settings.stall_progress = groups.stop.has_stall_progress() ? groups.stop.stall_progress() : 0.0;
  settings.heading_stop = groups.stop.has_heading() ? groups.stop.heading() : 0.0;
  settings.options.obstacle_height_fraction = groups.setup.obstacle_height_fraction();
  settings.options.lift_spring_constant = groups.setup.lift_spring_constant();
  settings.step_share = groups.step_share;
  settings.push_trials = groups.pushes.count();
  settings.push_impulse = groups.pushes.impulse();
  const std::vector<int> held = held_dofs(settings.model, groups.joints, path, model);
  if (!held.empty()) {
    settings.active_dofs.assign(settings.model.num_dofs(), 1);
    for (const int d : held) settings.active_dofs[static_cast<std::size_t>(d)] = 0;
  }
  // A start pose the servos take before the evaluation starts, by the model's DOF names (a
  // universal joint's are name.1 and name.2); unnamed DOFs stay at 0.
  if (!groups.start_pose.angles().empty()) {
    const ArticulatedModel& m = settings.model;
    settings.start_angles.assign(m.num_dofs(), 0.0);
    for (const auto& [name, degrees] : groups.start_pose.angles()) {
      const std::string where = path + ".start_pose.angles[\"" + name + "\"]: ";
      const auto dof = std::find(m.dof_name.begin(), m.dof_name.end(), name);
      if (dof == m.dof_name.end()) {
        throw InvalidInput(where + "not a DOF of " + model);
      }
      const auto d = static_cast<std::size_t>(dof - m.dof_name.begin());
      const double angle = degrees * std::numbers::pi / 180.0;
      if (!std::isfinite(degrees) || angle < m.dof_lower_limit[d] || angle > m.dof_upper_limit[d]) {
        throw InvalidInput(where + std::to_string(degrees) + " degrees is not within the joint's limits");
      }
      settings.start_angles[d] = angle;
    }
  }
  settings.settle_time = groups.start_pose.settle_time();
  // Welds (weld_held, welded) make held DOFs rigid at angle 0: fewer bodies and rows for the
  // solver; a start pose must then leave them at 0.
  settings.options.welded_dofs = welded_dofs(settings.model, groups.joints, held, path, model);
  std::sort(settings.options.welded_dofs.begin(), settings.options.welded_dofs.end());
  for (const int d : settings.options.welded_dofs) {
    const auto u = static_cast<std::size_t>(d);
    if (!settings.start_angles.empty() && settings.start_angles[u] != 0.0) {
      throw InvalidInput(path + ".joints: welds " + settings.model.dof_name[u] +
                         " at 0, and start_pose sets it to another angle");
    }
  }
  auto& schema = settings.schema;
  schema.set_initial_length_mean(groups.lengths.initial_mean());
  schema.set_initial_length_min(static_cast<std::uint32_t>(groups.lengths.initial_min()));
  schema.set_initial_length_max(static_cast<std::uint32_t>(groups.lengths.initial_max()));
  schema.set_max_length(static_cast<std::uint32_t>(groups.lengths.max()));
  if (schema.initial_length_min() > schema.initial_length_max() ||
      schema.initial_length_max() > schema.max_length()) {
    throw InvalidInput(path + ".lengths.initial_max: need initial_min <= initial_max <= max");
  }
}

}  // namespace evo::sim::detail
