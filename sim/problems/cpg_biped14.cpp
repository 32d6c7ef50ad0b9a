// cpg.biped14: Paper VI (docs/papers/cpg.md): the 14-DOF biped (examples/cpg/models/biped14.model) driven by
// Paper VI's CPG network (algorithms/cpg/paper6_network.hpp). Parameters: CpgBiped14Params
// (sim/problems/params/cpg.proto; `evo problems cpg.biped14`). Mode ANGLE (thesis §5.5.1:
// each joint's CPG output ψ, times angle_gain, is the joint's target angle, which its servo
// follows, a velocity servo or a PD regulator) or TORQUE (Paper VI: ψ times torque_gain times
// the DOF's max torque is the joint torque, clamped to the max; held joints are servoed to 0).
// Fitness F = x − |y|: the pelvis' forward distance minus its sideways deviation (Paper VI
// §III-C). A hip-ground contact (a link other than the feet on the ground, or the upper body
// down) ends the evaluation with the F reached so far (Paper VI: "prevents crawling"). A
// diverging CPG network or a physics blow-up ends it with fitness 0 and measure diverged /
// blown_up 1.
//
// Ours, besides the paper: the fitness terms (CpgBiped14Fitness), random pushes and several
// trials per schedule, gait modulation with several schedules (each evaluation runs every
// one and keeps the mean F, measures schedule_falls and schedule_worst; replays run the
// first), joint gains and offsets, a steering reflex, the genes' bounds, and the physics
// (the robots' physics and servos groups, with cpg.biped14's defaults: biped14_world_config
// says which settings were measured to matter; joints welded instead of servoed to 0 save
// bodies and rows).
// Measures besides F: single_support and airborne (the shares of steps with one foot and with
// no foot on the ground), foot_lift (m), on_support, swings and swing_travel, jitter (the mean
// |second difference| of the joint angles, rad per step: the solver noise and vibration a
// gait rides on, docs/papers/cpg.md), coast_travel (the feet's path over 0.5 s windows in
// which the joints turned under 1 mrad in all), heading (rad about the vertical, positive to
// the left, a running mean over about a second) and heading_mean_abs. write_replay adds
// <stem>_joints.csv/.svg (joint angles and the left knee's phase portrait) and
// <stem>_speed.csv/.svg (forward speed over the last second against time, the schedule's
// events marked). The CPG network is integrated in 5 ms RK4 steps whatever the world's step.
//
// A walk is composed of parts in sim/problems/detail/: the controller (network, schedule
// events, RK4, commands, steering: cpg_biped14_controller), the pushes (cpg_biped14_pushes),
// the measures accumulated per step (biped14_walk_measures), the fitness terms
// (cpg_biped14_fitness) and, in replays, the trace behind the joint and speed pictures
// (cpg_biped14_trace) besides the GaitRecording of sim/gait_recording.hpp.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "algorithms/contracts.hpp"
#include "algorithms/cpg/gait_schedule.hpp"
#include "algorithms/cpg/paper6_network.hpp"
#include "algorithms/problem.hpp"
#include "sim/gait_recording.hpp"
#include "sim/problems/builtin.hpp"
#include "sim/problems/detail/biped14_walk_measures.hpp"
#include "sim/problems/detail/cpg_biped14_controller.hpp"
#include "sim/problems/detail/cpg_biped14_fitness.hpp"
#include "sim/problems/detail/cpg_biped14_pushes.hpp"
#include "sim/problems/detail/cpg_biped14_trace.hpp"
#include "sim/problems/detail/gait_walk.hpp"
#include "sim/problems/detail/real_genome.hpp"
#include "sim/problems/detail/replay_files.hpp"
#include "sim/problems/detail/robot_params.hpp"
#include "sim/problems/params/cpg.pb.h"
#include "sim/robots/biped14.hpp"

