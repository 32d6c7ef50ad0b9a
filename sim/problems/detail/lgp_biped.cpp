#include "sim/problems/detail/lgp_biped.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <numbers>
#include <string>

#include "algorithms/contracts.hpp"
#include "algorithms/hash.hpp"
#include "sim/problems/detail/real_genome.hpp"
#include "sim/problems/detail/replay_files.hpp"
#include "sim/problems/detail/robot_params.hpp"
#include "sim/robots/gait_measures.hpp"
#include "sim/text_tokens.hpp"

namespace evo::sim::detail {
namespace {

namespace lgp = algorithms::lgp;

constexpr double kMaxSpeedWindow = 5.0;  // s, for the max_speed measure
constexpr double kCoastStopPath = 0.01;      // m in a coasting window ends a run (coast_stop)
constexpr std::size_t kImuSensors = 12;  // head acc 3, head rate 3, left foot 3, right foot 3
constexpr std::uint64_t kSimulationSeed = 0;  // every evaluation, every replay
constexpr double kStartPoseHoldCheck = 1.0;   // s a start pose must be held after settling
constexpr double kRestWindow = 0.5;           // s at rest that end a run (rest_stop)
constexpr double kRestLinkSpeed = 1e-3;       // m/s
constexpr double kRestJointRate = 1e-2;       // rad/s

int signum_direction(double x, double kappa) {
  if (!std::isfinite(x)) return 0;  // no command from a non-finite register
  if (x > kappa) return 1;
  if (x < -kappa) return -1;
  return 0;
}

}  // namespace

LgpBipedProblem::LgpBipedProblem(std::string name, LgpBipedSettings settings)
    : name_(std::move(name)), settings_(std::move(settings)),
      vrm_(lgp::Vrm::from_schema(settings_.schema)),
      outputs_(vrm_.registers().calculation_registers()) {
  const auto dofs = settings_.model.num_dofs();
  const auto& registers = vrm_.registers();
  if (registers.io_count() != dofs || registers.calculation_count() != dofs) {
    throw InvalidInput("problem.options.model: " + settings_.model.source + " has " +
                       std::to_string(dofs) + " DOFs; the VRM needs one io and one calculation "
                       "register per DOF (" + std::to_string(registers.io_count()) + " and " +
                       std::to_string(registers.calculation_count()) + ")");
  }
  if (settings_.controller == LgpController::kClosedLoopSignum &&
      registers.sensor_count() != 0 && registers.sensor_count() != kImuSensors) {
    throw InvalidInput("problem: the closed-loop VRM takes 0 or 12 sensor registers");
  }
  if (settings_.mirror) build_mirror();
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
      std::string field = name_;
      std::replace(field.begin(), field.end(), '.', '_');
      throw InvalidInput("problem." + field + ".start_pose: the robot falls while it takes this pose "
                         "(settle_time " + std::to_string(settings_.settle_time) + " s)");
    }
  }
}

