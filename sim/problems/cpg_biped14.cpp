// cpg.biped14: Paper VI (SPEC §8): the 14-DOF biped (examples/models/biped14.model) driven by
// Paper VI's CPG network (algorithms/cpg/paper6_network.hpp). Option mode: "angle" (default;
// thesis §5.5.1: each joint's CPG output ψ, times angle_gain, is the joint's target angle,
// which its servo follows) or "torque" (Paper VI: ψ times torque_gain times the DOF's max
// torque is the joint torque, clamped to the max; locked joints are servoed to 0). Fitness F = x − |y|: the pelvis' forward distance minus its sideways
// deviation (Paper VI §III-C). A hip-ground contact (a link other than the feet on the
// ground, or the upper body down) ends the evaluation with the F reached so far (Paper VI:
// "prevents crawling"). A diverging CPG network or a physics blow-up ends it with fitness 0
// and measure diverged / blown_up 1.
//
// Options: model; mode = angle | torque; support = none | four | two; support_duration = whole | first | until_hip;
// locked = comma-separated DOF names held at 0 (e.g. Method 2 phase 1:
// left_hip.2,right_hip.2,left_hip3,right_hip3,left_ankle.1,left_ankle.2,right_ankle.1,right_ankle.2).
// Params: duration (s), feedback (0/1), support_height, support_distance, support_seconds,
// hip_threshold, angle_gain, torque_gain, initial_state_noise (random initial CPG states
// drawn from the task seed, thesis §5.5.2's robustness test), random_pushes n, push_force (N,
// 10), push_seconds (0.1) (ours: n pushes on the torso per walk at random times from a second
// after the support's first seconds, in random horizontal directions, from the task seed or,
// push_seed >= 0, from that seed for every genome alike),
// trials k (ours: every schedule walked k times with fresh draws, F the mean, measure walks),
// fall_scaling (0/1, ours: a run
// that ends in a fall keeps F times the share of the duration it lasted), fall_lookback (s, ours:
// a run that falls keeps the F it had this long before the fall, 0 if it fell sooner; applied
// before fall_scaling), support_penalty (0/1,
// Paper VI Method 1's second strategy, "punished for using" the support: F times the share of
// the steps on which no support end touched the ground; measure on_support is that share's
// complement, reported always); measures single_support and airborne (the shares of steps
// with one foot and with no foot on the ground) and foot_lift (m, the highest either foot's
// centre of mass rose above its start); gait modulation (thesis §5.5.2, algorithms/cpg/gait_schedule.hpp):
// bias_scale and time_scale (initial levels), option schedule ("T bias=S; T time=S; T stop;
// T go; T switch; T push=FX,FY[,S]") or schedules ("S1 | S2 | ...", ours: every evaluation runs each schedule
// and keeps the mean F, measures schedule_falls and schedule_worst; replays run S1), option
// switch_genome (the genome file of the network `switch` changes to), ramp, switch_bias, switch_ramp; stop_at / go_at add stop and go events. max_time (the
// replay's --duration) overrides duration. write_replay adds <stem>_joints.csv/.svg (joint
// angles and the left knee's phase portrait) and <stem>_speed.csv/.svg (forward speed over
// the last second against time, the schedule's events marked).
// Param step_fitness s (ours, 0 to 1, default 0): F = (1 - s) x + s min(x, half the forward
// travel of the feet in their swings) - |y|, so at 1 only distance made in steps counts; a
// swing is a foot at least swing_time s (0.1) off the floor that rose swing_height m (0.01)
// above its start. Measures swings and swing_travel are always reported.
// Measure jitter: the mean |second difference| of the joint angles over the steps (rad per
// step, every DOF): the solver noise and vibration a gait rides on (docs/papers/cpg.md); param
// jitter_scale j0 (ours, 0 = off) keeps F times j0 / (j0 + jitter). Measure coast_travel (as
// on the LGP bipeds, CoastMeter): the feet's path over 0.5 s windows in which the joints turned
// under 1 mrad in all, a rigid robot carried by the solver (0 for a walk). Param alive_bonus b (ours,
// default 0): F + b times the share of the run the robot stayed up (1 without a fall).
// Measure heading: the direction the pelvis faces at the end (rad about the vertical from the
// start, positive to the left), a running mean over about a second. Param heading_penalty k
// (ours, 0 = off): F - k times the mean |heading| over the run (measure heading_mean_abs): a
// walk that turns ends up walking back in a long replay. Param steer_gain g (ours, 0 = off; angle mode, both
// hip3 joints unlocked): a steering reflex, both hips' yaw set points moved by g times the
// heading (g > 0 turns the robot back: tested; joint_gains hip3=0 leaves the hips' yaw to it).
// Param single_support_target sigma (ours, 0 = off): F times min(1, single_support / sigma), so a
// gait that hops on both feet (one foot down 3 % of the time) keeps little of its distance while a
// walk (one foot down 40-80 %) keeps all of it.
// Params weight_bound and feedback_bound (ours; default 2 and 2, Paper VI gives none): the
// genes' ranges, |connection weight| <= weight_bound, |feedback weight or constant| <=
// feedback_bound (genomes outside them are invalid input).
// Option servo = velocity (default: BipedData's proportional velocity servo) | pd (thesis
// §5.5.1's PD regulators: tau = T (pd_stiffness (target - angle) - pd_damping rate), T the
// DOF's max torque; params pd_stiffness 1/rad, default 5, and pd_damping s/rad, default 0.1).
// Physics (sim/robots/biped14.hpp Biped14Physics; docs/benchmarks.md): option physics = fast
// (default) | reference (the world of the earlier sessions' walkers), and params over it:
// time_step, iterations, exact (0/1: dWorldStep's exact LCP instead of QuickStep), sor_w,
// contacts, soft_erp, soft_cfm, world_cfm, world_erp, hash_min_level, hash_max_level,
// self_collision (0/1), stop_margin (rad: servo set points kept this far inside the stops; fast
// 0.035, reference 0, where knees chatter on their stops); pd_implicit (0/1, servo pd: the PD's
// spring solved implicitly too, BipedOptions::pd_implicit_spring, and then any gain is
// accepted). Option welded (ours): DOFs of `locked`, comma-separated, or "locked" for all,
// welded rigidly instead of servoed to 0 (Biped14Physics::welded_dofs: no ODE joint axes,
// fewer bodies and solver rows, so less CPU). The CPG network is integrated in 5 ms RK4 steps
// whatever the world's step.
// Option joint_gains ("hip2=0.3,ankle=0.5,foot=0.3", ours): factors on a joint CPG's output
// (both sides), e.g. for the joints a phase 2 unlocks. Option joint_offsets ("knee=0.3", ours,
// angle mode): radians added to a joint's target angle (the left side's sense, mirrored on the
// right), e.g. a knee bent at rest so that its CPG's swing is flexion, not the -5 degree stop.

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
#include "sim/robots/biped14.hpp"
#include "sim/robots/gait_measures.hpp"
#include "sim/text_tokens.hpp"

