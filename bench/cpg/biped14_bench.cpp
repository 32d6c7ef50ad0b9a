// cpg_biped14_bench: the cost of Paper VI's evaluations on one core, measured in one run:
//  - ODE steps/s of biped14 (Biped14::step with servo targets, four-point support so the
//    robot stays up for the whole run: the worst case for contacts), in the reference
//    physics (20 iterations, ODE's joint CFM) and the fast one (the default);
//  - the CPG part of a control step alone (Paper VI's 28-neuron network: feedback + one RK4
//    step) and its share of a whole control step (CPG + ODE);
//  - CPU seconds of one 40 s cpg.biped14 evaluation with that support, and evaluations/s,
//    per physics variant (reference, fast, and the exact world with Method 3's phase-1 locks
//    servoed or welded), with the ratio to the reference, and the solver's noise in it: the
//    random genome's jitter and that of the robot holding its start pose ("held"; the mean
//    |second difference| of the joint angles per step, rad; docs/papers/cpg.md);
//  - the evolved walkers (--walker FILE:PRESET, and the Method 1 best of examples/cpg/genomes by
//    default): F and the time walked per physics variant, so a faster physics that stops them
//    walking shows here.
// Issue targets: CPG integration <= 10 % of a step; a 40 s evaluation in <= 0.2 s CPU.
// Usage: cpg_biped14_bench [--quick] [--repeat R] [--perturb K] [--try "key=value,..."]... [--walker FILE:PRESET]...
//   --repeat R: every CPU figure of an evaluation is the least of R runs (default 1);
//   --perturb K: K more runs of each walker from CPG states nudged by 1e-3 (mean F, how many
//          stay up): the spread a chaotic walker has anyway;
//   --quick: 10 s evaluations instead of 40 s (walkers keep their own durations);
//   --try: one more physics variant: cpg.biped14 parameters (CpgBiped14Params, as --set
//          writes them without the problem.cpg_biped14 prefix) over the fast physics, e.g.
//          --try physics.iterations=12, --try "physics.iterations=20,physics.joint_cfm=1e-10,
//          servos.stop_margin=0" (the reference world), --try pd={} or
//          --try 'joint_gains=[{key:"hip2"/value:0.2}]' ('/' stands for a space);
//   PRESET: held (four-point 0.02 m / 2 m, 10 s, no feedback, nothing locked), m1 (four-point 0.1 m / 1 m, 7 s, Method 1's locks, no feedback), m3p1 (Method 3
//          phase 1: two-point support for 1 s, 40 s, hip2/hip3/ankles locked), m3p2 (Method 3
//          phase 2: hip3 locked), apd (cpg_biped14_angle_pd: PD servos, two-point support for
//          2 s, hip3 locked, 20 s), each at the job files' settings (Method 3 with angle_gain 0.5, as
//          docs/papers/cpg.md's runs); FILE a BestIndividual or
//          Genome text file.

#include <linux/perf_event.h>
#include <sys/ioctl.h>
#include <sys/syscall.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <google/protobuf/text_format.h>

#include "algorithms/cpg/paper6_network.hpp"
#include "algorithms/rng.hpp"
#include "coordinator/job_override.hpp"
#include "sim/problems/builtin.hpp"
#include "sim/robots/biped14.hpp"

namespace {

namespace cpg = evo::algorithms::cpg;
using evo::proto::ProblemSpec;

// --perturb: the nudge of the initial CPG states (ours).
constexpr double kPerturbation = 1e-3;

// User-space instructions of this thread (perf_event_open), a load-independent measure of
// the work: on the shared 2-core machine CPU seconds vary by 1.5x from run to run. -1 when
// the kernel does not allow counting.
class InstructionCounter {
 public:
  InstructionCounter() {
    perf_event_attr attr{};
    attr.type = PERF_TYPE_HARDWARE;
    attr.size = sizeof attr;
    attr.config = PERF_COUNT_HW_INSTRUCTIONS;
    attr.exclude_kernel = 1;
    attr.exclude_hv = 1;
    fd_ = static_cast<int>(syscall(SYS_perf_event_open, &attr, 0, -1, -1, 0));
  }
  ~InstructionCounter() {
    if (fd_ >= 0) close(fd_);
  }
  InstructionCounter(const InstructionCounter&) = delete;
  InstructionCounter& operator=(const InstructionCounter&) = delete;
  double read() const {
    long long count = 0;
    if (fd_ < 0 || ::read(fd_, &count, sizeof count) != static_cast<ssize_t>(sizeof count)) return -1.0;
    return static_cast<double>(count);
  }

