// cpg.biped14: Paper VI (SPEC §8): the 14-DOF biped (examples/models/biped14.model) driven by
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
// (Biped14Physics: a 5 ms step is kept, 6.25 ms and 7.5 ms make the evolved walkers fall; so
// are the link-link collisions; joints welded instead of servoed to 0 save bodies and rows).
// Measures besides F: single_support and airborne (the shares of steps with one foot and with
// no foot on the ground), foot_lift (m), on_support, swings and swing_travel, jitter (the mean
// |second difference| of the joint angles, rad per step: the solver noise and vibration a
// gait rides on, docs/papers/cpg.md), coast_travel (the feet's path over 0.5 s windows in
// which the joints turned under 1 mrad in all), heading (rad about the vertical, positive to
// the left, a running mean over about a second) and heading_mean_abs. write_replay adds
// <stem>_joints.csv/.svg (joint angles and the left knee's phase portrait) and
// <stem>_speed.csv/.svg (forward speed over the last second against time, the schedule's
// events marked). The CPG network is integrated in 5 ms RK4 steps whatever the world's step.

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>
#include <memory>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include <google/protobuf/io/tokenizer.h>
#include <google/protobuf/text_format.h>

#include "algorithms/contracts.hpp"
#include "algorithms/cpg/gait_schedule.hpp"
#include "algorithms/cpg/paper6_network.hpp"
#include "algorithms/problem.hpp"
#include "algorithms/rng.hpp"
#include "sim/gait_recording.hpp"
#include "sim/problems/builtin.hpp"
#include "sim/problems/detail/gait_walk.hpp"
#include "sim/problems/detail/real_genome.hpp"
#include "sim/problems/detail/replay_files.hpp"
#include "sim/problems/detail/robot_params.hpp"
#include "sim/problems/params/cpg.pb.h"
#include "sim/robots/biped14.hpp"
#include "sim/robots/gait_measures.hpp"
#include "sim/text_tokens.hpp"