namespace evo::sim {
namespace {

namespace cpg = algorithms::cpg;

// Paper VI Table I: 7 s in phase 1 of Methods 1 and 2, 20 or 40 s later; 40 s for the
// reported walkers (35.56 m torque mode, 52.46 m angle mode in the thesis).
constexpr double kPaper6Seconds = 40.0;
constexpr std::uint64_t kSimulationSeed = 0;
// Ours: one radian of target angle per unit of ψ (a half-centre's ψ spans about ±0.56).
constexpr double kDefaultAngleGain = 1.0;
// Ours (Paper VI gives no scale): ψ = ±1 is the DOF's max torque (the half-centre's ψ peaks
// near ±0.56, about half the max torque).
constexpr double kDefaultTorqueGain = 1.0;
// Ours (the thesis gives no gains): servo pd's regulator, per unit of the DOF's max torque:
// 5 per rad (a hip's 30 N m over 0.2 rad of error) and 0.1 s/rad of damping.
constexpr double kDefaultPdStiffness = 5.0;
constexpr double kDefaultPdDamping = 0.1;
// The largest time_step x pd_stiffness / pd_damping accepted (biped14 standing with its
// CPG outputs at 0 stays up at 1.2 and topples at 1.3).
constexpr double kMaxPdStepRatio = 1.0;
// Ours: the CPG network is integrated with 5 ms RK4 steps whatever the physics step (a
// 10 ms world step takes two of them, with the sensors of the step's start).
constexpr double kCpgTimeStep = 0.005;
// Ours (step_fitness): a swing is a foot 0.1 s off the floor that rose 1 cm (a fifth of a
// human step's time, the shuffles' feet rise 1-3 cm while sliding and touch down within 50 ms).
constexpr double kDefaultSwingTime = 0.1;
constexpr double kDefaultSwingHeight = 0.01;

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
  double duration{kPaper6Seconds};
  bool feedback{true};
  double angle_gain{kDefaultAngleGain};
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
  double swing_time{kDefaultSwingTime};
  double swing_height{kDefaultSwingHeight};
  bool torque_mode{false};
  double torque_gain{kDefaultTorqueGain};
  std::vector<int> locked;  // DOF indices
  // Gait modulation (thesis §5.5.2): the initial time-constant scale and the schedule of
  // bias, time-scale, stop, go and switch events (the initial bias level is in it).
  double time_scale{1.0};
  cpg::GaitSchedule schedule;
  // Ours (option schedules "S1 | S2 | ..."): schedule is S1 and these the rest; an evaluation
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

std::string option_or(const proto::ProblemSpec& spec, const std::string& key, const std::string& fallback) {
  const auto it = spec.options().find(key);
  return it == spec.options().end() ? fallback : it->second;
}

// Options locked and welded: comma-separated DOF names of `model`. @throws InvalidInput naming
// the option and an unknown DOF.
std::vector<int> parse_dofs(const std::string& text, const std::string& field, const ArticulatedModel& model) {
  std::vector<int> dofs;
  std::stringstream list(text);
  for (std::string name; std::getline(list, name, ',');) {
    if (name.empty()) continue;
    const int dof = model.find_dof(name);
    if (dof < 0) throw InvalidInput("problem.options." + field + ": no DOF '" + name + "' in " + model.source);
    dofs.push_back(dof);
  }
  return dofs;
}

// Options joint_gains and joint_offsets: "NAME=VALUE,..." with NAME a joint CPG of both sides
// (hip1, hip2, hip3, knee, ankle, foot) or waist1, waist2, and VALUE in [lo, hi]; joints not
// named get `fallback`.
std::array<double, cpg::kPaper6Joints> parse_joint_values(const std::string& text, const std::string& field,
                                                          double fallback, double lo, double hi) {
  std::array<double, cpg::kPaper6Joints> values;
  values.fill(fallback);
  const std::map<std::string, std::vector<int>> names = {
      {"hip1", {cpg::kLeftHip1, cpg::kLeftHip1 + 6}}, {"hip2", {cpg::kLeftHip2, cpg::kLeftHip2 + 6}},
      {"hip3", {cpg::kLeftHip3, cpg::kLeftHip3 + 6}}, {"knee", {cpg::kLeftKnee, cpg::kLeftKnee + 6}},
      {"ankle", {cpg::kLeftAnkle, cpg::kLeftAnkle + 6}}, {"foot", {cpg::kLeftFoot, cpg::kLeftFoot + 6}},
      {"waist1", {12}}, {"waist2", {13}}};
  std::stringstream list(text);
  for (std::string item; std::getline(list, item, ',');) {
    if (item.empty()) continue;
    const auto eq = item.find('=');
    const auto it = names.find(item.substr(0, eq));
    const double value =
        eq == std::string::npos ? std::nan("") : sim::parse_number(item.substr(eq + 1)).value_or(std::nan(""));
    if (it == names.end() || !(value >= lo && value <= hi)) {
      std::ostringstream why;
      why << "problem.options." << field << ": '" << item
          << "' is not JOINT=VALUE (hip1, hip2, hip3, knee, ankle, foot, waist1, waist2; " << lo << " to "
          << hi << ")";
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
    networks.push_back(std::make_unique<const cpg::Paper6Network>(genes, config_.feedback, config_.time_scale));
    const cpg::Paper6Network* net = networks.back().get();
    const auto& events = schedule.events();
    std::size_t next_event = 0;
    double time_scale = config_.time_scale;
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
  registry.add(
      "cpg.biped14", "Paper VI: a CPG network walks the 14-DOF biped (angle or torque mode), F = x - |y|",
      [](const proto::ProblemSpec& spec) -> std::unique_ptr<const algorithms::Problem> {
        algorithms::reject_unknown_params(
            spec, {"model", "support", "support_duration", "locked", "duration", "feedback", "support_height",
                   "support_distance", "support_seconds", "hip_threshold", "angle_gain", "bias_scale",
                   "time_scale", "stop_at", "go_at", "ramp", "schedule", "switch_genome", "switch_bias",
                   "switch_ramp", "max_time", "mode", "torque_gain", "initial_state_noise", "physics",
                   "time_step", "iterations", "sor_w", "contacts", "soft_erp", "soft_cfm", "self_collision",
                   "world_cfm", "world_erp", "hash_min_level", "hash_max_level", "stop_margin", "fall_scaling",
                   "joint_gains", "joint_offsets", "servo", "pd_stiffness", "pd_damping",
                   "support_penalty", "weight_bound", "feedback_bound", "fall_lookback", "step_fitness",
                   "swing_time", "swing_height", "jitter_scale", "alive_bonus", "pd_implicit", "exact",
                   "single_support_target", "schedules", "heading_penalty", "steer_gain", "random_pushes",
                   "push_force", "push_seconds", "push_seed", "trials", "welded"});
        ArticulatedModel model = load_articulated_model(option_or(spec, "model", "models/biped14.model"));
        Config c;
        const std::string support = option_or(spec, "support", "none");
        if (support == "none") {
          c.support.kind = SupportKind::kNone;
        } else if (support == "four") {
          c.support.kind = SupportKind::kFourPoint;
        } else if (support == "two") {
          c.support.kind = SupportKind::kTwoPoint;
        } else {
          throw InvalidInput("problem.options.support: '" + support + "' is not none, four or two");
        }
        const std::string duration = option_or(spec, "support_duration", "whole");
        if (duration == "whole") {
          c.support.duration = SupportDuration::kWholeRun;
        } else if (duration == "first") {
          c.support.duration = SupportDuration::kFirstSeconds;
        } else if (duration == "until_hip") {
          c.support.duration = SupportDuration::kUntilHipBelow;
        } else {
          throw InvalidInput("problem.options.support_duration: '" + duration + "' is not whole, first or until_hip");
        }
        c.support.height = algorithms::param_or(spec, "support_height", kPaper6TwoPointHeight, 0.0, 1.0);
        c.support.distance = algorithms::param_or(spec, "support_distance", kPaper6TwoPointDistance, 0.05, 10.0);
        c.support.seconds = algorithms::param_or(spec, "support_seconds", kPaper6Method3SupportSeconds, 0.0, 1000.0);
        c.support.hip_threshold = algorithms::param_or(spec, "hip_threshold", c.support.hip_threshold, 0.0, 1.0);
        const std::string physics = option_or(spec, "physics", "fast");
        if (physics == "reference") {
          c.physics = Biped14Physics::reference();
        } else if (physics == "fast") {
          c.physics = Biped14Physics{};
        } else {
          throw InvalidInput("problem.options.physics: '" + physics + "' is not fast or reference");
        }
        Biped14Physics& ph = c.physics;
        ph.time_step = algorithms::param_or(spec, "time_step", ph.time_step, 0.001, 0.02);
        ph.iterations = static_cast<int>(algorithms::param_or(spec, "iterations", ph.iterations, 1, 200));
        ph.exact = algorithms::param_or(spec, "exact", ph.exact ? 1.0 : 0.0, 0.0, 1.0) >= 0.5;
        ph.sor_w = algorithms::param_or(spec, "sor_w", ph.sor_w, 0.1, 1.9);
        ph.max_contacts = static_cast<int>(algorithms::param_or(spec, "contacts", ph.max_contacts, 1, 8));
        ph.soft_erp = algorithms::param_or(spec, "soft_erp", ph.soft_erp, 0.01, 1.0);
        ph.soft_cfm = algorithms::param_or(spec, "soft_cfm", ph.soft_cfm, 0.0, 0.1);
        ph.world_cfm = algorithms::param_or(spec, "world_cfm", ph.world_cfm, 0.0, 0.1);
        ph.world_erp = algorithms::param_or(spec, "world_erp", ph.world_erp, 0.01, 1.0);
        ph.hash_min_level = static_cast<int>(algorithms::param_or(spec, "hash_min_level", ph.hash_min_level, -10, 10));
        ph.hash_max_level = static_cast<int>(algorithms::param_or(spec, "hash_max_level", ph.hash_max_level, ph.hash_min_level, 20));
        ph.self_collision = algorithms::param_or(spec, "self_collision", ph.self_collision ? 1.0 : 0.0, 0.0, 1.0) >= 0.5;
        ph.stop_margin = algorithms::param_or(spec, "stop_margin", ph.stop_margin, 0.0, 0.5);
        c.duration = algorithms::param_or(spec, "duration", kPaper6Seconds, 0.01, 3600.0);
        c.feedback = algorithms::param_or(spec, "feedback", 1.0, 0.0, 1.0) >= 0.5;
        c.fall_scaling = algorithms::param_or(spec, "fall_scaling", 0.0, 0.0, 1.0) >= 0.5;
        c.fall_lookback = algorithms::param_or(spec, "fall_lookback", 0.0, 0.0, 60.0);
        c.support_penalty = algorithms::param_or(spec, "support_penalty", 0.0, 0.0, 1.0) >= 0.5;
        c.step_fitness = algorithms::param_or(spec, "step_fitness", 0.0, 0.0, 1.0);
        c.jitter_scale = algorithms::param_or(spec, "jitter_scale", 0.0, 0.0, 1.0);
        c.alive_bonus = algorithms::param_or(spec, "alive_bonus", 0.0, 0.0, 100.0);
        c.single_support_target = algorithms::param_or(spec, "single_support_target", 0.0, 0.0, 1.0);
        c.heading_penalty = algorithms::param_or(spec, "heading_penalty", 0.0, 0.0, 100.0);
        c.steer_gain = algorithms::param_or(spec, "steer_gain", 0.0, -10.0, 10.0);
        c.swing_time = algorithms::param_or(spec, "swing_time", kDefaultSwingTime, 0.0, 10.0);
        c.swing_height = algorithms::param_or(spec, "swing_height", kDefaultSwingHeight, 0.0, 1.0);
        c.angle_gain = algorithms::param_or(spec, "angle_gain", kDefaultAngleGain, 0.0, 10.0);
        c.initial_state_noise = algorithms::param_or(spec, "initial_state_noise", 0.0, 0.0, 10.0);
        c.random_pushes = detail::int_param_or(spec, "random_pushes", 0, 0, 100);
        c.push_seed = detail::int_param_or(spec, "push_seed", -1, -1, 1 << 30);
        c.push_force = algorithms::param_or(spec, "push_force", 10.0, 0.0, cpg::GaitSchedule::kMaxPushForce);
        c.push_seconds = algorithms::param_or(spec, "push_seconds", cpg::GaitSchedule::kDefaultPushSeconds, 1e-3,
                                              cpg::GaitSchedule::kMaxPushSeconds);
        c.trials = detail::int_param_or(spec, "trials", 1, 1, 100);
        c.torque_gain = algorithms::param_or(spec, "torque_gain", kDefaultTorqueGain, 0.0, 10.0);
        const std::string mode = option_or(spec, "mode", "angle");
        if (mode != "angle" && mode != "torque") {
          throw InvalidInput("problem.options.mode: '" + mode + "' is not angle or torque");
        }
        c.torque_mode = mode == "torque";
        // Thesis §5.5.1: "the appropriate motor torques were generated via a set of standard PD
        // regulators"; our velocity servo is the default the earlier runs used.
        const std::string servo = option_or(spec, "servo", "velocity");
        if (servo != "velocity" && servo != "pd") {
          throw InvalidInput("problem.options.servo: '" + servo + "' is not velocity or pd");
        }
        if (servo == "pd" && c.torque_mode) {
          throw InvalidInput("problem.options.servo: pd servos follow target angles; they need mode angle, not torque");
        }
        if (servo == "velocity" && (spec.params().count("pd_stiffness") > 0 || spec.params().count("pd_damping") > 0 ||
                                    spec.params().count("pd_implicit") > 0)) {
          throw InvalidInput("problem.params.pd_stiffness: PD gains need problem.options.servo pd");
        }
        if (servo == "pd") {
          ph.pd_stiffness = algorithms::param_or(spec, "pd_stiffness", kDefaultPdStiffness, 0.01, 1000.0);
          ph.pd_damping = algorithms::param_or(spec, "pd_damping", kDefaultPdDamping, 0.001, 10.0);
          // The spring is explicit: over one step it moves a joint by time_step k_p / k_d of its
          // error (the damping limits the speed to the spring's torque over it), so at 2 it
          // overshoots as far as it started; biped14 standing still topples from 1.3 (measured).
          ph.pd_implicit_spring = algorithms::param_or(spec, "pd_implicit", 0.0, 0.0, 1.0) >= 0.5;
          const double ratio = ph.pd_stiffness * ph.time_step / ph.pd_damping;
          if (!ph.pd_implicit_spring && ratio > kMaxPdStepRatio) {
            std::ostringstream why;
            why << "problem.params.pd_stiffness: " << ph.pd_stiffness << " x time_step " << ph.time_step
                << " / pd_damping " << ph.pd_damping << " = " << ratio << " exceeds " << kMaxPdStepRatio
                << ": the PD's spring outruns its damping within a step and the joints oscillate; lower "
                   "pd_stiffness or time_step, or raise pd_damping";
            throw InvalidInput(why.str());
          }
        }
        if (spec.params().count("max_time") > 0) {
          c.duration = algorithms::param_or(spec, "max_time", kPaper6Seconds, 0.01, 1e6);
        }
        cpg::GaitScheduleSettings modulation;
        modulation.initial_bias = algorithms::param_or(spec, "bias_scale", 1.0, 0.0, cpg::GaitSchedule::kMaxBias);
        c.time_scale = algorithms::param_or(spec, "time_scale", 1.0, cpg::GaitSchedule::kMinTimeScale,
                                            cpg::GaitSchedule::kMaxTimeScale);
        modulation.ramp = algorithms::param_or(spec, "ramp", 0.5, 0.01, 100.0);
        modulation.switch_bias = algorithms::param_or(spec, "switch_bias", modulation.switch_bias, 0.0, 1.0);
        modulation.switch_ramp = algorithms::param_or(spec, "switch_ramp", modulation.switch_ramp, 0.01, 100.0);
        const double stop_at = algorithms::param_or(spec, "stop_at", -1.0, -1.0, 1e6);
        const double go_at = algorithms::param_or(spec, "go_at", -1.0, -1.0, 1e6);
        if (go_at >= 0.0 && !(stop_at >= 0.0 && go_at > stop_at)) {
          throw InvalidInput("problem.params.go_at: needs stop_at >= 0 before it");
        }
        std::string schedule = option_or(spec, "schedule", "");
        const std::string schedules = option_or(spec, "schedules", "");
        std::vector<std::string> scenario_texts;
        if (!schedules.empty()) {
          if (!schedule.empty()) {
            throw InvalidInput("problem.options.schedules: give schedule or schedules, not both");
          }
          std::size_t from = 0;
          while (true) {
            const std::size_t bar = schedules.find('|', from);
            const std::size_t length = bar == std::string::npos ? std::string::npos : bar - from;
            scenario_texts.push_back(schedules.substr(from, length));
            if (bar == std::string::npos) break;
            from = bar + 1;
          }
          schedule = scenario_texts.front();
          scenario_texts.erase(scenario_texts.begin());
        }
        if (stop_at >= 0.0 || go_at >= 0.0) {
          if (!schedule.empty()) {
            throw InvalidInput("problem.params.stop_at: give stop and go in problem.options.schedule or as "
                               "stop_at/go_at, not both");
          }
          std::vector<cpg::GaitEvent> events{{stop_at, cpg::GaitEvent::Kind::kStop, 0.0}};
          if (go_at >= 0.0) events.push_back({go_at, cpg::GaitEvent::Kind::kGo, 0.0});
          c.schedule = cpg::GaitSchedule(modulation, std::move(events));
        } else {
          const char* field = schedules.empty() ? "problem.options.schedule" : "problem.options.schedules";
          c.schedule = cpg::GaitSchedule::parse(schedule, modulation, field);
        }
        for (const std::string& text : scenario_texts) {
          c.scenarios.push_back(cpg::GaitSchedule::parse(text, modulation, "problem.options.schedules"));
        }
        const std::string switch_genome = option_or(spec, "switch_genome", "");
        const double weight_bound = algorithms::param_or(spec, "weight_bound", cpg::kPaper6WeightBound, 0.01, 10.0);
        const double feedback_bound =
            algorithms::param_or(spec, "feedback_bound", cpg::kPaper6FeedbackBound, 0.01, 10.0);
        c.lower = cpg::Paper6Network::lower(weight_bound, feedback_bound);
        c.upper = cpg::Paper6Network::upper(weight_bound, feedback_bound);
        if (!switch_genome.empty()) {
          c.switch_genes = read_switch_genes(switch_genome, "problem.options.switch_genome", c.lower, c.upper);
        }
        const bool any_switch = c.schedule.has_switch() ||
                                std::any_of(c.scenarios.begin(), c.scenarios.end(),
                                            [](const cpg::GaitSchedule& g) { return g.has_switch(); });
        if (any_switch && c.switch_genes.empty()) {
          throw InvalidInput("problem.options.schedule: 'switch' needs problem.options.switch_genome (the "
                             "genome file of the network to switch to)");
        }
        c.joint_gain = parse_joint_values(option_or(spec, "joint_gains", ""), "joint_gains", 1.0, 0.0, 10.0);
        c.joint_offset =
            parse_joint_values(option_or(spec, "joint_offsets", ""), "joint_offsets", 0.0, -1.5, 1.5);
        if (c.torque_mode && std::any_of(c.joint_offset.begin(), c.joint_offset.end(),
                                         [](double v) { return v != 0.0; })) {
          throw InvalidInput("problem.options.joint_offsets: target-angle offsets need mode angle, not torque");
        }
        c.locked = parse_dofs(option_or(spec, "locked", ""), "locked", model);
        const std::string welded = option_or(spec, "welded", "");
        ph.welded_dofs = welded == "locked" ? c.locked : parse_dofs(welded, "welded", model);
        for (const int dof : ph.welded_dofs) {
          if (std::find(c.locked.begin(), c.locked.end(), dof) == c.locked.end()) {
            throw InvalidInput("problem.options.welded: '" + model.dof_name[static_cast<std::size_t>(dof)] +
                               "' is not a DOF that problem.options.locked locks");
          }
        }
        if (c.steer_gain != 0.0) {
          if (c.torque_mode) {
            throw InvalidInput("problem.params.steer_gain: the steering reflex needs mode angle, not torque");
          }
          for (const char* hip : {"left_hip3", "right_hip3"}) {
            if (std::find(c.locked.begin(), c.locked.end(), model.find_dof(hip)) != c.locked.end()) {
              throw InvalidInput(std::string("problem.params.steer_gain: the steering reflex moves ") + hip +
                                 ", which problem.options.locked locks");
            }
          }
        }
        return std::make_unique<CpgBiped14>(std::move(model), std::move(c));
      });
}

}  // namespace evo::sim