 private:
  int fd_{-1};
};

double cpu_seconds() {
  timespec now{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &now);
  return static_cast<double>(now.tv_sec) + 1e-9 * static_cast<double>(now.tv_nsec);
}

struct Variant {
  std::string label;
  std::vector<std::pair<std::string, std::string>> settings;  // key=value
};

struct Walker {
  std::string file, preset;
  evo::proto::Genome genome;
};

// "k=v,k=v" into pairs.
std::vector<std::pair<std::string, std::string>> parse_settings(const std::string& text) {
  std::vector<std::pair<std::string, std::string>> out;
  std::stringstream list(text);
  for (std::string item; std::getline(list, item, ',');) {
    const auto eq = item.find('=');
    if (eq == std::string::npos) continue;
    out.emplace_back(item.substr(0, eq), item.substr(eq + 1));
  }
  return out;
}

void apply(const Variant& v, ProblemSpec& spec) {
  evo::proto::JobSpec job;
  *job.mutable_problem() = spec;
  for (const auto& [key, value] : v.settings) {
    std::string text = value;
    std::replace(text.begin(), text.end(), '/', ' ');
    evo::coordinator::set_job_field(job, "problem.cpg_biped14." + key, text);
  }
  spec = job.problem();
}

// Method 3's phase 1 (and Method 1): hip roll, hip yaw and both ankle axes locked.
constexpr const char* kPhase1Locks =
    "[\"left_hip.2\", \"right_hip.2\", \"left_hip3\", \"right_hip3\", \"left_ankle.1\", \"left_ankle.2\", "
    "\"right_ankle.1\", \"right_ankle.2\"]";

ProblemSpec preset_spec(const std::string& preset) {
  std::string text;
  if (preset == "held") {
    text = "support { kind: FOUR_POINT height: 0.02 } feedback: false max_time: 10";
  } else if (preset == "m1") {
    text = std::string("support { kind: FOUR_POINT duration: WHOLE_RUN height: 0.1 distance: 1 } ") +
           "joints { held: " + kPhase1Locks + " } feedback: false max_time: 7";
  } else {
    text = std::string("support { kind: TWO_POINT duration: FIRST_SECONDS height: 0.25 distance: 2 seconds: ") +
           (preset == "apd" ? "2" : "1") + " } joints { held: " +
           (preset == "m3p1" ? kPhase1Locks : "[\"left_hip3\", \"right_hip3\"]") +
           " } feedback: true angle_gain: 0.5" +  // as docs/papers/cpg.md's Method 3 runs
           (preset == "apd" ? " pd {} max_time: 20" : " max_time: 40");  // apd: examples/cpg/angle_pd.textproto
  }
  ProblemSpec spec;
  spec.set_name("cpg.biped14");
  if (!google::protobuf::TextFormat::ParseFromString(text, spec.mutable_cpg_biped14())) {
    throw std::logic_error("preset " + preset + ": " + text);
  }
  return spec;
}

bool read_genome(const std::string& path, evo::proto::Genome& genome) {
  std::ifstream in(path);
  if (!in) return false;
  std::stringstream text;
  text << in.rdbuf();
  evo::proto::BestIndividual best;
  if (text.str().find("genome") != std::string::npos &&
      google::protobuf::TextFormat::ParseFromString(text.str(), &best) && best.has_genome()) {
    genome = best.genome();
    return true;
  }
  return google::protobuf::TextFormat::ParseFromString(text.str(), &genome);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace evo::sim;
  bool quick = false;
  int perturb = 0;
  int repeat = 1;  // --repeat R: CPU figures are the least of R runs (the machine is shared)  // --perturb K: K more runs per walker from CPG states moved by 1e-3
  // The exact world of the walkers (examples/cpg/pd_exact.textproto: PD k_d 0.3, dWorldStep,
  // Method 3's phase-1 locks servoed to 0) and the same with those locks welded
  // (examples/cpg/pd_welded.textproto).
  const std::vector<std::pair<std::string, std::string>> exact = {
      {"exact", "1"}, {"servo", "pd"}, {"pd_damping", "0.3"}, {"locked", kPhase1Locks}};
  auto welded = exact;
  welded.emplace_back("welded", "locked");
  std::vector<Variant> variants = {{"reference", {{"physics", "reference"}}},
                                   {"fast (default)", {}},
                                   {"exact, phase-1 locks servoed", exact},
                                   {"exact, phase-1 locks welded", welded}};
  std::vector<Walker> walkers;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--quick") {
      quick = true;
    } else if (arg == "--repeat" && i + 1 < argc) {
      repeat = std::max(1, std::atoi(argv[++i]));
    } else if (arg == "--perturb" && i + 1 < argc) {
      perturb = std::atoi(argv[++i]);
    } else if (arg == "--try" && i + 1 < argc) {
      variants.push_back({argv[i + 1], parse_settings(argv[i + 1])});
      ++i;
    } else if (arg == "--walker" && i + 1 < argc) {
      const std::string w = argv[++i];
      const auto colon = w.rfind(':');
      walkers.push_back({w.substr(0, colon), colon == std::string::npos ? "m3p1" : w.substr(colon + 1), {}});
    } else {
      std::fprintf(stderr, "usage: cpg_biped14_bench [--quick] [--try \"k=v,...\"]... [--walker FILE:PRESET]...\n");
      return 2;
    }
  }
  // The Method 1 best of examples/cpg/genomes (the bench runs from build/, where examples/ is
  // reachable as ../examples, or from the source tree).
  for (const char* m1 : {"../examples/cpg/genomes/method1_best.textproto", "examples/cpg/genomes/method1_best.textproto",
                         "../../examples/cpg/genomes/method1_best.textproto"}) {
    evo::proto::Genome g;
    if (read_genome(m1, g)) {
      walkers.insert(walkers.begin(), {m1, "m1", g});
      break;
    }
  }
  for (Walker& w : walkers) {
    if (w.genome.has_real()) continue;
    if (!read_genome(w.file, w.genome)) {
      std::fprintf(stderr, "cannot read a genome from %s\n", w.file.c_str());
      return 2;
    }
  }

  const double seconds = quick ? 10.0 : 40.0;
  const ArticulatedModel model = load_articulated_model("cpg/models/biped14.model");

  evo::algorithms::Rng rng(5);
  std::vector<double> genes(cpg::kPaper6Genes);
  const auto lo = cpg::Paper6Network::lower();
  const auto hi = cpg::Paper6Network::upper();
  for (std::size_t i = 0; i < genes.size(); ++i) genes[i] = rng.uniform(lo[i], hi[i]);
  // Keep the network bounded for the timing: no contralateral excitation loop.
  for (int c = 20; c < 24; ++c) genes[static_cast<std::size_t>(c)] = 0.0;
  const cpg::Paper6Network net(genes, true);

  // CPG alone, 5 ms steps.
  const WorldConfig reference_world = biped14_world_config();
  const long steps = static_cast<long>(seconds / reference_world.time_step);
  cpg::Rk4Integrator rk4(net.network(), reference_world.time_step);
  std::vector<double> external(28, 0.0);
  cpg::Paper6Sensors sensors;
  sensors.thigh = {0.1, -0.1};
  sensors.contact = {true, false};
  double sink = 0.0;
  const double c0 = cpu_seconds();
  for (long t = 0; t < steps; ++t) {
    sensors.torso = 1e-6 * static_cast<double>(t % 7);
    net.feedback(sensors, external.data());
    rk4.step(external.data());
    for (int j = 0; j < cpg::kPaper6Joints; ++j) sink += cpg::Paper6Network::joint_output(rk4, j);
  }
  const double cpg_seconds = cpu_seconds() - c0;

  // ODE alone (robot held up by a four-point support, joints servoed to a swinging target).
  auto ode_run = [&](const WorldConfig& world, const BipedOptions& options) {
    SupportConfig support;
    support.kind = SupportKind::kFourPoint;
    support.height = 0.02;
    support.distance = 2.0;
    const long n = static_cast<long>(seconds / world.time_step);
    Biped14 robot(model, world, options, support, 1);
    std::vector<double> targets(model.num_dofs(), 0.0);
    const double o0 = cpu_seconds();
    for (long t = 0; t < n; ++t) {
      const double time = static_cast<double>(t) * world.time_step;
      for (std::size_t d = 0; d < targets.size(); ++d) targets[d] = 0.2 * std::sin(2.0 * time + static_cast<double>(d));
      robot.set_targets(targets);
      robot.step();
    }
    return std::pair<double, long>(cpu_seconds() - o0, n);
  };
  // cpg.biped14's default physics: 16 iterations with joint CFM 1e-5, set points 2 degrees
  // inside the stops.
  WorldConfig fast = reference_world;
  fast.quick_step_iterations = 16;
  fast.joint_cfm = 1e-5;
  BipedOptions inside_stops;
  inside_stops.servo_stop_margin = 0.035;
  const auto [ode_ref, ode_ref_steps] = ode_run(reference_world, BipedOptions{});
  const auto [ode_fast, ode_fast_steps] = ode_run(fast, inside_stops);

  std::printf("biped14, %.0f s runs%s\n", seconds, sink == 12345.0 ? " " : "");
  std::printf("ODE alone, reference (5 ms):  %8.0f steps/s (%.1f us/step), %.3f s CPU per %.0f s\n",
              ode_ref_steps / ode_ref, 1e6 * ode_ref / ode_ref_steps, ode_ref, seconds);
  std::printf("ODE alone, fast (%.0f ms):      %8.0f steps/s (%.1f us/step), %.3f s CPU per %.0f s (%.2fx)\n",
              1e3 * fast.time_step, ode_fast_steps / ode_fast, 1e6 * ode_fast / ode_fast_steps, ode_fast, seconds,
              ode_ref / ode_fast);
  std::printf("CPG control steps/s (feedback + RK4) %10.0f  (%.2f us/step)\n", steps / cpg_seconds, 1e6 * cpg_seconds / steps);
  std::printf("CPG share of a control step, reference %5.1f %%\n", 100.0 * cpg_seconds / (cpg_seconds + ode_ref));

  // Whole evaluations per variant: the random genome on the four-point support, then walkers.
  ProblemSpec supported;
  supported.set_name("cpg.biped14");
  supported.mutable_cpg_biped14()->mutable_support()->set_kind(evo::proto::PostureSupport::FOUR_POINT);
  supported.mutable_cpg_biped14()->mutable_support()->set_height(0.02);
  supported.mutable_cpg_biped14()->mutable_support()->set_distance(2.0);
  supported.mutable_cpg_biped14()->set_max_time(seconds);
  evo::proto::Genome random_genome;
  for (const double g : genes) random_genome.mutable_real()->add_values(g);

  std::printf("\none cpg.biped14 evaluation (random genome, four-point support, %.0f s) and the walkers:\n", seconds);
  std::printf("%-40s %10s %8s %8s %8s %8s%s", "physics", "CPU s", "ratio", "eval/s", "jitter", "held",
              InstructionCounter().read() >= 0.0 ? "  G instr    ratio" : "");
  for (const Walker& w : walkers) std::printf(" | %s %s: F m, walked s, CPU s, ratio[, G instr, ratio]", w.preset.c_str(), w.file.substr(w.file.rfind('/') + 1).c_str());
  std::printf("\n");
  // Rounds over all variants, so a busy spell of the shared machine hits every variant
  // alike; each CPU figure is the least over the rounds.
  struct Row {
    std::unique_ptr<const evo::algorithms::Problem> problem;
    std::vector<std::unique_ptr<const evo::algorithms::Problem>> walker_problems;
    double cpu{1e9};
    double instructions{0.0};
    evo::algorithms::Evaluation e;
    std::vector<double> walker_cpu, walker_instructions;
    std::vector<evo::algorithms::Evaluation> walker_e;
    double held_jitter{0.0};  // the same robot holding its start pose: the solver's noise
  };
  std::vector<Row> rows;
  for (const Variant& v : variants) {
    ProblemSpec spec = supported;
    apply(v, spec);
    Row row;
    row.problem = builtin_problems().make(spec);
    {
      ProblemSpec held = spec;
      auto& gains = *held.mutable_cpg_biped14()->mutable_joint_gains();
      for (const char* joint : {"hip1", "hip2", "hip3", "knee", "ankle", "foot", "waist1", "waist2"}) gains[joint] = 0.0;
      row.held_jitter = builtin_problems().make(held)->evaluate(random_genome, 1).measures.at("jitter");
    }
    for (const Walker& w : walkers) {
      ProblemSpec ws = preset_spec(w.preset);
      apply(v, ws);
      row.walker_problems.push_back(builtin_problems().make(ws));
    }
    row.walker_cpu.assign(walkers.size(), 1e9);
    row.walker_instructions.assign(walkers.size(), 0.0);
    row.walker_e.resize(walkers.size());
    rows.push_back(std::move(row));
  }
  const InstructionCounter counter;
  for (int r = 0; r < repeat; ++r) {
    for (Row& row : rows) {
      const double i0 = counter.read();
      const double e0 = cpu_seconds();
      row.e = row.problem->evaluate(random_genome, 1);
      row.cpu = std::min(row.cpu, cpu_seconds() - e0);
      row.instructions = counter.read() - i0;
      for (std::size_t k = 0; k < walkers.size(); ++k) {
        const double j0 = counter.read();
        const double w0 = cpu_seconds();
        row.walker_e[k] = row.walker_problems[k]->evaluate(walkers[k].genome, 1);
        row.walker_cpu[k] = std::min(row.walker_cpu[k], cpu_seconds() - w0);
        row.walker_instructions[k] = counter.read() - j0;
      }
    }
  }
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Row& row = rows[i];
    std::printf("%-40s %10.3f %7.2fx %8.2f %8.5f %8.5f", variants[i].label.c_str(), row.cpu, rows[0].cpu / row.cpu,
                1.0 / row.cpu, row.e.measures.at("jitter"), row.held_jitter);
    if (row.instructions > 0.0) {
      std::printf(" %8.3f %7.2fx", 1e-9 * row.instructions, rows[0].instructions / row.instructions);
    }
    if (row.e.measures.at("time") < seconds - 0.01) std::printf(" (ended at %.2f s)", row.e.measures.at("time"));
    for (std::size_t k = 0; k < walkers.size(); ++k) {
      const auto& we = row.walker_e[k];
      std::printf(" | %7.2f %6.2f %6.3f %5.2fx", we.fitness, we.measures.at("time"), row.walker_cpu[k],
                  rows[0].walker_cpu[k] / row.walker_cpu[k]);
      if (row.walker_instructions[k] > 0.0) {
        std::printf(" %6.3f %5.2fx", 1e-9 * row.walker_instructions[k],
                    rows[0].walker_instructions[k] / row.walker_instructions[k]);
      }
      if (perturb > 0) {
        // The walkers are chaotic: a 1e-3 nudge of the CPG states moves F about as much as a
        // change of physics may. Mean F and the runs that lasted the whole duration.
        ProblemSpec ws = preset_spec(walkers[k].preset);
        apply(variants[i], ws);
        ws.mutable_cpg_biped14()->set_initial_state_noise(kPerturbation);
        const auto pp = builtin_problems().make(ws);
        double sum = 0.0;
        int lasted = 0;
        for (int n = 1; n <= perturb; ++n) {
          const auto pe = pp->evaluate(walkers[k].genome, static_cast<std::uint64_t>(n));
          sum += pe.fitness;
          if (pe.measures.at("fell") == 0.0) ++lasted;
        }
        std::printf(" (nudged: mean %.2f, %d/%d stay up)", sum / perturb, lasted, perturb);
      }
    }
    std::printf("\n");
  }
  return 0;
}