namespace evo::sim {
namespace {

namespace cpg = algorithms::cpg;

constexpr std::uint64_t kSimulationSeed = 0;
// The largest time_step x pd.stiffness / pd.damping accepted (biped14 standing with its
// CPG outputs at 0 stays up at 1.2 and topples at 1.3).
constexpr double kMaxPdStepRatio = 1.0;

struct Config {
  SupportConfig support;
  WorldConfig world;
  BipedOptions options;
  double duration{0.0};
  detail::CpgControlSettings control;
  // Ours (a robustness test): random pushes per walk, drawn from the task seed or their own.
  detail::RandomPushSettings random_pushes;
  detail::CpgBiped14FitnessTerms fitness;
  // Every schedule walked this many times, each with its own draws (random pushes,
  // initial_state_noise), F the mean.
  int trials{1};
  std::vector<int> locked;  // DOF indices
  // Gait modulation (thesis §5.5.2): the schedule of bias, time-scale, stop, go and switch
  // events (the initial bias level is in it).
  cpg::GaitSchedule schedule;
  // Ours (modulation.schedules S1, S2, ...): schedule is S1 and these the rest; an evaluation
  // runs every one and keeps the mean F (a gait that survives a stop at any phase).
  std::vector<cpg::GaitSchedule> scenarios;
  // The genes' bounds (params weight_bound, feedback_bound; Paper6Network::lower/upper).
  std::vector<double> lower{cpg::Paper6Network::lower()};
  std::vector<double> upper{cpg::Paper6Network::upper()};
};

class CpgBiped14 final : public algorithms::Problem {
 public:
  CpgBiped14(ArticulatedModel model, Config config)
      : model_(std::move(model)), config_(std::move(config)), dofs_(detail::cpg_joint_dofs(model_)) {}

  std::string name() const override { return "cpg.biped14"; }
  /// The seed only draws random initial CPG states and random pushes.
  bool seed_independent() const override {
    return config_.control.initial_state_noise == 0.0 &&
           (config_.random_pushes.count == 0 || config_.random_pushes.seed >= 0);
  }

  proto::GenomeSchema schema() const override {
    proto::GenomeSchema schema;
    schema.set_kind(proto::GenomeSchema::REAL_VECTOR);
    for (const double v : config_.lower) schema.add_lower(v);
    for (const double v : config_.upper) schema.add_upper(v);
    return schema;
  }

  std::map<std::string, std::vector<std::uint32_t>> gene_groups() const override {
    return cpg::Paper6Network::gene_groups();
  }

  algorithms::Evaluation evaluate(const proto::Genome& genome, std::uint64_t seed) const override {
    algorithms::Evaluation e = run(genome, seed, config_.schedule, nullptr);
    if (config_.scenarios.empty() && config_.trials == 1) return e;
    // Ours (option schedules, param trials): F is the mean over every schedule's walks, the
    // measures are the first walk's. Trial k > 0 draws from trial_seed(seed, k); walk i of
    // a trial draws its pushes from the same seed (or trial_seed(push_seed, k)) mixed with i.
    double sum = e.fitness, worst = e.fitness, falls = e.measures.at("fell");
    int walks = 1;
    auto tally = [&](const algorithms::Evaluation& walk) {
      sum += walk.fitness;
      worst = std::min(worst, walk.fitness);
      falls += walk.measures.at("fell");  // every run reports it
      ++walks;
    };
    for (int trial = 0; trial < config_.trials; ++trial) {
      const std::uint64_t trial_seed = detail::trial_seed(seed, trial);
      if (trial > 0) tally(run(genome, trial_seed, config_.schedule, nullptr, nullptr, 0, trial));
      for (std::size_t i = 0; i < config_.scenarios.size(); ++i) {
        tally(run(genome, trial_seed, config_.scenarios[i], nullptr, nullptr, i + 1, trial));
      }
    }
    e.fitness = sum / static_cast<double>(walks);
    e.measures["schedule_falls"] = falls;
    e.measures["schedule_worst"] = worst;
    e.measures["walks"] = walks;
    return e;
  }