namespace evo::sim {
namespace {

namespace cpg = algorithms::cpg;

constexpr std::uint64_t kSimulationSeed = 0;
// The largest time_step x pd.stiffness / pd.damping accepted (biped14 standing with its
// CPG outputs at 0 stays up at 1.2 and topples at 1.3).
constexpr double kMaxPdStepRatio = 1.0;
// Ours: the CPG network is integrated with 5 ms RK4 steps whatever the physics step (a
// 10 ms world step takes two of them, with the sensors of the step's start).
constexpr double kCpgTimeStep = 0.005;
// The networks' time constants start unscaled; a schedule's `time=` events scale them.
constexpr double kInitialTimeScale = 1.0;

// The DOF each joint CPG drives, and whether its output is mirrored on the right side.
struct JointDof {
  const char* dof;
  double mirror;
};
const JointDof kJointDofs[cpg::kPaper6Joints] = {
    {"left_hip.1", 1}, {"left_hip.2", 1}, {"left_hip3", 1}, {"left_knee", 1}, {"left_ankle.1", 1}, {"left_ankle.2", 1},
    {"right_hip.1", 1}, {"right_hip.2", -1}, {"right_hip3", -1}, {"right_knee", 1}, {"right_ankle.1", 1}, {"right_ankle.2", -1},
    {"waist.1", 1}, {"waist.2", 1}};

struct Config {
  SupportConfig support;
  Biped14Physics physics;
  double duration{0.0};
  bool feedback{true};
  double angle_gain{1.0};
  // Ours: a factor on angle_gain (torque_gain) per joint CPG, from option joint_gains
  // ("hip2=0.3,ankle=0.5": the joint on both sides); 1 = Paper VI.
  std::array<double, cpg::kPaper6Joints> joint_gain{1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1};
  // Ours: radians added to a joint CPG's target angle, from option joint_offsets (angle mode).
  std::array<double, cpg::kPaper6Joints> joint_offset{};
  double initial_state_noise{0.0};  // thesis §5.5.2 robustness test; 0: fixed initial states
  // Ours (a robustness test): random_pushes pushes of push_force N for push_seconds s on the
  // torso per walk, each at a random time after the support's first second plus one and in a
  // random horizontal direction, drawn from the task seed; trials: every schedule walked this
  // many times, each with its own draws (random pushes, initial_state_noise), F the mean.
  int random_pushes{0};
  // push_seed >= 0: the random pushes drawn from it instead of the task seed, the same for
  // every genome (common random numbers: a deterministic, comparable F); -1: the task seed.
  std::int64_t push_seed{-1};
  double push_force{10.0};
  double push_seconds{cpg::GaitSchedule::kDefaultPushSeconds};
  int trials{1};
  bool fall_scaling{false};         // ours: a fall keeps F times the share of the run it lasted
  double fall_lookback{0.0};        // ours: a fall keeps the F of this many seconds before it
  // Paper VI Method 1's second strategy: F times the share of the run's steps on which no
  // support end touched the ground.
  bool support_penalty{false};
  // Ours: the weight s of F = (1 - s) x + s min(x, half the feet's swing travel) - |y|
  // (Footsteps): at 1 distance made without steps does not count; a swing is at least
  // swing_time s off the floor and swing_height m up.
  double step_fitness{0.0};
  double jitter_scale{0.0};  // ours: F times jitter_scale / (jitter_scale + jitter); 0: off
  double alive_bonus{0.0};   // ours: added to F times the share of the run the robot stayed up
  // Ours: F times min(1, single_support / single_support_target); 0: off.
  double single_support_target{0.0};
  double heading_penalty{0.0};  // ours: m off F per rad of mean |heading| over the run; 0: off
  // Ours: rad of hip yaw (both hips, in the joints' own sense) per rad of heading; 0: off.
  double steer_gain{0.0};
  double swing_time{0.1};
  double swing_height{0.01};
  bool torque_mode{false};
  double torque_gain{1.0};
  std::vector<int> locked;  // DOF indices
  // Gait modulation (thesis §5.5.2): the schedule of bias, time-scale, stop, go and switch
  // events (the initial bias level is in it).
  cpg::GaitSchedule schedule;
  // Ours (modulation.schedules S1, S2, ...): schedule is S1 and these the rest; an evaluation
  // runs every one and keeps the mean F (a gait that survives a stop at any phase).
  std::vector<cpg::GaitSchedule> scenarios;
  std::vector<double> switch_genes;  // the network `switch` changes to (empty: none)
  // The genes' bounds (params weight_bound, feedback_bound; Paper6Network::lower/upper).
  std::vector<double> lower{cpg::Paper6Network::lower()};
  std::vector<double> upper{cpg::Paper6Network::upper()};
};

// Joint angles for the replay's plots.
struct JointTrace {
  std::vector<double> time, hip, knee, knee_rate, ankle, bias;
  std::vector<double> forward, time_scale;  // pelvis forward distance x; τ scale
  std::vector<int> network;                 // 0 the genome's, 1 after a switch
  std::vector<int> left_contact, right_contact;  // the feet's touch sensors (e)
  std::vector<double> hip_target, knee_target;   // the left hip1 and knee commands
};

// Forward speed over the trailing second (or the time so far) at sample i.
double trailing_speed(const JointTrace& j, std::size_t i) {
  std::size_t k = i;
  while (k > 0 && j.time[i] - j.time[k - 1] <= 1.0) --k;
  const double dt = j.time[i] - j.time[k];
  return dt > 0.0 ? (j.forward[i] - j.forward[k]) / dt : 0.0;
}

// Reads the genome of a BestIndividual or Genome text file for option `field`.
std::vector<double> read_switch_genes(const std::string& path, const std::string& field, const std::vector<double>& lo,
                                      const std::vector<double>& hi) {
  // A genome file is small text; never read a device or a huge file (fuzzed job files).
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error) || std::filesystem::file_size(path, error) > (1u << 24) || error) {
    throw InvalidInput(field + ": cannot read '" + path + "' (not a regular file of at most 16 MiB)");
  }
  std::ifstream in(path);
  if (!in) throw InvalidInput(field + ": cannot read '" + path + "'");
  std::stringstream text;
  text << in.rdbuf();
  // Quiet: a Genome file is expected to fail as a BestIndividual.
  class Quiet final : public google::protobuf::io::ErrorCollector {
   public:
    void AddError(int, google::protobuf::io::ColumnNumber, const std::string&) override {}
  } quiet;
  google::protobuf::TextFormat::Parser parser;
  parser.RecordErrorsTo(&quiet);
  proto::BestIndividual best;
  proto::Genome genome;
  if (parser.ParseFromString(text.str(), &best) && best.has_genome()) {
    genome = best.genome();
  } else if (!parser.ParseFromString(text.str(), &genome)) {
    throw InvalidInput(field + ": '" + path + "' is neither a BestIndividual nor a Genome in text format");
  }
  if (!genome.has_real() || genome.real().values_size() != cpg::kPaper6Genes) {
    throw InvalidInput(field + ": '" + path + "' does not hold a genome of " +
                       std::to_string(cpg::kPaper6Genes) + " real genes");
  }
  std::vector<double> genes(genome.real().values().begin(), genome.real().values().end());
  for (std::size_t i = 0; i < genes.size(); ++i) {
    if (!(genes[i] >= lo[i] && genes[i] <= hi[i])) {
      throw InvalidInput(field + ": gene " + std::to_string(i) + " of '" + path + "' is outside its bounds");
    }
  }
  return genes;
}

// joint_gains and joint_offsets: NAME -> VALUE with NAME a joint CPG of both sides (hip1, hip2,
// hip3, knee, ankle, foot) or waist1, waist2, and VALUE in [lo, hi]; joints not named get
// `fallback`.
std::array<double, cpg::kPaper6Joints> joint_values(const google::protobuf::Map<std::string, double>& given,
                                                    const std::string& field, double fallback, double lo, double hi) {
  std::array<double, cpg::kPaper6Joints> values;
  values.fill(fallback);
  const std::map<std::string, std::vector<int>> names = {
      {"hip1", {cpg::kLeftHip1, cpg::kLeftHip1 + 6}}, {"hip2", {cpg::kLeftHip2, cpg::kLeftHip2 + 6}},
      {"hip3", {cpg::kLeftHip3, cpg::kLeftHip3 + 6}}, {"knee", {cpg::kLeftKnee, cpg::kLeftKnee + 6}},
      {"ankle", {cpg::kLeftAnkle, cpg::kLeftAnkle + 6}}, {"foot", {cpg::kLeftFoot, cpg::kLeftFoot + 6}},
      {"waist1", {12}}, {"waist2", {13}}};
  for (const auto& [name, value] : given) {
    const auto it = names.find(name);
    if (it == names.end() || !(value >= lo && value <= hi)) {
      std::ostringstream why;
      why << field << "[\"" << name << "\"]: " << value
          << " is not a joint CPG (hip1, hip2, hip3, knee, ankle, foot, waist1, waist2) with a value in [" << lo
          << ", " << hi << "]";
      throw InvalidInput(why.str());
    }
    for (const int j : it->second) values[static_cast<std::size_t>(j)] = value;
  }
  return values;
}