void LgpBipedProblem::build_mirror() {
  const ArticulatedModel& model = settings_.model;
  if (settings_.controller != LgpController::kClosedLoopSignum) {
    throw InvalidInput("mirror: only for the closed-loop controller (lgp.biped26)");
  }
  if (std::abs(model.forward[0] - 1.0) > 1e-9) {
    throw InvalidInput("problem.params[\"mirror\"]: needs a model whose forward axis is +x (" +
                       model.source + ")");
  }
  const std::size_t dofs = model.num_dofs();
  const auto axis_of = [&](std::size_t d) {
    const auto joint = static_cast<std::size_t>(model.dof_joint[d]);
    return model.dof_axis[d] == 0 ? model.joint_axis1[joint] : model.joint_axis2[joint];
  };
  const auto swapped = [](std::string name) {
    for (const auto& [from, to] : {std::pair{"left", "right"}, std::pair{"right", "left"}}) {
      if (name.rfind(from, 0) == 0) return std::string(to) + name.substr(std::strlen(from));
    }
    return name;
  };
  mirror_dof_.assign(dofs, 0);
  mirror_sign_.assign(dofs, 1.0);
  mirror_right_.assign(dofs, 0);
  for (std::size_t d = 0; d < dofs; ++d) {
    const std::string partner = swapped(model.dof_name[d]);
    const auto it = std::find(model.dof_name.begin(), model.dof_name.end(), partner);
    if (it == model.dof_name.end()) {
      throw InvalidInput("problem.params[\"mirror\"]: DOF " + model.dof_name[d] + " of " + model.source +
                         " has no mirror partner " + partner);
    }
    const auto p = static_cast<std::size_t>(it - model.dof_name.begin());
    // An axis is an axial vector: its mirror image across the x-z plane is (-x, y, -z).
    const Vec3 a = axis_of(p);
    const Vec3 b = axis_of(d);
    const double sign = -a[0] * b[0] + a[1] * b[1] - a[2] * b[2];
    if (std::abs(std::abs(sign) - 1.0) > 1e-6) {
      throw InvalidInput("problem.params[\"mirror\"]: the axis of " + model.dof_name[d] +
                         " is not the mirror image of " + partner + "'s");
    }
    mirror_dof_[d] = p;
    mirror_sign_[d] = sign > 0.0 ? 1.0 : -1.0;
    mirror_right_[d] = model.dof_name[d].rfind("right", 0) == 0 ? 1 : 0;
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
  const auto steps = static_cast<long>(std::llround(settings_.max_time / settings_.world.time_step));
  return steps * push / (settings_.push_trials + 1);
}

algorithms::Evaluation LgpBipedProblem::run_trial(const std::vector<lgp::Program>& programs,
                                                  const std::vector<lgp::Program>& effective, int push,
                                                  GaitRecording* recording) const {
  const ArticulatedModel& model = settings_.model;
  const lgp::RegisterFile& file = vrm_.registers();
  const std::size_t dofs = model.num_dofs();
  const bool closed = settings_.controller == LgpController::kClosedLoopSignum;
  BipedData data(model, settings_.world, settings_.options, kSimulationSeed);
  std::vector<double> registers = file.make_registers();
  std::vector<int> directions(dofs, 0);
  std::vector<double> mirrored = registers;  // mirror: the second run's registers
  std::vector<double> targets(dofs, 0.0);
  // Paper II: the state the program maps to the next one, in register units.
  std::vector<double> state(dofs, settings_.servo_units ? settings_.servo_zero : 0.0);
  if (!settings_.start_angles.empty()) {
    // Deterministic, and checked by the constructor: it cannot fail here.
    EVO_DEMAND(take_start_pose(data, state, targets));
  }
  const double start_time = data.time();  // the evaluation's clock starts in the start pose
  if (recording != nullptr) recording->set_clock_start(start_time);
  const auto active = [&](std::size_t d) {
    return settings_.active_dofs.empty() || settings_.active_dofs[d] != 0;
  };
  const double dt = settings_.world.time_step;
  const auto steps = static_cast<long>(std::llround(settings_.max_time / dt));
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
  // Paper II: the hashes of the states visited, the start state first (measure state_period).
  std::vector<std::uint64_t> visited;
  const auto state_hash = [&] {
    std::uint64_t h = algorithms::kFnv1aOffsetBasis;
    for (const double x : state) h = algorithms::fnv1a_step(h, std::bit_cast<std::uint64_t>(x + 0.0));
    return h;
  };
  if (!closed) {
    visited.reserve(static_cast<std::size_t>(steps) + 1);
    visited.push_back(state_hash());
  }
  if (recording != nullptr) recording->reserve(static_cast<std::size_t>(steps) + 1, dt, model.num_joints());

  const double heading_start = link_heading(model, data, model.torso_link);
  const double heading_limit = settings_.heading_stop * std::numbers::pi / 180.0;
  const Vec3 midpoint_start = data.feet_midpoint();
  const std::array<double, 2> foot_start = {forward_coordinate(model, data.foot_position(Side::kLeft)),
                                            forward_coordinate(model, data.foot_position(Side::kRight))};
  const auto displacement = [&](Side side) {
    return forward_coordinate(model, data.foot_position(side)) - foot_start[static_cast<std::size_t>(side)];
  };
  // max_speed: the feet midpoint's progress over the best window of kMaxSpeedWindow.
  const auto window = std::max<long>(1, std::lround(kMaxSpeedWindow / dt));
  std::vector<double> midpoint_ring(static_cast<std::size_t>(window), 0.0);  // window steps ago
  double best_window_progress = 0.0;

  double sum_fitness = 0.0;  // Paper III eq. 2
  // coast_travel: the feet midpoint's path over the windows of kCoastWindow in which the
  // joints turned by less than kCoastJointMotion in all (a rigid robot).
  CoastMeter coast(std::lround(kCoastWindow / dt), kCoastJointMotion, data.joint_angle(), data.feet_midpoint());
  Footsteps footsteps(settings_.min_swing_time, 0.0);
  JointJitter jitter(data.joint_angle());
  LgpBipedEnd end = LgpBipedEnd::kTime;
  long move_step = 0;
  bool need_move = true;
  // synchronised_moves: the targets a move starts from, this step's, and its length in steps.
  std::vector<double> move_from(dofs, 0.0), move_targets(dofs, 0.0);
  long move_steps = 1;
  // rest_stop: steps in a row at rest at a fixed point of the state map.
  const long rest_window = std::max<long>(1, std::lround(kRestWindow / dt));
  long rest_steps = 0;
  double effective_instructions = 0.0;
  long program_runs = 0;
  long step = 0;
  for (; step < steps; ++step) {
    if (closed) {
      if (step % settings_.control_interval == 0) {
        const std::size_t part =
            effective.size() > 1 && data.time() - start_time >= settings_.dual_switch_time ? 1 : 0;
        const auto& angle = data.joint_angle();
        for (std::size_t j = 0; j < dofs; ++j) {
          registers[file.io_begin() + j] = angle[j];
          registers[file.calculation_begin() + j] = settings_.calculation_angles ? angle[j] : 0.0;
        }
        if (file.sensor_count() == kImuSensors) {
          double* s = registers.data() + file.sensor_begin();
          for (const Vec3* v : {&data.head_acceleration(), &data.head_angular_rate(),
                                &data.foot_acceleration(Side::kLeft),
                                &data.foot_acceleration(Side::kRight)}) {
            for (const double x : *v) *s++ = x;
          }
        }
        if (settings_.mirror) mirrored = registers;  // the inputs, before the run
        lgp::run(effective[part], registers.data());
        effective_instructions += static_cast<double>(effective[part].size());
        ++program_runs;
        for (std::size_t j = 0; j < dofs; ++j) {
          directions[j] = active(j) ? signum_direction(registers[file.calculation_begin() + j],
                                                       settings_.kappa)
                                    : 0;
        }
        if (settings_.mirror) {
          // The same program on the mirror image of the inputs drives the right DOFs.
          for (std::size_t j = 0; j < dofs; ++j) {
            const double image = mirror_sign_[j] * angle[mirror_dof_[j]];
            mirrored[file.io_begin() + j] = image;
            mirrored[file.calculation_begin() + j] = settings_.calculation_angles ? image : 0.0;
          }
          if (file.sensor_count() == kImuSensors) {
            double* m = mirrored.data() + file.sensor_begin();
            const Vec3& acc = data.head_acceleration();
            const Vec3& spin = data.head_angular_rate();
            const Vec3& left = data.foot_acceleration(Side::kLeft);
            const Vec3& right = data.foot_acceleration(Side::kRight);
            // Vectors mirror to (x, -y, z), axial vectors (rates) to (-x, y, -z).
            for (const double x : {acc[0], -acc[1], acc[2], -spin[0], spin[1], -spin[2], right[0], -right[1],
                                   right[2], left[0], -left[1], left[2]}) {
              *m++ = x;
            }
          }
          lgp::run(effective[part], mirrored.data());
          effective_instructions += static_cast<double>(effective[part].size());
          ++program_runs;
          for (std::size_t j = 0; j < dofs; ++j) {
            if (!mirror_right_[j] || !active(j)) continue;
            directions[j] = static_cast<int>(mirror_sign_[j]) *
                            signum_direction(mirrored[file.calculation_begin() + mirror_dof_[j]], settings_.kappa);
          }
        }
        set_direction_commands(model, data, directions);
      }
    } else if (need_move) {
      // One program run = one move: from the current target state to the next.
      for (std::size_t j = 0; j < dofs; ++j) {
        registers[file.io_begin() + j] = state[j];
        registers[file.calculation_begin() + j] = state[j];
      }
      lgp::run(effective[0], registers.data());
      effective_instructions += static_cast<double>(effective[0].size());
      ++program_runs;
      move_from = targets;
      double move_seconds = 0.0;
      for (std::size_t j = 0; j < dofs; ++j) {
        if (!active(j)) continue;  // keeps its start state
        const OpenLoopState next =
            next_open_loop_state(settings_, j, registers[file.calculation_begin() + j], state[j], targets[j]);
        state[j] = next.state;
        targets[j] = next.target;
        move_seconds = std::max(move_seconds, std::abs(targets[j] - move_from[j]) /
                                                  (model.dof_speed[j] * settings_.options.speed_scale));
      }
      move_steps = std::max<long>(1, std::lround(std::ceil(move_seconds / dt)));
      if (!settings_.synchronised_moves) set_servo_targets(model, data, targets);
      visited.push_back(state_hash());
      need_move = false;
      move_step = 0;
    }

    if (!closed && settings_.synchronised_moves) {
      const double share = std::min(1.0, static_cast<double>(move_step + 1) / static_cast<double>(move_steps));
      for (std::size_t j = 0; j < dofs; ++j) move_targets[j] = move_from[j] + share * (targets[j] - move_from[j]);
      set_servo_targets(model, data, move_targets);
    }
    if (step == push_at) push_link(model, data, model.torso_link, push_impulse);
    if (step_biped(model, data) == StepStatus::kBlownUp) {
      end = LgpBipedEnd::kBlowUp;
      break;
    }
    sum_fitness += displacement(Side::kLeft) + displacement(Side::kRight);
    jitter.update(data.joint_angle());
    const bool coasting =
        coast.update(data.joint_angle(), data.feet_midpoint()) > kCoastStopPath && settings_.coast_stop;
    for (const Side side : {Side::kLeft, Side::kRight}) {
      footsteps.update(side, data.foot_on_floor(side), forward_coordinate(model, data.foot_position(side)),
                       data.foot_position(side)[2], data.time());
    }
    const double midpoint = 0.5 * (displacement(Side::kLeft) + displacement(Side::kRight));
    double& window_start = midpoint_ring[static_cast<std::size_t>(step % window)];
    const double window_progress = midpoint - (step >= window ? window_start : 0.0);
    best_window_progress = std::max(best_window_progress, window_progress);
    window_start = midpoint;
    const bool stalled = settings_.stall_progress > 0.0 && step + 1 >= window &&
                         window_progress < settings_.stall_progress;
    if (!closed) {
      ++move_step;
      bool reached = true;
      const auto& angle = data.joint_angle();
      for (std::size_t j = 0; j < dofs && reached; ++j) {
        reached = std::abs(angle[j] - targets[j]) < settings_.move_tolerance;
      }
      need_move = reached || move_step >= settings_.move_max_steps;
    }
    if (recording != nullptr) recording->add(model, data, sum_fitness);
    if (data.fallen()) {
      end = LgpBipedEnd::kFall;
      ++step;
      break;
    }
    if (settings_.energy_budget > 0.0 && data.total_energy() >= settings_.energy_budget) {
      end = LgpBipedEnd::kEnergy;
      ++step;
      break;
    }
    if (closed && settings_.slow_progress &&
        (sum_fitness + settings_.slow_ic) / static_cast<double>(step + 1) <
            (settings_.slow_fc + settings_.slow_ic) / settings_.slow_ic) {
      end = LgpBipedEnd::kSlowProgress;
      ++step;
      break;
    }
    if (coasting) {
      end = LgpBipedEnd::kCoast;
      ++step;
      break;
    }
    if (stalled) {
      end = LgpBipedEnd::kStall;
      ++step;
      break;
    }
    if (heading_limit > 0.0 &&
        std::abs(heading_turn(heading_start, link_heading(model, data, model.torso_link))) > heading_limit) {
      end = LgpBipedEnd::kHeading;
      ++step;
      break;
    }
    if (!closed && settings_.rest_stop) {
      bool rest = visited.size() >= 2 && visited.back() == visited[visited.size() - 2];
      for (std::size_t d = 0; d < dofs && rest; ++d) rest = std::abs(data.joint_rate()[d]) < kRestJointRate;
      for (std::size_t l = 0; l < model.num_links() && rest; ++l) {
        const Vec3 v = data.link_velocity(static_cast<int>(l));
        rest = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) < kRestLinkSpeed;
      }
      rest_steps = rest ? rest_steps + 1 : 0;
      if (rest_steps >= rest_window) {
        end = LgpBipedEnd::kRest;
        ++step;
        break;
      }
    }
  }

  algorithms::Evaluation evaluation;
  auto& m = evaluation.measures;
  m["end"] = static_cast<double>(end);
  m["effective_length"] = program_runs > 0 ? effective_instructions / static_cast<double>(program_runs) : 0.0;
  m["length"] = programs.empty() ? 0.0 : static_cast<double>(programs[0].size());
  m["program_runs"] = static_cast<double>(program_runs);
  if (!closed) {
    // The period of the state sequence at its end: 1 for a fixed point (a held pose once the
    // move is done), k for a cycle of k states, 0 if the last state had not occurred before.
    double period = 0.0;
    for (std::size_t i = visited.size() - 1; i-- > 0;) {
      if (visited[i] == visited.back()) {
        period = static_cast<double>(visited.size() - 1 - i);
        break;
      }
    }
    m["state_period"] = period;
  }
  if (end == LgpBipedEnd::kBlowUp) {
    // The sensors are unspecified after a blow-up: a flagged result, nothing measured.
    m["blown_up"] = 1.0;
    m["time"] = data.time() - start_time;
    evaluation.fitness = 0.0;
    return evaluation;
  }
  const double time = data.time() - start_time;
  const double distance = 0.5 * (displacement(Side::kLeft) + displacement(Side::kRight));
  m["blown_up"] = 0.0;
  m["time"] = time;
  m["distance"] = distance;
  m["speed"] = time > 0.0 ? distance / time : 0.0;
  m["max_speed"] = best_window_progress / std::min(kMaxSpeedWindow, std::max(time, dt));
  m["fell"] = data.fallen() ? 1.0 : 0.0;
  m["energy"] = data.total_energy();
  m["steps_left"] = footsteps.steps(Side::kLeft);
  m["steps_right"] = footsteps.steps(Side::kRight);
  m["jitter"] = jitter.mean();
  // step_share: the share of the feet's forward travel made in swings (a foot off the floor),
  // 1 when the feet did not move forward; a slide along the floor has share 0.
  const double travel = displacement(Side::kLeft) + displacement(Side::kRight);
  const double share = travel > 0.0 ? std::clamp(footsteps.swing_travel() / travel, 0.0, 1.0) : 1.0;
  const double share_factor = 1.0 - settings_.step_share + settings_.step_share * share;
  m["swing_travel"] = footsteps.swing_travel();
  m["coast_travel"] = coast.travel();
  m["swing_share"] = share;
  m["head_height"] = data.head_height();
  m["head_height_start"] = data.start_head_height();
  // heading: how far the robot turned (the torso, degrees, positive to the left); lateral:
  // the feet midpoint's travel to the left of the forward axis, m.
  const double turn = heading_turn(heading_start, link_heading(model, data, model.torso_link));
  m["heading"] = turn * 180.0 / std::numbers::pi;
  const Vec3 mid = data.feet_midpoint();
  m["lateral"] = -model.forward[1] * (mid[0] - midpoint_start[0]) + model.forward[0] * (mid[1] - midpoint_start[1]);
  if (closed) {
    double fitness = sum_fitness * share_factor;
    if (settings_.footstep_penalty) {
      fitness /= std::sqrt(std::max(1.0, static_cast<double>(footsteps.steps())));
    }
    evaluation.fitness = fitness;
  } else {
    const double h_stop = std::max(data.head_height(), 1e-6);
    evaluation.fitness = settings_.weight_w * (1.0 - data.start_head_height() / h_stop) + travel * share_factor;
  }
  if (!std::isfinite(evaluation.fitness)) {
    m["blown_up"] = 1.0;
    evaluation.fitness = 0.0;
  }
  return evaluation;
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

OpenLoopState next_open_loop_state(const LgpBipedSettings& settings, std::size_t dof, double x,
                                   double state, double target) {
  if (!std::isfinite(x)) return {state, target};
  const ArticulatedModel& model = settings.model;
  const double lower = model.dof_lower_limit[dof], upper = model.dof_upper_limit[dof];
  if (!settings.servo_units) {
    const double angle = std::clamp(x, lower, upper);
    return {angle, angle};
  }
  const double zero = settings.servo_zero, unit = settings.servo_rad_per_unit;
  // The integer set values whose angles lie within the joint's limits.
  const double lo = std::clamp(std::ceil(zero + lower / unit), settings.servo_min_value, settings.servo_max_value);
  const double hi = std::clamp(std::floor(zero + upper / unit), lo, settings.servo_max_value);
  const double value = std::round(std::clamp(x, lo, hi));
  return {value, std::clamp((value - zero) * unit, lower, upper)};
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