  bool write_replay(const proto::Genome& genome, std::uint64_t seed, const std::filesystem::path& out_dir,
                    const std::string& stem) const override {
    GaitRecording recording(0.5);
    detail::CpgBiped14Trace trace(dofs_, config_.world.time_step);
    const auto e = run(genome, seed, config_.schedule, &recording, &trace);
    detail::write_replay_files(
        out_dir, stem, name(), seed, e, [&](std::ostream& csv) { write_csv(recording, csv); },
        [&](std::ostream& svg) {
          std::ostringstream title;
          title << "cpg.biped14: F = " << e.fitness << " m in " << e.measures.at("time") << " s";
          write_gait_svg(recording, title.str(), svg);
        });
    trace.write_files(out_dir, stem, config_.schedule);  // after write_replay_files made out_dir
    return true;
  }

 private:
  // One walk of `schedule` (walk `walk` of trial `trial`, for the random pushes' draws).
  algorithms::Evaluation run(const proto::Genome& genome, std::uint64_t seed, const cpg::GaitSchedule& schedule,
                             GaitRecording* recording, detail::CpgBiped14Trace* trace = nullptr,
                             std::size_t walk = 0, int trial = 0) const {
    const auto& values = detail::real_genes(genome, cpg::kPaper6Genes, name());
    std::vector<double> genes(values.begin(), values.end());
    for (std::size_t i = 0; i < genes.size(); ++i) {
      if (genes[i] < config_.lower[i] || genes[i] > config_.upper[i]) {
        throw InvalidInput("genome.real.values[" + std::to_string(i) + "]: outside its bounds (problem cpg.biped14)");
      }
    }
    const double duration = config_.duration;
    const double dt = config_.world.time_step;
    // Paper VI (EvoDyn) has no noise: every individual runs under identical conditions, so
    // the task seed is used only for random initial CPG states (initial_state_noise > 0) and
    // random pushes, and dRand (QuickStep's constraint order) always starts the same.
    Biped14 robot(model_, config_.world, config_.options, config_.support, kSimulationSeed);
    for (const int dof : config_.locked) robot.set_locked(dof, true);
    detail::CpgBiped14Controller controller(config_.control, model_, dofs_, std::move(genes), schedule, dt, seed);
    detail::CpgBiped14Pushes pushes(schedule, config_.random_pushes, config_.support, seed, walk, trial, duration,
                                    model_.forward);
    const int torso = model_.find_link("torso");
    detail::Biped14WalkMeasures measures(model_, robot, dt, config_.fitness.swing_time, config_.fitness.swing_height);
    detail::FallLookback lookback(config_.fitness.fall_lookback, dt);
    const auto steps = static_cast<long>(std::lround(duration / dt));
    if (recording != nullptr) recording->reserve(static_cast<std::size_t>(steps), dt, model_.num_joints());
    algorithms::Evaluation e;
    e.measures["diverged"] = 0.0;
    e.measures["blown_up"] = 0.0;
    e.measures["fell"] = 0.0;
    detail::Biped14WalkMeasures::write_unmeasured(e);  // as 0 in a walk cut short
    auto cut_short = [&](const char* measure) {
      e.measures[measure] = 1.0;
      e.measures["time"] = robot.data().time();
      return e;  // fitness 0
    };
    double x = 0.0, y = 0.0;
    bool fell = false;
    for (long t = 0; t < steps; ++t) {
      // The step's start time from the step count (exact at the schedule's times, where the
      // accumulated world time may fall a rounding error short).
      const double now = static_cast<double>(t) * dt;
      if (!controller.step(robot, now, measures.heading())) return cut_short("diverged");
      pushes.apply(robot, torso, now, dt);
      if (robot.step() != StepStatus::kOk) return cut_short("blown_up");
      measures.update(robot);
      measures.progress(robot, x, y);
      const double f = detail::running_fitness(config_.fitness, x, y, measures);
      lookback.record(measures.steps(), f);
      if (recording != nullptr) recording->add(model_, robot.data(), f);
      if (trace != nullptr) trace->add(robot, controller, x);
      if (robot.hip_on_ground()) {
        fell = true;
        break;
      }
    }
    measures.progress(robot, x, y);
    const double time = robot.data().time();
    const double running = detail::running_fitness(config_.fitness, x, y, measures);
    e.fitness = detail::final_fitness(config_.fitness, running, fell, time, duration, lookback, measures);
    e.measures["fell"] = fell ? 1.0 : 0.0;
    measures.write(e);
    e.measures["time"] = time;
    e.measures["distance"] = x;
    e.measures["deviation"] = y;
    e.measures["speed"] = time > 0 ? x / time : 0.0;
    e.measures["support_dropped_at"] = robot.support_dropped_at();
    return e;
  }