class CpgBiped14 final : public algorithms::Problem {
 public:
  CpgBiped14(ArticulatedModel model, Config config) : model_(std::move(model)), config_(std::move(config)) {
    for (int j = 0; j < cpg::kPaper6Joints; ++j) {
      const int dof = model_.find_dof(kJointDofs[j].dof);
      if (dof < 0) throw InvalidInput("problem.options.model: " + model_.source + " has no DOF " + kJointDofs[j].dof);
      dof_[static_cast<std::size_t>(j)] = dof;
    }
    hip3_[0] = model_.find_dof("left_hip3");
    hip3_[1] = model_.find_dof("right_hip3");
  }

  std::string name() const override { return "cpg.biped14"; }
  /// The seed only draws random initial CPG states and random pushes.
  bool seed_independent() const override {
    return config_.initial_state_noise == 0.0 && (config_.random_pushes == 0 || config_.push_seed >= 0);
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
    algorithms::Evaluation e = run(genome, seed, config_.duration, config_.schedule, nullptr);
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
      if (trial > 0) tally(run(genome, trial_seed, config_.duration, config_.schedule, nullptr, nullptr, 0, trial));
      for (std::size_t i = 0; i < config_.scenarios.size(); ++i) {
        tally(run(genome, trial_seed, config_.duration, config_.scenarios[i], nullptr, nullptr, i + 1, trial));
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
    JointTrace joints;
    const auto e = run(genome, seed, config_.duration, config_.schedule, &recording, &joints);
    detail::write_replay_files(
        out_dir, stem, name(), seed, e, [&](std::ostream& csv) { write_csv(recording, csv); },
        [&](std::ostream& svg) {
          std::ostringstream title;
          title << "cpg.biped14: F = " << e.fitness << " m in " << e.measures.at("time") << " s";
          write_gait_svg(recording, title.str(), svg);
        });
    write_joint_files(out_dir, stem, joints, config_.schedule);  // after write_replay_files made out_dir
    write_speed_files(out_dir, stem, joints, config_.schedule);
    return true;
  }

 private:
  // A horizontal force on the torso (N, world frame) from `time` to `until`.
  struct Push {
    double time;
    double until;
    std::array<double, 2> force;
  };

  // The schedule's push events and the random pushes of walk `walk` of trial `trial` (sorted
  // by time).
  std::vector<Push> pushes_of(const cpg::GaitSchedule& schedule, std::uint64_t seed, std::size_t walk, int trial,
                              double duration, const Vec3& fwd) const {
    std::vector<Push> pushes;
    auto add = [&](double time, double ahead, double left, double seconds) {
      // The start frame (forward, left) in the world's.
      pushes.push_back({time, time + seconds, {ahead * fwd[0] - left * fwd[1], ahead * fwd[1] + left * fwd[0]}});
    };
    for (const cpg::GaitEvent& e : schedule.events()) {
      if (e.kind == cpg::GaitEvent::Kind::kPush) add(e.time, e.value, e.lateral, e.seconds);
    }
    if (config_.random_pushes > 0) {
      const std::uint64_t base =
          config_.push_seed >= 0 ? detail::trial_seed(static_cast<std::uint64_t>(config_.push_seed), trial) : seed;
      algorithms::Rng rng(base ^ (0x5bd1e995ULL * (walk + 1)));
      const bool first_seconds = config_.support.kind != SupportKind::kNone &&
                                 config_.support.duration == SupportDuration::kFirstSeconds;
      const double start = (first_seconds ? config_.support.seconds : 0.0) + 1.0;
      for (int k = 0; k < config_.random_pushes; ++k) {
        const double time = rng.uniform(start, std::max(start, duration));
        const double angle = rng.uniform(0.0, 2.0 * std::numbers::pi);
        add(time, config_.push_force * std::cos(angle), config_.push_force * std::sin(angle), config_.push_seconds);
      }
    }
    std::stable_sort(pushes.begin(), pushes.end(), [](const Push& a, const Push& b) { return a.time < b.time; });
    return pushes;
  }

  algorithms::Evaluation run(const proto::Genome& genome, std::uint64_t seed, double duration,
                             const cpg::GaitSchedule& schedule, GaitRecording* recording,
                             JointTrace* joints = nullptr, std::size_t walk = 0, int trial = 0) const {
    const auto& values = detail::real_genes(genome, cpg::kPaper6Genes, name());
    std::vector<double> genes(values.begin(), values.end());
    const auto& lo = config_.lower;
    const auto& hi = config_.upper;
    for (std::size_t i = 0; i < genes.size(); ++i) {
      if (genes[i] < lo[i] || genes[i] > hi[i]) {
        throw InvalidInput("genome.real.values[" + std::to_string(i) + "]: outside its bounds (problem cpg.biped14)");
      }
    }
    // The networks the schedule moves through (a time-scale change or a switch adds one);
    // the integrator keeps its state across them (thesis §5.5.2).
    std::vector<std::unique_ptr<const cpg::Paper6Network>> networks;
    networks.push_back(std::make_unique<const cpg::Paper6Network>(genes, config_.feedback, kInitialTimeScale));
    const cpg::Paper6Network* net = networks.back().get();
    const auto& events = schedule.events();
    std::size_t next_event = 0;
    double time_scale = kInitialTimeScale;
    int network_index = 0;
    const WorldConfig world = biped14_world_config(config_.physics);
    const int cpg_substeps = std::max(1, static_cast<int>(std::lround(world.time_step / kCpgTimeStep)));
    // Paper VI (EvoDyn) has no noise: every individual runs under identical conditions, so
    // the task seed is used only for random initial CPG states (initial_state_noise > 0),
    // and dRand (QuickStep's constraint order) always starts the same.
    Biped14 robot(model_, world, config_.support, kSimulationSeed, config_.physics);
    for (const int dof : config_.locked) robot.set_locked(dof, true);
    cpg::Rk4Integrator rk4(net->network(), world.time_step / cpg_substeps);
    if (config_.initial_state_noise > 0.0) {
      // Thesis §5.5.2: the best walkers tested from random initial CPG states (evolution
      // starts them from fixed ones): every state variable moved by U(-noise, noise).
      algorithms::Rng rng(seed);
      std::vector<double> state = rk4.state();
      for (double& v : state) v += rng.uniform(-config_.initial_state_noise, config_.initial_state_noise);
      rk4.set_state(state);
    }
    const int pelvis = model_.find_link("pelvis");
    const int torso = model_.find_link("torso");
    const Vec3 p0 = robot.data().link_position(pelvis);
    const double x0 = p0[0], y0 = p0[1];
    // The pelvis's forward axis in its own frame, for the heading it ends on.
    const Vec3& fwd = model_.forward;
    const std::vector<Push> pushes = pushes_of(schedule, seed, walk, trial, duration, fwd);
    std::size_t next_push = 0;
    const Push* push = nullptr;  // the push under way (a later one replaces it)
    const dReal* r0 = robot.data().link_rotation(pelvis);
    Vec3 pelvis_forward{};
    for (int i = 0; i < 3; ++i) {
      pelvis_forward[static_cast<std::size_t>(i)] =
          r0[i] * fwd[0] + r0[4 + i] * fwd[1] + r0[8 + i] * fwd[2];
    }
    const auto steps = static_cast<long>(std::lround(duration / world.time_step));
    if (recording != nullptr) recording->reserve(static_cast<std::size_t>(steps), world.time_step, model_.num_joints());
    std::vector<double> external(2 * cpg::kPaper6Joints, 0.0);
    std::vector<double> targets(model_.num_dofs(), 0.0);
    algorithms::Evaluation e;
    e.measures["diverged"] = 0.0;
    e.measures["blown_up"] = 0.0;
    e.measures["fell"] = 0.0;
    // An evaluation cut short by divergence or a blow-up still reports these (as 0).
    e.measures["jitter"] = 0.0;
    e.measures["coast_travel"] = 0.0;
    e.measures["swings"] = 0.0;
    e.measures["swing_travel"] = 0.0;
    e.measures["heading"] = 0.0;
    e.measures["heading_mean_abs"] = 0.0;
    auto forward_of = [&](const Vec3& p) { return (p[0] - x0) * fwd[0] + (p[1] - y0) * fwd[1]; };
    const std::array<double, 2> foot_start = {robot.data().foot_position(Side::kLeft)[2],
                                              robot.data().foot_position(Side::kRight)[2]};
    Footsteps swings(config_.swing_time, config_.swing_height, foot_start);
    long steps_run = 0, steps_on_support = 0, steps_single = 0, steps_airborne = 0;
    double foot_lift = 0.0;
    JointJitter jitter_of_run(robot.data().joint_angle());
    CoastMeter coast(std::lround(kCoastWindow / world.time_step), kCoastJointMotion, robot.data().joint_angle(),
                     robot.data().feet_midpoint());
    // The pelvis yaws with every stride (hip3 locked, it spans the staggered feet), so the
    // heading is a running mean over about a second, of the unit vector of the pelvis's yaw.
    double heading_cos = 1.0, heading_sin = 0.0, heading_sum = 0.0;
    const double heading_weight = world.time_step / 1.0;
    auto fitness_now = [&](double& x, double& y) {
      const Vec3 p = robot.data().link_position(pelvis);
      const double dx = p[0] - x0, dy = p[1] - y0;
      x = dx * fwd[0] + dy * fwd[1];
      y = -dx * fwd[1] + dy * fwd[0];
      const double s = config_.step_fitness;
      // Ours (heading_penalty k): k times the mean |heading| over the run so far.
      const double turned = config_.heading_penalty > 0.0 && steps_run > 0
                                ? config_.heading_penalty * heading_sum / static_cast<double>(steps_run)
                                : 0.0;
      return (s > 0.0 ? (1.0 - s) * x + s * std::min(x, 0.5 * swings.swing_travel()) : x) - std::abs(y) - turned;
    };
    double x = 0.0, y = 0.0;
    // fall_lookback: F over the last lookback_steps + 1 steps (a ring), allocated here.
    const long lookback_steps = std::lround(config_.fall_lookback / world.time_step);
    std::vector<double> recent_f(static_cast<std::size_t>(lookback_steps + 1), 0.0);
    for (long t = 0; t < steps; ++t) {
      cpg::Paper6Sensors s;
      s.torso = robot.torso_angle();
      s.thigh = {robot.thigh_angle(Side::kLeft), robot.thigh_angle(Side::kRight)};
      s.shank = {robot.shank_angle(Side::kLeft), robot.shank_angle(Side::kRight)};
      s.hip3 = {robot.data().joint_angle()[static_cast<std::size_t>(hip3_[0])],
                -robot.data().joint_angle()[static_cast<std::size_t>(hip3_[1])]};
      s.contact = {robot.foot_contact(Side::kLeft), robot.foot_contact(Side::kRight)};
      // The step's start time from the step count (exact at the schedule's times, where the
      // accumulated world time may fall a rounding error short).
      const double now = static_cast<double>(t) * world.time_step;
      while (next_event < events.size() && events[next_event].time <= now) {
        const cpg::GaitEvent& event = events[next_event++];
        if (event.kind == cpg::GaitEvent::Kind::kTimeScale) {
          time_scale = event.value;
        } else if (event.kind == cpg::GaitEvent::Kind::kSwitch) {
          network_index = 1;
        } else {
          continue;
        }
        networks.push_back(std::make_unique<const cpg::Paper6Network>(
            network_index == 1 ? config_.switch_genes : genes, config_.feedback, time_scale));
        net = networks.back().get();
        rk4.set_network(net->network());
      }
      net->feedback(s, external.data());
      const double bias = schedule.bias(now);
      if (bias != 1.0) cpg::Paper6Network::add_bias_scale(bias, external.data());
      bool finite = true;
      for (int k = 0; k < cpg_substeps && finite; ++k) finite = rk4.step(external.data());
      if (!finite) {
        e.measures["diverged"] = 1.0;
        e.measures["time"] = robot.data().time();
        return e;  // fitness 0
      }
      for (int j = 0; j < cpg::kPaper6Joints; ++j) {
        const auto dof = static_cast<std::size_t>(dof_[static_cast<std::size_t>(j)]);
        const double psi = kJointDofs[j].mirror * config_.joint_gain[static_cast<std::size_t>(j)] *
                           cpg::Paper6Network::joint_output(rk4, j);
        targets[dof] = config_.torque_mode
                           ? config_.torque_gain * model_.dof_max_torque[dof] * psi
                           : config_.angle_gain * psi +
                                 kJointDofs[j].mirror * config_.joint_offset[static_cast<std::size_t>(j)];
      }
      if (config_.steer_gain != 0.0) {
        // Ours (steer_gain g): both hips' yaw set points (same axis, same sense) g times the
        // heading; with a foot on the floor that yaws the pelvis back by about as much.
        const double steer = config_.steer_gain * std::atan2(heading_sin, heading_cos);
        targets[static_cast<std::size_t>(hip3_[0])] += steer;
        targets[static_cast<std::size_t>(hip3_[1])] += steer;
      }
      if (config_.torque_mode) {
        robot.set_torques(targets);
      } else {
        robot.set_targets(targets);
      }
      while (next_push < pushes.size() && pushes[next_push].time <= now) push = &pushes[next_push++];
      if (push != nullptr && now < push->until - 1e-9) {
        robot.push(torso, {push->force[0] * world.time_step, push->force[1] * world.time_step, 0.0});
      }
      if (robot.step() != StepStatus::kOk) {
        e.measures["blown_up"] = 1.0;
        e.measures["time"] = robot.data().time();
        return e;  // fitness 0
      }
      ++steps_run;
      if (robot.support_touching()) ++steps_on_support;
      const int feet_down = (robot.foot_contact(Side::kLeft) ? 1 : 0) + (robot.foot_contact(Side::kRight) ? 1 : 0);
      if (feet_down == 1) ++steps_single;
      if (feet_down == 0) ++steps_airborne;
      foot_lift = std::max({foot_lift, robot.data().foot_position(Side::kLeft)[2] - foot_start[0],
                            robot.data().foot_position(Side::kRight)[2] - foot_start[1]});
      jitter_of_run.update(robot.data().joint_angle());
      coast.update(robot.data().joint_angle(), robot.data().feet_midpoint());
      const double yaw = heading_change(robot.data().body(pelvis), pelvis_forward);
      heading_cos += heading_weight * (std::cos(yaw) - heading_cos);
      heading_sin += heading_weight * (std::sin(yaw) - heading_sin);
      heading_sum += std::abs(std::atan2(heading_sin, heading_cos));
      for (const Side side : {Side::kLeft, Side::kRight}) {
        const Vec3& foot = robot.data().foot_position(side);
        swings.update(side, robot.foot_contact(side), forward_of(foot), foot[2], robot.data().time());
      }
      const double f = fitness_now(x, y);
      recent_f[static_cast<std::size_t>(steps_run % (lookback_steps + 1))] = f;
      if (recording != nullptr) recording->add(model_, robot.data(), f);
      if (joints != nullptr) {
        const auto& a = robot.data().joint_angle();
        const double knee = a[static_cast<std::size_t>(dof_[cpg::kLeftKnee])];
        const double rate = joints->knee.empty() ? 0.0 : (knee - joints->knee.back()) / world.time_step;
        joints->time.push_back(robot.data().time());
        joints->hip.push_back(a[static_cast<std::size_t>(dof_[cpg::kLeftHip1])]);
        joints->knee.push_back(knee);
        joints->knee_rate.push_back(rate);
        joints->ankle.push_back(a[static_cast<std::size_t>(dof_[cpg::kLeftAnkle])]);
        joints->bias.push_back(bias);
        joints->forward.push_back(x);
        joints->time_scale.push_back(time_scale);
        joints->network.push_back(network_index);
        joints->left_contact.push_back(s.contact[0] ? 1 : 0);
        joints->right_contact.push_back(s.contact[1] ? 1 : 0);
        joints->hip_target.push_back(targets[static_cast<std::size_t>(dof_[cpg::kLeftHip1])]);
        joints->knee_target.push_back(targets[static_cast<std::size_t>(dof_[cpg::kLeftKnee])]);
      }
      if (robot.hip_on_ground()) {
        e.measures["fell"] = 1.0;
        break;
      }
    }
    e.fitness = fitness_now(x, y);
    const double time = robot.data().time();
    // Ours (fall_lookback): a run that falls keeps the F it had fall_lookback s before the
    // fall (0 if it fell sooner), so the dive of the fall itself earns nothing.
    if (lookback_steps > 0 && e.measures["fell"] == 1.0) {
      e.fitness = steps_run > lookback_steps
                      ? recent_f[static_cast<std::size_t>((steps_run - lookback_steps) % (lookback_steps + 1))]
                      : 0.0;
    }
    // Ours (fall_scaling): a run that ends in a fall keeps only the share of F of the time it
    // lasted, so a lunge that falls at 2 s of 40 earns a twentieth of its distance.
    if (config_.fall_scaling && e.measures["fell"] == 1.0 && e.fitness > 0.0) e.fitness *= time / duration;
    const double jitter = jitter_of_run.mean();
    // Ours (jitter_scale j0): F times j0 / (j0 + jitter), so a gait that vibrates (rides the
    // solver's noise or a stick-slip cycle) keeps little of its distance.
    if (config_.jitter_scale > 0.0 && e.fitness > 0.0) e.fitness *= config_.jitter_scale / (config_.jitter_scale + jitter);
    const double on_support = steps_run > 0 ? static_cast<double>(steps_on_support) / static_cast<double>(steps_run) : 0.0;
    if (config_.support_penalty && e.fitness > 0.0) e.fitness *= 1.0 - on_support;
    // What kind of gait: a shuffle keeps both feet down and lifts them a centimetre or two.
    const double run_steps = std::max<double>(1.0, static_cast<double>(steps_run));
    const double single_support = static_cast<double>(steps_single) / run_steps;
    // Ours (single_support_target sigma): a hop on both feet keeps single_support / sigma of F.
    if (config_.single_support_target > 0.0 && e.fitness > 0.0) {
      e.fitness *= std::min(1.0, single_support / config_.single_support_target);
    }
    // Ours (alive_bonus b): b times the share of the run the robot stayed up, added last, so a
    // population that cannot yet step first learns to stand (Paper III's stages).
    const double alive_share = e.measures["fell"] == 1.0 ? time / duration : 1.0;
    e.fitness += config_.alive_bonus * alive_share;
    e.measures["on_support"] = on_support;
    e.measures["single_support"] = single_support;
    e.measures["airborne"] = static_cast<double>(steps_airborne) / run_steps;
    e.measures["foot_lift"] = foot_lift;
    e.measures["jitter"] = jitter;
    e.measures["coast_travel"] = coast.travel();
    e.measures["swings"] = swings.steps();
    e.measures["swing_travel"] = swings.swing_travel();
    e.measures["heading"] = std::atan2(heading_sin, heading_cos);
    e.measures["heading_mean_abs"] = steps_run > 0 ? heading_sum / static_cast<double>(steps_run) : 0.0;
    e.measures["time"] = time;
    e.measures["distance"] = x;
    e.measures["deviation"] = y;
    e.measures["speed"] = time > 0 ? x / time : 0.0;
    e.measures["support_dropped_at"] = robot.support_dropped_at();
    return e;
  }

  // Radians the body's forward axis (local_forward in its frame) has turned about the vertical
  // from the model's forward direction, in (-pi, pi]; positive to the left.
  double heading_change(dBodyID body, const Vec3& local_forward) const {
    const dReal* r = dBodyGetRotation(body);
    const auto& f = local_forward;
    const double wx = r[0] * f[0] + r[1] * f[1] + r[2] * f[2];
    const double wy = r[4] * f[0] + r[5] * f[1] + r[6] * f[2];
    const Vec3& fwd = model_.forward;
    return std::atan2(fwd[0] * wy - fwd[1] * wx, fwd[0] * wx + fwd[1] * wy);
  }

  // <stem>_joints.csv (left hip1, knee and ankle angles, knee rate, bias scale over time)
  // and <stem>_joints.svg: the angles against time and the left knee's phase portrait
  // θ̇ against θ (thesis Figures 4.4, 5.7, 5.8).
  // Vertical dashed lines with labels at the schedule's events, for a plot of t in [0, t_end]
  // drawn at x = 10 + 580 t / t_end between heights top and bottom.
  static void mark_events(std::ostream& svg, const cpg::GaitSchedule& schedule, double t_end, double top,
                          double bottom) {
    for (const cpg::GaitEvent& e : schedule.events()) {
      if (e.time > t_end) continue;
      const double x = 10 + 580 * e.time / t_end;
      svg << "<line x1=\"" << x << "\" y1=\"" << top << "\" x2=\"" << x << "\" y2=\"" << bottom
          << "\" stroke=\"orange\" stroke-dasharray=\"4,3\"/>\n"
          << "<text x=\"" << x + 2 << "\" y=\"" << top + 10 << "\" font-size=\"10\" fill=\"darkorange\">"
          << cpg::GaitSchedule::label(e) << "</text>\n";
    }
  }

  // <stem>_speed.csv (t, forward distance, speed over the last second, bias scale, time
  // scale, network) and <stem>_speed.svg: the speed against time with the schedule marked.
  static void write_speed_files(const std::filesystem::path& dir, const std::string& stem, const JointTrace& j,
                                const cpg::GaitSchedule& schedule) {
    const std::size_t n = j.time.size();
    std::vector<double> speed(n);
    for (std::size_t i = 0; i < n; ++i) speed[i] = trailing_speed(j, i);
    {
      const auto path = dir / (stem + "_speed.csv");
      std::ofstream csv(path);
      if (!csv) throw std::runtime_error("cannot write " + path.string());
      csv << "t,x,speed,bias_scale,time_scale,network\n";
      for (std::size_t i = 0; i < n; ++i) {
        csv << j.time[i] << ',' << j.forward[i] << ',' << speed[i] << ',' << j.bias[i] << ',' << j.time_scale[i]
            << ',' << j.network[i] << '\n';
      }
    }
    const auto path = dir / (stem + "_speed.svg");
    std::ofstream svg(path);
    if (!svg) throw std::runtime_error("cannot write " + path.string());
    double top = 0.5;
    for (const double v : speed) top = std::max(top, v);
    svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"600\" height=\"320\">\n"
        << "<text x=\"10\" y=\"14\" font-size=\"12\">forward speed over the last second (blue, 0 to "
        << top << " m/s) and bias scale (grey, 0 to 2) vs t (0 to " << (n ? j.time.back() : 0.0)
        << " s); schedule events (orange)</text>\n"
        << "<line x1=\"10\" y1=\"300\" x2=\"590\" y2=\"300\" stroke=\"black\" stroke-width=\"0.5\"/>\n";
    if (n >= 2) {
      const double t_end = j.time.back();
      mark_events(svg, schedule, t_end, 20, 300);
      auto series = [&](const std::vector<double>& v, const char* colour, double lo, double hi) {
        svg << "<polyline fill=\"none\" stroke=\"" << colour << "\" stroke-width=\"0.8\" points=\"";
        const std::size_t stride = std::max<std::size_t>(1, n / 1500);
        for (std::size_t i = 0; i < n; i += stride) {
          svg << 10 + 580 * j.time[i] / t_end << ',' << 300 - 270 * (std::clamp(v[i], lo, hi) - lo) / (hi - lo) << ' ';
        }
        svg << "\"/>\n";
      };
      series(speed, "blue", 0.0, top);
      series(j.bias, "grey", 0.0, 2.0);
    }
    svg << "</svg>\n";
  }

  static void write_joint_files(const std::filesystem::path& dir, const std::string& stem, const JointTrace& j,
                                const cpg::GaitSchedule& schedule) {
    {
      const auto path = dir / (stem + "_joints.csv");
      std::ofstream csv(path);
      if (!csv) throw std::runtime_error("cannot write " + path.string());
      csv << "t,left_hip1,left_knee,left_knee_rate,left_ankle,bias_scale,left_contact,right_contact,"
             "left_hip1_command,left_knee_command\n";
      for (std::size_t i = 0; i < j.time.size(); ++i) {
        csv << j.time[i] << ',' << j.hip[i] << ',' << j.knee[i] << ',' << j.knee_rate[i] << ',' << j.ankle[i] << ','
            << j.bias[i] << ',' << j.left_contact[i] << ',' << j.right_contact[i] << ',' << j.hip_target[i] << ','
            << j.knee_target[i] << '\n';
      }
    }
    const auto path = dir / (stem + "_joints.svg");
    std::ofstream svg(path);
    if (!svg) throw std::runtime_error("cannot write " + path.string());
    const double w = 900, h = 320;
    svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << w << "\" height=\"" << h << "\">\n"
        << "<text x=\"10\" y=\"14\" font-size=\"12\">left hip1 (blue), knee (red), ankle (green) [rad] vs t;"
        << " bias scale (grey)</text>\n"
        << "<text x=\"610\" y=\"14\" font-size=\"12\">left knee phase portrait: rate vs angle</text>\n";
    const std::size_t n = j.time.size();
    if (n >= 2) {
      const double t_end = j.time.back();
      auto series = [&](const std::vector<double>& v, const char* colour, double lo, double hi) {
        svg << "<polyline fill=\"none\" stroke=\"" << colour << "\" stroke-width=\"0.7\" points=\"";
        const std::size_t stride = std::max<std::size_t>(2, n / 4000);
        for (std::size_t i = 0; i < n; i += stride) {
          svg << 10 + 580 * j.time[i] / t_end << ',' << 300 - 270 * (v[i] - lo) / (hi - lo) << ' ';
        }
        svg << "\"/>\n";
      };
      series(j.hip, "blue", -1.5, 1.5);
      series(j.knee, "red", -1.5, 1.5);
      series(j.ankle, "green", -1.5, 1.5);
      series(j.bias, "grey", -1.5, 1.5);
      mark_events(svg, schedule, t_end, 20, 300);
      double lo = 0, hi = 0, rlo = 0, rhi = 0;
      for (std::size_t i = 0; i < n; ++i) {
        lo = std::min(lo, j.knee[i]);
        hi = std::max(hi, j.knee[i]);
        rlo = std::min(rlo, j.knee_rate[i]);
        rhi = std::max(rhi, j.knee_rate[i]);
      }
      if (hi > lo && rhi > rlo) {
        svg << "<polyline fill=\"none\" stroke=\"black\" stroke-width=\"0.5\" points=\"";
        for (std::size_t i = 1; i < n; ++i) {
          svg << 610 + 280 * (j.knee[i] - lo) / (hi - lo) << ',' << 300 - 270 * (j.knee_rate[i] - rlo) / (rhi - rlo) << ' ';
        }
        svg << "\"/>\n";
      }
    }
    svg << "</svg>\n";
  }

  ArticulatedModel model_;
  Config config_;
  std::array<int, cpg::kPaper6Joints> dof_{};
  std::array<int, 2> hip3_{};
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
        Biped14Physics& ph = c.physics;
        ph.time_step = physics.time_step();
        if (ph.time_step < 0.001 || ph.time_step > 0.02) {
          throw InvalidInput(path + ".physics.time_step: biped14 takes steps of 0.001 to 0.02 s");
        }
        ph.iterations = physics.iterations();
        ph.exact = physics.stepper() == proto::Physics::EXACT;
        ph.sor_w = physics.sor_w();
        ph.max_contacts = physics.contacts();
        ph.world_cfm = physics.joint_cfm();
        ph.self_collision = physics.self_collision();
        if (physics.lazy_motor_bounds()) {
          throw InvalidInput(path + ".physics.lazy_motor_bounds: not for cpg.biped14");
        }
        if (physics.friction() != 1.0) {
          throw InvalidInput(path + ".physics.friction: cpg.biped14's floor has friction 1");
        }
        const proto::Servos& servos = params.servos();
        ph.stop_margin = servos.stop_margin();
        if (servos.gain() != 60.0 || servos.speed_scale() != 1.0) {
          throw InvalidInput(path + ".servos: cpg.biped14 takes stop_margin only (its servo gain is "
                             "60 /s, its speeds the model's)");
        }
        c.duration = params.max_time();
        c.feedback = params.feedback();
        const proto::CpgBiped14Fitness& fitness = params.fitness();
        c.fall_scaling = fitness.fall_scaling();
        c.fall_lookback = fitness.fall_lookback();
        c.support_penalty = fitness.support_penalty();
        c.step_fitness = fitness.step_fitness();
        c.jitter_scale = fitness.jitter_scale();
        c.alive_bonus = fitness.alive_bonus();
        c.single_support_target = fitness.single_support_target();
        c.heading_penalty = fitness.heading_penalty();
        c.swing_time = fitness.swing_time();
        c.swing_height = fitness.swing_height();
        c.steer_gain = params.steer_gain();
        c.angle_gain = params.angle_gain();
        c.initial_state_noise = params.initial_state_noise();
        c.random_pushes = params.random_pushes().count();
        c.push_seed = params.random_pushes().has_seed() ? params.random_pushes().seed() : -1;
        c.push_force = params.random_pushes().force();
        c.push_seconds = params.random_pushes().seconds();
        c.trials = params.trials();
        c.torque_gain = params.torque_gain();
        c.torque_mode = params.mode() == proto::CpgBiped14Params::TORQUE;
        // Thesis §5.5.1: "the appropriate motor torques were generated via a set of standard PD
        // regulators"; our velocity servo is the default the earlier runs used.
        if (params.servo() == proto::CpgBiped14Params::PD) {
          if (c.torque_mode) {
            throw InvalidInput(path + ".servo: PD servos follow target angles; they need mode ANGLE, not TORQUE");
          }
          ph.pd_stiffness = params.pd().stiffness();
          ph.pd_damping = params.pd().damping();
          // The spring is explicit: over one step it moves a joint by time_step k_p / k_d of its
          // error (the damping limits the speed to the spring's torque over it), so at 2 it
          // overshoots as far as it started; biped14 standing still topples from 1.3 (measured).
          ph.pd_implicit_spring = params.pd().implicit();
          const double ratio = ph.pd_stiffness * ph.time_step / ph.pd_damping;
          if (!ph.pd_implicit_spring && ratio > kMaxPdStepRatio) {
            std::ostringstream why;
            why << path << ".pd.stiffness: " << ph.pd_stiffness << " x time_step " << ph.time_step
                << " / damping " << ph.pd_damping << " = " << ratio << " exceeds " << kMaxPdStepRatio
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
          c.switch_genes = read_switch_genes(m.switch_genome(), path + ".modulation.switch_genome", c.lower, c.upper);
        }
        const bool any_switch = c.schedule.has_switch() ||
                                std::any_of(c.scenarios.begin(), c.scenarios.end(),
                                            [](const cpg::GaitSchedule& g) { return g.has_switch(); });
        if (any_switch && c.switch_genes.empty()) {
          throw InvalidInput(field + ": 'switch' needs modulation.switch_genome (the genome file of the "
                             "network to switch to)");
        }
        c.joint_gain = joint_values(params.joint_gains(), path + ".joint_gains", 1.0, 0.0, 10.0);
        c.joint_offset = joint_values(params.joint_offsets(), path + ".joint_offsets", 0.0, -1.5, 1.5);
        if (c.torque_mode && std::any_of(c.joint_offset.begin(), c.joint_offset.end(),
                                         [](double v) { return v != 0.0; })) {
          throw InvalidInput(path + ".joint_offsets: target-angle offsets need mode ANGLE, not TORQUE");
        }
        c.locked = detail::held_dofs(model, params.joints(), path, params.model());
        ph.welded_dofs = detail::welded_dofs(model, params.joints(), c.locked, path, params.model());
        if (c.steer_gain != 0.0) {
          if (c.torque_mode) {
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