  ArticulatedModel model_;
  Config config_;
  detail::CpgJointDofs dofs_;
};

}  // namespace

void register_cpg_biped14(algorithms::ProblemRegistry& registry) {
  registry.add<proto::CpgBiped14Params>(
      [](const proto::CpgBiped14Params& params,
         const proto::ProblemSpec&) -> std::unique_ptr<const algorithms::Problem> {
        const std::string path = "problem.cpg_biped14";
        ArticulatedModel model = load_articulated_model(params.model());
        Config c;
        const proto::PostureSupport& support = params.support();
        c.support.kind = support.kind() == proto::PostureSupport::FOUR_POINT  ? SupportKind::kFourPoint
                         : support.kind() == proto::PostureSupport::TWO_POINT ? SupportKind::kTwoPoint
                                                                              : SupportKind::kNone;
        c.support.duration = support.duration() == proto::PostureSupport::FIRST_SECONDS ? SupportDuration::kFirstSeconds
                             : support.duration() == proto::PostureSupport::UNTIL_HIP_BELOW
                                 ? SupportDuration::kUntilHipBelow
                                 : SupportDuration::kWholeRun;
        c.support.height = support.height();
        c.support.distance = support.distance();
        c.support.seconds = support.seconds();
        c.support.hip_threshold = support.hip_threshold();
        const proto::Physics& physics = params.physics();
        if (physics.time_step() < 0.001 || physics.time_step() > 0.02) {
          throw InvalidInput(path + ".physics.time_step: biped14 takes steps of 0.001 to 0.02 s");
        }
        c.world = detail::robot_world(physics);
        detail::apply_robot_options(physics, params.servos(), c.options);
        c.duration = params.max_time();
        const proto::CpgBiped14Fitness& fitness = params.fitness();
        detail::CpgBiped14FitnessTerms& terms = c.fitness;
        terms.fall_scaling = fitness.fall_scaling();
        terms.fall_lookback = fitness.fall_lookback();
        terms.support_penalty = fitness.support_penalty();
        terms.step_fitness = fitness.step_fitness();
        terms.jitter_scale = fitness.jitter_scale();
        terms.alive_bonus = fitness.alive_bonus();
        terms.single_support_target = fitness.single_support_target();
        terms.heading_penalty = fitness.heading_penalty();
        terms.swing_time = fitness.swing_time();
        terms.swing_height = fitness.swing_height();
        detail::CpgControlSettings& control = c.control;
        control.feedback = params.feedback();
        control.steer_gain = params.steer_gain();
        control.angle_gain = params.angle_gain();
        control.initial_state_noise = params.initial_state_noise();
        control.torque_gain = params.torque_gain();
        control.torque_mode = params.mode() == proto::CpgBiped14Params::TORQUE;
        c.random_pushes.count = params.random_pushes().count();
        c.random_pushes.seed = params.random_pushes().has_seed() ? params.random_pushes().seed() : -1;
        c.random_pushes.force = params.random_pushes().force();
        c.random_pushes.seconds = params.random_pushes().seconds();
        c.trials = params.trials();
        // Thesis §5.5.1: "the appropriate motor torques were generated via a set of standard PD
        // regulators"; our velocity servo is the default the earlier runs used.
        if (params.servo() == proto::CpgBiped14Params::PD) {
          if (control.torque_mode) {
            throw InvalidInput(path + ".servo: PD servos follow target angles; they need mode ANGLE, not TORQUE");
          }
          c.options.pd_stiffness = params.pd().stiffness();
          c.options.pd_damping = params.pd().damping();
          // The spring is explicit: over one step it moves a joint by time_step k_p / k_d of its
          // error (the damping limits the speed to the spring's torque over it), so at 2 it
          // overshoots as far as it started; biped14 standing still topples from 1.3 (measured).
          c.options.pd_implicit_spring = params.pd().implicit();
          const double ratio = c.options.pd_stiffness * c.world.time_step / c.options.pd_damping;
          if (!c.options.pd_implicit_spring && ratio > kMaxPdStepRatio) {
            std::ostringstream why;
            why << path << ".pd.stiffness: " << c.options.pd_stiffness << " x time_step " << c.world.time_step
                << " / damping " << c.options.pd_damping << " = " << ratio << " exceeds " << kMaxPdStepRatio
                << ": the PD's spring outruns its damping within a step and the joints oscillate; lower "
                   "stiffness or time_step, or raise damping (or set implicit)";
            throw InvalidInput(why.str());
          }
        }
        const proto::GaitModulation& m = params.modulation();
        cpg::GaitScheduleSettings modulation;
        modulation.initial_bias = m.bias_scale();
        modulation.ramp = m.ramp();
        modulation.switch_bias = m.switch_bias();
        modulation.switch_ramp = m.switch_ramp();
        const std::string field = path + ".modulation.schedules";
        c.schedule = cpg::GaitSchedule::parse(m.schedules().empty() ? "" : m.schedules(0), modulation, field);
        for (int k = 1; k < m.schedules_size(); ++k) {
          c.scenarios.push_back(cpg::GaitSchedule::parse(m.schedules(k), modulation, field));
        }
        c.lower = cpg::Paper6Network::lower(params.weight_bound(), params.feedback_bound());
        c.upper = cpg::Paper6Network::upper(params.weight_bound(), params.feedback_bound());
        if (!m.switch_genome().empty()) {
          control.switch_genes =
              detail::read_switch_genes(m.switch_genome(), path + ".modulation.switch_genome", c.lower, c.upper);
        }
        const bool any_switch = c.schedule.has_switch() ||
                                std::any_of(c.scenarios.begin(), c.scenarios.end(),
                                            [](const cpg::GaitSchedule& g) { return g.has_switch(); });
        if (any_switch && control.switch_genes.empty()) {
          throw InvalidInput(field + ": 'switch' needs modulation.switch_genome (the genome file of the "
                             "network to switch to)");
        }
        control.joint_gain = detail::joint_values(params.joint_gains(), path + ".joint_gains", 1.0, 0.0, 10.0);
        control.joint_offset = detail::joint_values(params.joint_offsets(), path + ".joint_offsets", 0.0, -1.5, 1.5);
        if (control.torque_mode && std::any_of(control.joint_offset.begin(), control.joint_offset.end(),
                                               [](double v) { return v != 0.0; })) {
          throw InvalidInput(path + ".joint_offsets: target-angle offsets need mode ANGLE, not TORQUE");
        }
        c.locked = detail::held_dofs(model, params.joints(), path, params.model());
        c.options.welded_dofs = detail::welded_dofs(model, params.joints(), c.locked, path, params.model());
        if (control.steer_gain != 0.0) {
          if (control.torque_mode) {
            throw InvalidInput(path + ".steer_gain: the steering reflex needs mode ANGLE, not TORQUE");
          }
          for (const char* hip : {"left_hip3", "right_hip3"}) {
            if (std::find(c.locked.begin(), c.locked.end(), model.find_dof(hip)) != c.locked.end()) {
              throw InvalidInput(path + ".steer_gain: the steering reflex moves " + hip +
                                 ", which joints.held holds");
            }
          }
        }
        return std::make_unique<CpgBiped14>(std::move(model), std::move(c));
      });
}

}  // namespace evo::sim
