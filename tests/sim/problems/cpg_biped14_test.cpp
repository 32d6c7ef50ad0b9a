// cpg.biped14 (Paper VI): evaluation of CPG networks on the 14-DOF biped: determinism,
// fitness F = x - |y| with the measures, hip-ground abort, divergence and bad input.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include <google/protobuf/text_format.h>

#include "algorithms/contracts.hpp"
#include "algorithms/cpg/paper6_network.hpp"
#include "algorithms/rng.hpp"
#include "proto/evo.pb.h"
#include "sim/data_files.hpp"
#include "sim/problems/builtin.hpp"
#include "sim/problems/detail/gait_walk.hpp"
#include "tests/sim/problems/genome_files.hpp"
#include "tests/sim/problems/typed_spec.hpp"

namespace evo::sim {
namespace {

namespace cpg = algorithms::cpg;

proto::ProblemSpec spec(double duration) {
  proto::ProblemSpec s;
  s.set_name("cpg.biped14");
  set_param(s, "max_time", duration);
  return s;
}

// make(s) refuses the spec with an InvalidInput whose message contains `message`.
void expect_refused(const proto::ProblemSpec& s, const std::string& message) {
  EXPECT_THAT([&] { builtin_problems().make(s); },
              ::testing::ThrowsMessage<InvalidInput>(::testing::HasSubstr(message)));
}

proto::Genome genome_of(const std::vector<double>& genes) {
  proto::Genome g;
  for (const double v : genes) g.mutable_real()->add_values(v);
  return g;
}

std::vector<double> random_genes(std::uint64_t seed) {
  algorithms::Rng rng(seed);
  const auto lo = cpg::Paper6Network::lower();
  const auto hi = cpg::Paper6Network::upper();
  std::vector<double> g(lo.size());
  for (std::size_t i = 0; i < g.size(); ++i) g[i] = rng.uniform(lo[i], hi[i]);
  return g;
}

TEST(CpgBiped14, EvaluationsAreDeterministicAndFitnessIsDistanceMinusDeviation) {
  const auto problem = builtin_problems().make(spec(5.0));
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const auto g = genome_of(random_genes(seed));
    const auto a = problem->evaluate(g, 11);
    const auto b = problem->evaluate(g, 11);
    EXPECT_EQ(a.fitness, b.fitness);
    EXPECT_TRUE(std::isfinite(a.fitness));
    EXPECT_NEAR(a.fitness, a.measures.at("distance") - std::abs(a.measures.at("deviation")), 1e-12);
    EXPECT_LE(a.measures.at("time"), 5.0 + 1e-9);
    if (a.measures.at("fell") == 0.0) {
      EXPECT_NEAR(a.measures.at("time"), 5.0, 1e-6);
    }
  }
}

TEST(CpgBiped14, WithoutSupportAnOscillatingNetworkTopplesAndTheHipContactEndsTheRun) {
  const auto problem = builtin_problems().make(spec(20.0));
  // No inter-CPG connections, no feedback: every joint swings with its own half-centre.
  std::vector<double> g = cpg::Paper6Network::lower();
  for (int c = 0; c < cpg::kPaper6Connections; ++c) g[static_cast<std::size_t>(c)] = 0.0;
  const auto e = problem->evaluate(genome_of(g), 1);
  EXPECT_EQ(e.measures.at("fell"), 1.0);
  EXPECT_LT(e.measures.at("time"), 20.0);

  // A four-point support at (0.02 m, 2 m) (Method 1) holds the same robot up for the whole run.
  auto supported = spec(5.0);
  set_param(supported, "support.kind", "FOUR_POINT");
  set_param(supported, "support.height", "0.02");
  set_param(supported, "support.distance", "2");
  const auto held = builtin_problems().make(supported)->evaluate(genome_of(g), 1);
  EXPECT_EQ(held.measures.at("fell"), 0.0);
  EXPECT_NEAR(held.measures.at("time"), 5.0, 1e-6);
}

TEST(CpgBiped14, ADivergingNetworkEndsWithFitnessZero) {
  const auto problem = builtin_problems().make(spec(5.0));
  std::vector<double> g = cpg::Paper6Network::lower();
  for (int c = 0; c < cpg::kPaper6Connections; ++c) g[static_cast<std::size_t>(c)] = 0.0;
  // The contralateral hip connections (group 5) all present and excitatory at the bound:
  // each hip neuron gets 2 x 2 from the other hip, more than 1 + β can hold.
  for (int c = 20; c < 24; ++c) {
    g[static_cast<std::size_t>(c)] = 1.0;
    g[static_cast<std::size_t>(cpg::kPaper6Connections + c)] = cpg::kPaper6WeightBound;
  }
  const auto e = problem->evaluate(genome_of(g), 1);
  EXPECT_EQ(e.measures.at("diverged"), 1.0);
  EXPECT_EQ(e.fitness, 0.0);
  EXPECT_EQ(e.measures.at("jitter"), 0.0);  // the gait measures are there, as 0
  EXPECT_EQ(e.measures.at("swings"), 0.0);
}

// The left knee angle's swing over [from, to) s in a replay's _joints.csv: the range from its
// 5th to its 95th percentile (a few steps of solver jitter are not a swing).
double knee_swing(const std::vector<std::vector<double>>& rows, double from, double to) {
  std::vector<double> knee;
  for (const auto& r : rows) {
    if (r[0] >= from && r[0] < to) knee.push_back(r[2]);
  }
  if (knee.empty()) return 0.0;
  std::sort(knee.begin(), knee.end());
  const auto at = [&](double q) { return knee[static_cast<std::size_t>(q * static_cast<double>(knee.size() - 1))]; };
  return at(0.95) - at(0.05);
}

TEST(CpgBiped14, StopAndGoHaltsTheJointsAndStartsThemAgainInTheReplayPlots) {
  auto s = spec(8.0);
  set_param(s, "support.kind", "FOUR_POINT");
  set_param(s, "support.height", "0.02");
  set_param(s, "modulation.schedules", "[\"2 stop; 5 go\"]");
  set_param(s, "modulation.ramp", "0.5");
  set_param(s, "feedback", "false");
  // 20 solver iterations: in the fast world's 16, the lifted knee of this halted robot
  // jitters for 30 ms at 4.2 s (±0.03 rad, step to step), which is not what is tested here.
  set_param(s, "physics.iterations", "20");
  const auto problem = builtin_problems().make(s);
  std::vector<double> g = cpg::Paper6Network::lower();
  for (int c = 0; c < cpg::kPaper6Connections; ++c) g[static_cast<std::size_t>(c)] = 0.0;
  const auto dir = std::filesystem::temp_directory_path() / ("cpg_biped14_replay_" + std::to_string(::getpid()));
  ASSERT_TRUE(problem->write_replay(genome_of(g), 1, dir, "best"));
  std::ifstream in(dir / "best_joints.csv");
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line,
            "t,left_hip1,left_knee,left_knee_rate,left_ankle,bias_scale,left_contact,right_contact,"
            "left_hip1_command,left_knee_command");
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::stringstream fields(line);
    for (std::string f; std::getline(fields, f, ',');) row.push_back(std::stod(f));
    rows.push_back(row);
  }
  ASSERT_EQ(rows.size(), 1600u);  // 8 s of 5 ms steps
  const double walking = knee_swing(rows, 1.0, 2.0);
  EXPECT_GT(walking, 0.3);
  // Stopped: the knee's command is still and, once the robot has settled, so is the knee.
  double command_lo = 1e9, command_hi = -1e9;
  for (const auto& r : rows) {
    if (r[0] < 4.0 || r[0] >= 5.0) continue;
    command_lo = std::min(command_lo, r[9]);
    command_hi = std::max(command_hi, r[9]);
  }
  EXPECT_LT(command_hi - command_lo, 0.01 * walking);
  EXPECT_LT(knee_swing(rows, 4.0, 5.0), 0.1 * walking);
  EXPECT_GT(knee_swing(rows, 7.0, 8.0), 0.8 * walking);  // going again
  EXPECT_EQ(rows[1000][5], 0.0);                         // bias 0 at t = 5.0 s
  std::ifstream svg(dir / "best_joints.svg");
  std::stringstream text;
  text << svg.rdbuf();
  EXPECT_NE(text.str().find("phase portrait"), std::string::npos);
  if (!::testing::Test::HasFailure()) std::filesystem::remove_all(dir);
}

// Rows of a replay CSV (header skipped).
std::vector<std::vector<double>> read_rows(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::stringstream fields(line);
    for (std::string f; std::getline(fields, f, ',');) row.push_back(std::stod(f));
    rows.push_back(row);
  }
  return rows;
}

// The mean period of column `column` over [from, to) s from its upward crossings of the mean.
double mean_period(const std::vector<std::vector<double>>& rows, std::size_t column, double from, double to) {
  double sum = 0.0;
  int count = 0;
  for (const auto& r : rows) {
    if (r[0] >= from && r[0] < to) sum += r[column], ++count;
  }
  const double mean = sum / count;
  double lo = 1e9, hi = -1e9;
  for (const auto& r : rows) {
    if (r[0] >= from && r[0] < to) lo = std::min(lo, r[column]), hi = std::max(hi, r[column]);
  }
  // Crossings with hysteresis (a quarter of the swing), so joint jitter does not count.
  const double band = 0.25 * (hi - lo);
  std::vector<double> ups;
  bool below = false;
  for (const auto& r : rows) {
    if (r[0] < from || r[0] >= to) continue;
    if (r[column] < mean - band) below = true;
    if (below && r[column] > mean + band) {
      ups.push_back(r[0]);
      below = false;
    }
  }
  if (ups.size() < 2) return 0.0;
  return (ups.back() - ups.front()) / static_cast<double>(ups.size() - 1);
}

// The four-point support (0.02 m, 2 m) holds the robot up whatever the network does.
// The support-held and Method 1 tests run in the world the Method 1 walker was evolved in
// (physics "reference"): the walkers and the unconnected network on the low support are
// chaotic, and in the faster default world they fall at other times (docs/benchmarks.md).
proto::ProblemSpec supported(double duration) {
  auto s = spec(duration);
  set_param(s, "physics.iterations", 20); set_param(s, "physics.joint_cfm", 1e-10); set_param(s, "servos.stop_margin", 0.0);
  set_param(s, "support.kind", "FOUR_POINT");
  set_param(s, "support.height", "0.02");
  set_param(s, "feedback", "false");
  return s;
}

std::vector<double> unconnected() {
  std::vector<double> g = cpg::Paper6Network::lower();
  for (int c = 0; c < cpg::kPaper6Connections; ++c) g[static_cast<std::size_t>(c)] = 0.0;
  return g;
}

std::filesystem::path replay_dir(const std::string& name) {
  return std::filesystem::temp_directory_path() / ("cpg_biped14_" + name + "_" + std::to_string(::getpid()));
}

// The best of a 3 000-evaluation Method 1 run (examples/genomes/cpg_biped14_m1_best.textproto):
// on the four-point support (0.1 m, 1 m), no feedback, it shuffles forward at about 0.25 m/s.
const std::vector<double> kMethod1Walker = {
    0.03879938196346655, 0.41347733139695353, 0.99066290220066577, 0.37023967597664431,
    0.010231688546089024, 0.13484363195665261, 0.15867790598109111, 0.38507167739741166,
    0.51197929733402381, 0.24334855544666978, 0.98241147296080755, 0.82362405040060549,
    0.78515850150079014, 0.21776596352566613, 0.95717670052066606, 0.33283754751896633,
    0.87458223679727742, 0.35622851086697616, 0.80837531018627129, 0.43547786358727003,
    0.38767380682029617, 0.71009826494131, 0.35538526224455913, 0.4899969081060026,
    0.088204926154462626, 0.80537546581549946, 0.043186136377953654, 0.2708738827186008,
    0.54872185129529139, 0.074071957443089476, 0.94857665922291445, 0.997075783064326,
    1.6868250122477821, -1.426336115357913, 0.015385785146681652, 0.075343664478738415,
    1.3281354835483805, -1.3509263739707564, -0.58461879350804669, -0.902971220414043,
    -1.5578817764304942, 1.0022606138050687, 0.582891997622458, -0.12817014732908971,
    0.7207897705476376, -1.3382762430150428, -1.9769523829264015, 1.1627230926997281,
    1.8053332943673666, -1.0515811504427797, -1.4221278374417783, -1.7532845935886625,
    -0.8489658518012102, -1.5623553984141521, 0.25445489867265536, -1.9449591841566112,
    -0.74517522944934189, 1.9632318397072615, -1.6646512557614845, 1.3536770968460252,
    -1.7939098283360813, -0.27609788383561451, -0.61656673047335575, 1.7591909020961674,
    -1.556550398241197, 0.59922451820414047, 0.99096912735225917, -1.8594846254359076,
    1.1632153961902616, 0.66790992941764626, -1.0198594998832444, 1.9425719520526679,
    -1.7516444592201252, 0.40678402102019096, -1.6347468891908519, -1.5798522679848799,
    1.5013756498087516, -1.5794466548024317, 1.7902309046854676, 1.1899646986793484,
    -0.026019805232034621, 0.69823553070876, -1.1092301426644751, 0.030716072126797833,
};

proto::ProblemSpec method1(double duration) {
  auto s = spec(duration);
  set_param(s, "physics.iterations", 20); set_param(s, "physics.joint_cfm", 1e-10); set_param(s, "servos.stop_margin", 0.0);
  set_param(s, "support.kind", "FOUR_POINT");
  set_param(s, "joints.held", "[\"left_hip.2\", \"right_hip.2\", \"left_hip3\", \"right_hip3\", \"left_ankle.1\", \"left_ankle.2\", \"right_ankle.1\", \"right_ankle.2\"]");
  set_param(s, "support.height", "0.1");
  set_param(s, "support.distance", "1");
  set_param(s, "feedback", "false");
  return s;
}

// Mean forward speed over [from, to) from a _speed.csv's x column.
double mean_speed(const std::vector<std::vector<double>>& rows, double from, double to) {
  double x0 = 0.0, x1 = 0.0;
  for (const auto& r : rows) {
    if (r[0] <= from) x0 = r[1];
    if (r[0] <= to) x1 = r[1];
  }
  return (x1 - x0) / (to - from);
}

TEST(CpgBiped14, ReferencePhysicsReproducesTheMethod1WalkersRecordedFitness) {
  // The walker's file records F = 1.4672689650595951 m, from the run that evolved it in the
  // world of the earlier sessions (options.physics "reference" now).
  auto s = method1(7.0);
  set_param(s, "physics.iterations", 20); set_param(s, "physics.joint_cfm", 1e-10); set_param(s, "servos.stop_margin", 0.0);
  const auto e = builtin_problems().make(s)->evaluate(genome_of(kMethod1Walker), 1);
  EXPECT_NEAR(e.fitness, 1.4672689650595951, 1e-9);
  EXPECT_EQ(e.measures.at("fell"), 0.0);
}

TEST(CpgBiped14, AJointGainOfZeroHoldsTheJointsAsALockDoes) {
  auto locked = method1(3.0);
  auto zero_gain = method1(3.0);
  set_param(zero_gain, "joints.held", "[\"left_hip3\", \"right_hip3\"]");
  set_param(zero_gain, "joint_gains", "[{ key: \"hip2\" value: 0 }, { key: \"ankle\" value: 0 }, { key: \"foot\" value: 0 }]");
  const auto g = genome_of(kMethod1Walker);
  const double f = builtin_problems().make(locked)->evaluate(g, 1).fitness;
  EXPECT_EQ(builtin_problems().make(zero_gain)->evaluate(g, 1).fitness, f);
  // Unlocked at full gain the same genome moves otherwise.
  clear_param(zero_gain, "joint_gains");
  EXPECT_NE(builtin_problems().make(zero_gain)->evaluate(g, 1).fitness, f);
}

// The left knee's mean angle over [1, 2) s of a replay of `s` (genome `g`).
double mean_knee_angle(const proto::ProblemSpec& s, const std::vector<double>& g, const std::string& tag) {
  const auto dir = std::filesystem::temp_directory_path() / ("cpg_biped14_knee_" + tag + std::to_string(::getpid()));
  EXPECT_TRUE(builtin_problems().make(s)->write_replay(genome_of(g), 1, dir, "best"));
  double sum = 0.0;
  int n = 0;
  for (const auto& row : read_rows(dir / "best_joints.csv")) {
    if (row[0] >= 1.0 && row[0] < 2.0) {
      sum += row[2];
      ++n;
    }
  }
  std::filesystem::remove_all(dir);
  return n > 0 ? sum / n : std::nan("");
}

TEST(CpgBiped14, AJointOffsetBendsTheJointsRestAngleInAngleMode) {
  // On the four-point support, the knee's CPG output at gain 0: its servo holds the offset.
  auto s = method1(2.0);
  set_param(s, "joint_gains", "[{ key: \"knee\" value: 0 }]");
  EXPECT_NEAR(mean_knee_angle(s, kMethod1Walker, "straight"), 0.0, 0.03);
  set_param(s, "joint_offsets", "[{ key: \"knee\" value: 0.4 }]");
  EXPECT_NEAR(mean_knee_angle(s, kMethod1Walker, "bent"), 0.4, 0.05);
  // At full gain the CPG's swing sits on the offset: the mean knee angle is more bent.
  clear_param(s, "joint_gains");
  const double bent_swing = mean_knee_angle(s, kMethod1Walker, "swing");
  clear_param(s, "joint_offsets");
  const double straight_swing = mean_knee_angle(s, kMethod1Walker, "straight_swing");
  EXPECT_GT(bent_swing, straight_swing + 0.1) << straight_swing;
}

TEST(CpgBiped14, PhysicsAndJointGainOptionsOutsideTheirRangesAreInvalidInput) {
  const auto bad = [](const std::string& path, const std::string& value) {
    auto s = method1(1.0);
    set_param(s, path, value);
    EXPECT_THROW(builtin_problems().make(s), InvalidInput) << path << "=" << value;
  };
  bad("joint_gains", "[{ key: \"elbow\" value: 1 }]");
  bad("joint_gains", "[{ key: \"hip2\" value: -1 }]");
  bad("joint_offsets", "[{ key: \"knee\" value: 2 }]");
  bad("physics.time_step", "0.5");
  bad("physics.time_step", "0.03");  // within the shared range, beyond biped14's
  bad("physics.iterations", "0");
  bad("physics.friction", "0.001");
  bad("physics.sor_w", "2.5");
  bad("physics.contacts", "0");
  bad("servos.stop_margin", "0.6");
}

// biped14 takes the robots' shared physics and servos groups as every robot does: the floor's
// friction and the servos' gain change the Method 1 walk.
TEST(CpgBiped14, TheSharedFrictionAndServoGainChangeTheWalk) {
  const auto walk = [](const std::string& path, const std::string& value) {
    auto s = method1(3.0);
    if (!path.empty()) set_param(s, path, value);
    return builtin_problems().make(s)->evaluate(genome_of(kMethod1Walker), 1).fitness;
  };
  const double plain = walk("", "");
  EXPECT_NE(walk("physics.friction", "0.3"), plain);
  EXPECT_NE(walk("servos.gain", "20"), plain);
  EXPECT_EQ(walk("physics.friction", "1"), plain);
}

// Method 3 phase 2 (examples/cpg_biped14_m3_phase2.textproto): its file's problem, in the
// world its shipped walker was evolved in: servo set points allowed on the stops.
proto::ProblemSpec method3_phase2() {
  auto s = spec(40.0);
  set_param(s, "servos.stop_margin", "0");
  set_param(s, "support.kind", "TWO_POINT");
  set_param(s, "support.duration", "FIRST_SECONDS");
  set_param(s, "joints.held", "[\"left_hip3\", \"right_hip3\"]");
  set_param(s, "joint_gains", "[{ key: \"hip2\" value: 0.25 }, { key: \"ankle\" value: 0.25 }, { key: \"foot\" value: 0.25 }]");
  set_param(s, "angle_gain", "0.5");
  return s;
}

TEST(CpgBiped14, TheMethod3Phase2WalkerWalksTheFortySecondsAtAQuarterOfItsFrontalOutput) {
  // examples/genomes/cpg_biped14_m3_phase2_best.textproto, evolved in the fast physics with
  // set points on the stops.
  const auto g = genome_file("genomes/cpg_biped14_m3_phase2_best.textproto");
  const auto e = builtin_problems().make(method3_phase2())->evaluate(g, 1);
  EXPECT_EQ(e.measures.at("fell"), 0.0);
  EXPECT_NEAR(e.fitness, 14.342268221407394, 1e-6);
  EXPECT_NEAR(e.measures.at("support_dropped_at"), 1.0, 1e-9);
  // It rides the knee stops' chatter (Biped14Servos): with set points 2 degrees inside the
  // stops, the default, it falls as the support drops.
  auto margin = method3_phase2();
  clear_param(margin, "servos.stop_margin");
  const auto without = builtin_problems().make(margin)->evaluate(g, 1);
  EXPECT_EQ(without.measures.at("fell"), 1.0);
  EXPECT_LT(without.measures.at("time"), 2.0);
  // Its phase 1 seed, cloned with hip2 and the ankles unlocked at full output, falls soon
  // after the support drops (the manual (docs/), "Where it stands").
  auto full = method3_phase2();
  clear_param(full, "joint_gains");
  const auto clone = builtin_problems().make(full)->evaluate(genome_file("genomes/cpg_biped14_m3_phase1_best.textproto"), 1);
  EXPECT_EQ(clone.measures.at("fell"), 1.0);
  EXPECT_LT(clone.measures.at("time"), 3.0);
}

TEST(CpgBiped14, FallScalingKeepsTheShareOfFOfTheTimeARunLasted) {
  // The shipped phase 2 walker in the default world falls soon after its support drops.
  auto s = method3_phase2();
  clear_param(s, "servos.stop_margin");
  const auto g = genome_file("genomes/cpg_biped14_m3_phase2_best.textproto");
  const auto plain = builtin_problems().make(s)->evaluate(g, 1);
  set_param(s, "fitness.fall_scaling", "true");
  const auto scaled = builtin_problems().make(s)->evaluate(g, 1);
  ASSERT_EQ(plain.measures.at("fell"), 1.0);
  ASSERT_GT(plain.fitness, 0.0);
  EXPECT_EQ(scaled.measures.at("time"), plain.measures.at("time"));
  EXPECT_NEAR(scaled.fitness, plain.fitness * plain.measures.at("time") / 40.0, 1e-12);
  // A run that lasts is not scaled.
  set_param(s, "servos.stop_margin", "0");
  const auto walker = builtin_problems().make(s)->evaluate(g, 1);
  EXPECT_EQ(walker.measures.at("fell"), 0.0);
  EXPECT_NEAR(walker.fitness, 14.342268221407394, 1e-6);
}

TEST(CpgBiped14, PdServosHoldTheStartPoseAtTheirDefaultStiffnessAndNotAtAQuarterOfIt) {
  // Every CPG output times 0: every target is the start pose, unsupported, for 6 s.
  auto s = spec(6.0);
  set_param(s, "joint_gains", "[{ key: \"hip1\" value: 0 }, { key: \"hip2\" value: 0 }, { key: \"hip3\" value: 0 }, { key: \"knee\" value: 0 }, { key: \"ankle\" value: 0 }, { key: \"foot\" value: 0 }, { key: \"waist1\" value: 0 }, { key: \"waist2\" value: 0 }]");
  const auto g = genome_of(random_genes(3));
  const auto velocity = builtin_problems().make(s)->evaluate(g, 1);
  set_param(s, "servo", "PD");
  const auto pd = builtin_problems().make(s)->evaluate(g, 1);
  for (const auto& e : {velocity, pd}) {
    EXPECT_EQ(e.measures.at("fell"), 0.0);
    EXPECT_NEAR(e.measures.at("time"), 6.0, 1e-9);
    EXPECT_LT(std::abs(e.measures.at("distance")), 0.03);
  }
  for (const auto& e : {velocity, pd}) {  // standing: both feet down, none lifted
    EXPECT_EQ(e.measures.at("single_support"), 0.0);
    EXPECT_EQ(e.measures.at("airborne"), 0.0);
    EXPECT_LT(e.measures.at("foot_lift"), 0.002);
  }
  // 1.25 per rad: 25 N m/rad per ankle against the 7 kg robot's 24 N m/rad of toppling
  // moment (its centre of mass 0.35 m above the ankles), less the give of knees and hips.
  set_param(s, "pd.stiffness", "1.25");
  const auto soft = builtin_problems().make(s)->evaluate(g, 1);
  EXPECT_EQ(soft.measures.at("fell"), 1.0);
  EXPECT_LT(soft.measures.at("time"), 4.0);
}

TEST(CpgBiped14, PdServosNeedAngleModeAndTheirGainsNeedThem) {
  auto s = spec(1.0);
  set_param(s, "servo", "PD");
  set_param(s, "mode", "TORQUE");
  expect_refused(s, "problem.cpg_biped14.servo: PD servos follow target angles; they need mode ANGLE");
  s = spec(1.0);
  set_param(s, "servo", "PD");
  set_param(s, "pd.stiffness", "0");
  expect_refused(s, "problem.cpg_biped14.pd.stiffness: 0 is outside [0.01, 1000]");
  // 40 x 0.005 s / 0.1: the explicit spring would outrun its damping in a step.
  set_param(s, "pd.stiffness", "40");
  expect_refused(s, "outruns its damping");
  set_param(s, "pd.damping", "0.2");  // 1.0
  EXPECT_NO_THROW(builtin_problems().make(s));
  // With the spring solved implicitly any ratio is stable and accepted.
  set_param(s, "pd.damping", "0.05");  // 4
  set_param(s, "pd.implicit", "true");
  EXPECT_NO_THROW(builtin_problems().make(s));
}

TEST(CpgBiped14, SupportPenaltyKeepsTheShareOfFOfTheStepsOffTheSupport) {
  // The Method 1 walker leans on its four-point support part of the time.
  auto s = method1(7.0);
  const auto g = genome_of(kMethod1Walker);
  const auto plain = builtin_problems().make(s)->evaluate(g, 1);
  const double share = plain.measures.at("on_support");
  EXPECT_GT(share, 0.05);
  EXPECT_LT(share, 0.95);
  // It shuffles on the support, one foot off the ground at times, lifting it about 2 cm.
  EXPECT_GT(plain.measures.at("single_support"), 0.05);
  EXPECT_NEAR(plain.measures.at("foot_lift"), 0.0226, 0.001);
  set_param(s, "fitness.support_penalty", "true");
  const auto punished = builtin_problems().make(s)->evaluate(g, 1);
  EXPECT_EQ(punished.measures.at("on_support"), share);
  EXPECT_NEAR(punished.fitness, plain.fitness * (1.0 - share), 1e-12);
  // Without a support nothing is on it.
  auto none = spec(1.0);
  EXPECT_EQ(builtin_problems().make(none)->evaluate(g, 1).measures.at("on_support"), 0.0);
}

TEST(CpgBiped14, WeightAndFeedbackBoundsSetTheGenesRangesAndGenomesOutsideThemAreInvalid) {
  auto s = spec(0.5);
  set_param(s, "weight_bound", "0.5");
  set_param(s, "feedback_bound", "0.25");
  const auto problem = builtin_problems().make(s);
  const auto schema = problem->schema();
  ASSERT_EQ(schema.lower_size(), cpg::kPaper6Genes);
  EXPECT_EQ(schema.lower(0), 0.0);  // presence
  EXPECT_EQ(schema.upper(0), 1.0);
  EXPECT_EQ(schema.lower(cpg::kPaper6Connections), -0.5);  // a connection weight
  EXPECT_EQ(schema.upper(2 * cpg::kPaper6Connections - 1), 0.5);
  EXPECT_EQ(schema.lower(2 * cpg::kPaper6Connections), -0.25);  // feedback
  EXPECT_EQ(schema.upper(cpg::kPaper6Genes - 1), 0.25);
  std::vector<double> g(cpg::kPaper6Genes, 0.0);
  EXPECT_NO_THROW(problem->evaluate(genome_of(g), 1));
  g[cpg::kPaper6Connections] = 0.75;  // within the default 2, outside 0.5
  EXPECT_THAT([&] { problem->evaluate(genome_of(g), 1); },
              ::testing::ThrowsMessage<InvalidInput>(::testing::HasSubstr("outside its bounds")));
  EXPECT_NO_THROW(builtin_problems().make(spec(0.5))->evaluate(genome_of(g), 1));
}

TEST(CpgBiped14, FallLookbackKeepsTheFitnessOfThatLongBeforeTheFall) {
  // The shipped phase 2 walker in the default world falls soon after its support drops.
  auto s = method3_phase2();
  clear_param(s, "servos.stop_margin");
  const auto g = genome_file("genomes/cpg_biped14_m3_phase2_best.textproto");
  const auto plain = builtin_problems().make(s)->evaluate(g, 1);
  ASSERT_EQ(plain.measures.at("fell"), 1.0);
  const double fell_at = plain.measures.at("time");
  // Its F step by step, from a replay.
  const auto dir = replay_dir("lookback");
  ASSERT_TRUE(builtin_problems().make(s)->write_replay(g, 1, dir, "best"));
  const auto rows = read_rows(dir / "best.csv");
  std::filesystem::remove_all(dir);
  ASSERT_FALSE(rows.empty());
  EXPECT_NEAR(rows.back()[0], fell_at, 1e-9);
  EXPECT_NEAR(rows.back()[10], plain.fitness, 1e-5);  // the CSV has 6 digits
  set_param(s, "fitness.fall_lookback", "0.5");
  const auto looked_back = builtin_problems().make(s)->evaluate(g, 1);
  const auto before = std::find_if(rows.begin(), rows.end(), [&](const auto& r) { return r[0] > fell_at - 0.5 - 1e-6; });
  ASSERT_NE(before, rows.end());
  EXPECT_NEAR((*before)[0], fell_at - 0.5, 1e-6);
  EXPECT_NEAR(looked_back.fitness, (*before)[10], 1e-5);
  EXPECT_NE(looked_back.fitness, plain.fitness);
  EXPECT_EQ(looked_back.measures.at("distance"), plain.measures.at("distance"));  // the measures stay
  // Looking back past the start gives 0.
  set_param(s, "fitness.fall_lookback", fell_at + 1.0);
  EXPECT_EQ(builtin_problems().make(s)->evaluate(g, 1).fitness, 0.0);
}

// Method 3's phase 1 set-up with PD servos and fall shaping (the PD shuffle's run).
proto::ProblemSpec method3_phase1_pd() {
  auto s = spec(40.0);
  set_param(s, "support.kind", "TWO_POINT");
  set_param(s, "support.duration", "FIRST_SECONDS");
  set_param(s, "joints.held", "[\"left_hip.2\", \"right_hip.2\", \"left_hip3\", \"right_hip3\", \"left_ankle.1\", \"left_ankle.2\", \"right_ankle.1\", \"right_ankle.2\"]");
  set_param(s, "servo", "PD");
  set_param(s, "angle_gain", "0.5");
  set_param(s, "fitness.fall_lookback", "1");
  set_param(s, "fitness.fall_scaling", "true");
  return s;
}

// examples/cpg_biped14_exact.textproto's problem: Method 3 phase 1, PD k_d 0.3, the exact
// solver, step fitness.
proto::ProblemSpec exact_job(double seconds) {
  auto s = method3_phase1_pd();
  set_param(s, "max_time", seconds);
  set_param(s, "physics.stepper", "EXACT");
  set_param(s, "pd.damping", "0.3");
  set_param(s, "fitness.step_fitness", "1");
  return s;
}

// The runs that evolved the walkers on from seed 2's: exact_job with single_support_target 0.4
// and heading_penalty 2 (examples/cpg_biped14_exact_endurance.textproto's fitness).
proto::ProblemSpec walker_job(double seconds) {
  auto s = exact_job(seconds);
  set_param(s, "fitness.single_support_target", "0.4");
  set_param(s, "fitness.heading_penalty", "2");
  return s;
}

// examples/cpg_biped14_welded.textproto's problem: the exact job with its locked DOFs welded.
proto::ProblemSpec welded_job(double seconds) {
  auto s = exact_job(seconds);
  set_param(s, "joints.weld_held", "true");
  return s;
}

TEST(CpgBiped14, WeldsMustBeLockedDofsAndTheWeldedWorldIsAnotherDeterministicWorld) {
  auto s = exact_job(1.0);
  set_param(s, "joints.welded", "[\"left_knee\"]");
  expect_refused(s, "problem.cpg_biped14.joints.welded: left_knee is driven by the controller, not held");
  set_param(s, "joints.welded", "[\"left_hip.2\", \"left_elbow\"]");
  expect_refused(s, "problem.cpg_biped14.joints.welded: the model has no joint or DOF \"left_elbow\"");
  const auto welded = builtin_problems().make(welded_job(10.0));
  const auto servoed = builtin_problems().make(exact_job(10.0));
  const auto g = genome_of(random_genes(4));
  const auto a = welded->evaluate(g, 1);
  EXPECT_EQ(a.fitness, welded->evaluate(g, 1).fitness);
  EXPECT_TRUE(std::isfinite(a.fitness));
  // Rigid locks are not the servos' (which give a little under load): another trajectory.
  EXPECT_NE(a.measures.at("distance"), servoed->evaluate(g, 1).measures.at("distance"));
}

TEST(CpgBiped14, StepFitnessGivesTheShuffleNothingAndCountsOnlyTheSwingsTravelAtWeightOne) {
  // examples/genomes/cpg_biped14_pd_shuffle.textproto slides 6.1 m in 40 s without a footstep.
  const auto g = genome_file("genomes/cpg_biped14_pd_shuffle.textproto");
  auto s = method3_phase1_pd();
  const auto plain = builtin_problems().make(s)->evaluate(g, 1);
  EXPECT_NEAR(plain.fitness, 6.024791750004912, 1e-6);
  EXPECT_EQ(plain.measures.at("fell"), 0.0);
  EXPECT_EQ(plain.measures.at("swings"), 0.0);
  EXPECT_EQ(plain.measures.at("swing_travel"), 0.0);
  set_param(s, "fitness.step_fitness", "1");
  const auto stepped = builtin_problems().make(s)->evaluate(g, 1);
  EXPECT_EQ(stepped.measures.at("distance"), plain.measures.at("distance"));
  EXPECT_NEAR(stepped.fitness, -std::abs(plain.measures.at("deviation")), 1e-12);
  // examples/genomes/cpg_biped14_pd_hop.textproto hops on 1.8 m in footsteps and falls:
  // F = min(x, half the swings' travel) - |y|, then fall_lookback and fall_scaling.
  const auto hop = genome_file("genomes/cpg_biped14_pd_hop.textproto");
  s = method3_phase1_pd();
  clear_param(s, "fitness.fall_lookback");
  clear_param(s, "fitness.fall_scaling");
  set_param(s, "fitness.step_fitness", "1");
  const auto hopper = builtin_problems().make(s)->evaluate(hop, 1);
  EXPECT_EQ(hopper.measures.at("fell"), 1.0);
  EXPECT_GE(hopper.measures.at("swings"), 4.0);
  EXPECT_GT(hopper.measures.at("swing_travel"), 1.0);
  EXPECT_NEAR(hopper.fitness,
              std::min(hopper.measures.at("distance"), 0.5 * hopper.measures.at("swing_travel")) -
                  std::abs(hopper.measures.at("deviation")),
              1e-12);
  EXPECT_LT(hopper.fitness, hopper.measures.at("distance") - std::abs(hopper.measures.at("deviation")));
  // A weight between blends: F = (1 - s) x + s min(x, half the travel) - |y|.
  set_param(s, "fitness.step_fitness", "0.25");
  const auto blended = builtin_problems().make(s)->evaluate(hop, 1);
  EXPECT_NEAR(blended.fitness,
              0.75 * hopper.measures.at("distance") +
                  0.25 * std::min(hopper.measures.at("distance"), 0.5 * hopper.measures.at("swing_travel")) -
                  std::abs(hopper.measures.at("deviation")),
              1e-12);
  // Lower thresholds count more swings.
  set_param(s, "fitness.swing_time", "0.02");
  set_param(s, "fitness.swing_height", "0");
  EXPECT_GT(builtin_problems().make(s)->evaluate(hop, 1).measures.at("swings"), hopper.measures.at("swings"));
}

TEST(CpgBiped14, TheShuffleVibratesItsJointsAndJitterScaleKeepsLittleOfItsDistance) {
  const auto g = genome_file("genomes/cpg_biped14_pd_shuffle.textproto");
  auto s = method3_phase1_pd();
  const auto shuffle = builtin_problems().make(s)->evaluate(g, 1);
  // Its hips jitter with a steady command (docs/papers/cpg.md): the mean |second difference| of
  // the joint angles is several times a held pose's.
  auto held = s;
  set_param(held, "joint_gains", "[{ key: \"hip1\" value: 0 }, { key: \"hip2\" value: 0 }, { key: \"hip3\" value: 0 }, { key: \"knee\" value: 0 }, { key: \"ankle\" value: 0 }, { key: \"foot\" value: 0 }, { key: \"waist1\" value: 0 }, { key: \"waist2\" value: 0 }]");
  const auto still = builtin_problems().make(held)->evaluate(g, 1);
  EXPECT_EQ(still.measures.at("fell"), 0.0);
  EXPECT_GT(shuffle.measures.at("jitter"), 0.02);
  EXPECT_GT(shuffle.measures.at("jitter"), 5.0 * still.measures.at("jitter"));
  // A held pose jitters too, from QuickStep's unconverged solution: less with more iterations.
  set_param(held, "physics.iterations", "64");
  const auto converged = builtin_problems().make(held)->evaluate(g, 1);
  EXPECT_EQ(converged.measures.at("fell"), 0.0);
  EXPECT_LT(converged.measures.at("jitter"), 0.25 * still.measures.at("jitter"));
  // dWorldStep's exact LCP has none, and there the shuffle falls as its support drops.
  set_param(held, "physics.stepper", "EXACT");
  const auto exact = builtin_problems().make(held)->evaluate(g, 1);
  EXPECT_EQ(exact.measures.at("fell"), 0.0);
  EXPECT_LT(exact.measures.at("jitter"), 1e-5);
  auto exact_shuffle = s;
  set_param(exact_shuffle, "physics.stepper", "EXACT");
  const auto fell = builtin_problems().make(exact_shuffle)->evaluate(g, 1);
  EXPECT_EQ(fell.measures.at("fell"), 1.0);
  EXPECT_LT(fell.measures.at("time"), 2.0);
  set_param(s, "fitness.jitter_scale", "0.003");
  const auto scaled = builtin_problems().make(s)->evaluate(g, 1);
  EXPECT_EQ(scaled.measures.at("jitter"), shuffle.measures.at("jitter"));
  EXPECT_NEAR(scaled.fitness, shuffle.fitness * 0.003 / (0.003 + shuffle.measures.at("jitter")), 1e-12);
  EXPECT_LT(scaled.fitness, 0.15 * shuffle.fitness);
}

TEST(CpgBiped14, AliveBonusAddsItsShareOfTheTimeTheRobotStayedUp) {
  auto s = method3_phase1_pd();
  const auto hop = genome_file("genomes/cpg_biped14_pd_hop.textproto");
  const auto shuffle = genome_file("genomes/cpg_biped14_pd_shuffle.textproto");
  const auto problem = builtin_problems().make(s);
  const auto hop_plain = problem->evaluate(hop, 1);
  const auto shuffle_plain = problem->evaluate(shuffle, 1);
  set_param(s, "fitness.alive_bonus", "0.5");
  const auto with_bonus = builtin_problems().make(s);
  ASSERT_EQ(hop_plain.measures.at("fell"), 1.0);
  EXPECT_NEAR(with_bonus->evaluate(hop, 1).fitness, hop_plain.fitness + 0.5 * hop_plain.measures.at("time") / 40.0, 1e-12);
  ASSERT_EQ(shuffle_plain.measures.at("fell"), 0.0);
  EXPECT_NEAR(with_bonus->evaluate(shuffle, 1).fitness, shuffle_plain.fitness + 0.5, 1e-12);
}

TEST(CpgBiped14, TheExactWorldsBestStepsWithAlternatingFeetAndLastsWithoutTheSolversNoise) {
  auto s = exact_job(20);
  const auto g = genome_file("genomes/cpg_biped14_exact_best.textproto");
  const auto e = builtin_problems().make(s)->evaluate(g, 1);
  EXPECT_NEAR(e.fitness, 2.737785419986444, 1e-6);
  EXPECT_EQ(e.measures.at("fell"), 0.0);
  EXPECT_GE(e.measures.at("swings"), 50.0);          // footsteps, not a slide
  EXPECT_GT(e.measures.at("single_support"), 0.5);   // one foot down more than half the time
  EXPECT_LT(e.measures.at("airborne"), 0.01);        // a walk, not a run or hops
  EXPECT_LT(e.measures.at("jitter"), 1e-3);
  EXPECT_GT(e.measures.at("distance"), 5.0);
  // Its phase 2 (hip2 and the ankles unlocked at a quarter of their CPGs' output) steps too.
  set_param(s, "joints.held", "[\"left_hip3\", \"right_hip3\"]");
  set_param(s, "joint_gains", "[{ key: \"hip2\" value: 0.25 }, { key: \"ankle\" value: 0.25 }, { key: \"foot\" value: 0.25 }]");
  const auto p2 = builtin_problems().make(s)->evaluate(genome_file("genomes/cpg_biped14_exact_phase2_best.textproto"), 1);
  EXPECT_NEAR(p2.fitness, 3.3032278382327878, 1e-6);
  EXPECT_EQ(p2.measures.at("fell"), 0.0);
  EXPECT_GE(p2.measures.at("swings"), 55.0);
  EXPECT_GT(p2.measures.at("single_support"), 0.6);
  // The same job with seed 2 found a faster one.
  clear_param(s, "joint_gains");
  set_param(s, "joints.held", "[\"left_hip.2\", \"right_hip.2\", \"left_hip3\", \"right_hip3\", \"left_ankle.1\", \"left_ankle.2\", \"right_ankle.1\", \"right_ankle.2\"]");
  const auto s2 = builtin_problems().make(s)->evaluate(genome_file("genomes/cpg_biped14_exact_seed2_best.textproto"), 1);
  EXPECT_NEAR(s2.fitness, 4.0370622075764091, 1e-6);
  EXPECT_EQ(s2.measures.at("fell"), 0.0);
  EXPECT_GE(s2.measures.at("swings"), 60.0);
  EXPECT_GT(s2.measures.at("distance"), 8.0);
}

TEST(CpgBiped14, SingleSupportTargetCutsAHopOnBothFeetButNotAWalk) {
  // Seed 2's phase 2 hops on both feet (one foot down 3 % of the time); seed 2's phase 1 walks.
  auto s = exact_job(20);
  const auto walker = genome_file("genomes/cpg_biped14_exact_seed2_best.textproto");
  const auto walk = builtin_problems().make(s)->evaluate(walker, 1);
  auto phase2 = s;
  set_param(phase2, "joints.held", "[\"left_hip3\", \"right_hip3\"]");
  set_param(phase2, "joint_gains", "[{ key: \"hip2\" value: 0.25 }, { key: \"ankle\" value: 0.25 }, { key: \"foot\" value: 0.25 }]");
  const auto hopper = genome_file("genomes/cpg_biped14_exact_phase2_seed2_hop.textproto");
  const auto hop = builtin_problems().make(phase2)->evaluate(hopper, 1);
  EXPECT_NEAR(hop.fitness, 6.9129624622965054, 1e-6);
  EXPECT_EQ(hop.measures.at("fell"), 0.0);
  EXPECT_LT(hop.measures.at("single_support"), 0.05);
  EXPECT_GT(hop.measures.at("airborne"), 0.15);
  ASSERT_GT(walk.measures.at("single_support"), 0.4);
  set_param(s, "fitness.single_support_target", "0.4");
  set_param(phase2, "fitness.single_support_target", "0.4");
  const auto walk_cut = builtin_problems().make(s)->evaluate(walker, 1);
  const auto hop_cut = builtin_problems().make(phase2)->evaluate(hopper, 1);
  EXPECT_EQ(walk_cut.fitness, walk.fitness);
  EXPECT_NEAR(hop_cut.fitness, hop.fitness * hop.measures.at("single_support") / 0.4, 1e-12);
  EXPECT_LT(hop_cut.fitness, walk_cut.fitness);
  EXPECT_EQ(hop_cut.measures.at("distance"), hop.measures.at("distance"));
}

// A genome found by a run of cpg_biped14_angle_pd (with fall_lookback 1 and fall_scaling 1):
// at 1.16 s it spins the pelvis until a support end 2 m out is driven deep into the floor
// within a step, and the contact's correction launched the robot at 23 m/s, 27 m up.
const std::vector<double> kLauncher = {
    0.1145707470024292, 0.34395155456459625, 0.98436053998637674, 0.90181272824011849,
    0.48122082531264176, 0.5212421001557751, 0.079368220910906451, 0.17901178575310495,
    0.90633503897130463, 0.51755552489111611, 0.84856750929086078, 0.2926230005633641,
    0.86574783976645753, 0.28716262585889207, 0.71050309911486709, 0.29839131388736206,
    0.89893554712867429, 0.33822817334560307, 0.089248581415462325, 0.48360680810252221,
    0.79348173577725623, 0.51490551644806182, 0.56980410505329959, 0.90906550241768891,
    0.61404819200596794, 0.75573371282119073, 0.24113665140294771, 0.7283643800112003,
    0.32925486341785359, 0.657173915107691, 0.974590841355081, 0.90862586312561056,
    -1.3458670533525754, -0.39377426955294537, 0.2985265538830264, -1.5717224983648745,
    0.68259253023065147, -0.90763753672091552, 0.95724299686013126, 1.6736523867788877,
    0.6127182707112433, 1.2546185654765121, -1.5928147853664463, 1.330790016828054,
    -1.7816602058023525, 0.58067197975158669, -1.694235993865846, 1.507227517761923,
    1.4312062902657909, 1.8395450620928435, -1.3307361790978467, 0.43993716988078324,
    -0.53519366872415075, -1.9864664628460051, -1.9908411504548753, 0.51905188005790315,
    -1.5349384722421275, 0.66489250985901727, -0.48124409413495473, -1.7269992426263641,
    1.1787061396563363, 1.2407784889875182, 0.004613014031932039, 1.1652561129726515,
    0.99816797161058046, 0.42468589058163753, -0.65758245162424744, -0.59300160143443792,
    -0.50122018114107769, 0.65878797313135884, -1.8528369971184127, 0.65570828575969564,
    0.84089762651120958, -0.1349090010644014, -1.0174096426678982, -0.60313712504287365,
    -0.7201485732361439, -0.18023748092207237, 0.7174923694305857, 1.5253552709385017,
    0.34468403660130242, 1.8265266630620842, -1.3036276031519085, -0.31684037900787043,
};

TEST(CpgBiped14, AGenomeThatLaunchesTheRobotOffItsSupportIsABlowUpWithFitnessZero) {
  auto s = spec(20.0);
  set_param(s, "servo", "PD");
  set_param(s, "support.kind", "TWO_POINT");
  set_param(s, "support.duration", "FIRST_SECONDS");
  set_param(s, "joints.held", "[\"left_hip3\", \"right_hip3\"]");
  set_param(s, "support.seconds", "2");
  set_param(s, "angle_gain", "0.5");
  const auto e = builtin_problems().make(s)->evaluate(genome_of(kLauncher), 1);
  EXPECT_EQ(e.measures.at("blown_up"), 1.0);
  EXPECT_EQ(e.fitness, 0.0);
  EXPECT_NEAR(e.measures.at("time"), 1.17, 0.02);
}

TEST(CpgBiped14, JointOffsetsNeedAngleMode) {
  auto s = spec(1.0);
  set_param(s, "mode", "TORQUE");
  set_param(s, "joint_offsets", "[{ key: \"knee\" value: 0.3 }]");
  expect_refused(s, "problem.cpg_biped14.joint_offsets: target-angle offsets need mode ANGLE");
}

TEST(CpgBiped14, StoppingBringsTheForwardSpeedToZeroAndGoingResumesIt) {
  auto s = method1(20.0);
  set_param(s, "modulation.schedules", "[\"6 stop; 12 go\"]");
  const auto dir = replay_dir("stop_go");
  ASSERT_TRUE(builtin_problems().make(s)->write_replay(genome_of(kMethod1Walker), 1, dir, "best"));
  const auto rows = read_rows(dir / "best_speed.csv");
  ASSERT_EQ(rows.size(), 4000u);
  const double walking = mean_speed(rows, 3.0, 6.0);
  EXPECT_GT(walking, 0.15);
  EXPECT_LT(std::abs(mean_speed(rows, 9.0, 12.0)), 0.02);  // stopped (2.5 s after the ramp)
  EXPECT_GT(mean_speed(rows, 14.0, 17.0), 0.6 * walking);  // going again
  if (!::testing::Test::HasFailure()) std::filesystem::remove_all(dir);
}

TEST(CpgBiped14, SchedulesKeepTheMeanFitnessOverEverySchedule) {
  const auto g = genome_of(kMethod1Walker);
  auto stop_go = method1(14.0);
  set_param(stop_go, "modulation.schedules", "[\"4 stop; 8 go\"]");
  auto plain = method1(14.0);
  set_param(plain, "modulation.schedules", "[\"0 bias=1\"]");
  const auto a = builtin_problems().make(stop_go)->evaluate(g, 1);
  const auto b = builtin_problems().make(plain)->evaluate(g, 1);
  ASSERT_LT(a.measures.at("distance"), b.measures.at("distance") - 0.3);  // the stop cost distance
  auto both = method1(14.0);
  set_param(both, "modulation.schedules", "[\"4 stop; 8 go\", \"0 bias=1\"]");
  const auto e = builtin_problems().make(both)->evaluate(g, 1);
  EXPECT_DOUBLE_EQ(e.fitness, 0.5 * (a.fitness + b.fitness));
  EXPECT_EQ(e.measures.at("distance"), a.measures.at("distance"));  // the first schedule's measures
  EXPECT_EQ(e.measures.at("schedule_worst"), std::min(a.fitness, b.fitness));
  EXPECT_EQ(e.measures.at("schedule_falls"), a.measures.at("fell") + b.measures.at("fell"));
  EXPECT_EQ(a.measures.count("schedule_worst"), 0u);  // one schedule: no extra measures
  set_param(both, "modulation.schedules", "[\"4 stop\", \"1 sprint\"]");
  expect_refused(both, "problem.cpg_biped14.modulation.schedules: event 1 ('1 sprint'): unknown action 'sprint'");
}

// The replay of `walker` in the 24 s schedule "8 stop; 12 go": walking over 3-8 s at more
// than 0.3 m/s, standing still over 9.5-12 s, walking on from 14 s at 90 % of that speed.
void expect_stop_and_go(const algorithms::Problem& problem, const proto::Genome& walker, const std::string& name) {
  const auto dir = replay_dir(name);
  ASSERT_TRUE(problem.write_replay(walker, 1, dir, "best"));
  const auto rows = read_rows(dir / "best_speed.csv");
  ASSERT_EQ(rows.size(), 4800u);
  const double walking = mean_speed(rows, 3.0, 8.0);
  EXPECT_GT(walking, 0.3);
  EXPECT_LT(std::abs(mean_speed(rows, 9.5, 12.0)), 0.01);  // stands still
  EXPECT_GT(mean_speed(rows, 14.0, 24.0), 0.9 * walking);  // walks on
  if (!::testing::Test::HasFailure()) std::filesystem::remove_all(dir);
}

TEST(CpgBiped14, TheStopAndGoWalkerStandsStillAndWalksOnWhereItsSeedFalls) {
  // examples/genomes/cpg_biped14_exact_stop_go.textproto's job: the exact job, 24 s, a stop.
  auto s = exact_job(24);
  set_param(s, "fitness.single_support_target", "0.4");
  set_param(s, "modulation.schedules", "[\"8 stop; 12 go\"]");
  const auto problem = builtin_problems().make(s);
  const auto walker = genome_file("genomes/cpg_biped14_exact_stop_go.textproto");
  const auto e = problem->evaluate(walker, 1);
  EXPECT_NEAR(e.fitness, 3.0606861798514049, 1e-6);
  EXPECT_EQ(e.measures.at("fell"), 0.0);
  EXPECT_GT(e.measures.at("single_support"), 0.4);  // a walk
  EXPECT_GE(e.measures.at("swings"), 55.0);
  const auto seed = problem->evaluate(genome_file("genomes/cpg_biped14_exact_seed2_best.textproto"), 1);
  EXPECT_EQ(seed.measures.at("fell"), 1.0);
  EXPECT_LT(seed.measures.at("time"), 12.0);  // falls in the stop
  expect_stop_and_go(*problem, walker, "stop_go_walker");
}

TEST(CpgBiped14, TheFastWalkersMakeTwentyTwoMetresInFortyAndThirtyFourInSixtySeconds) {
  // examples/genomes/cpg_biped14_exact_fast.textproto: the exact job on 40 s, scored on the mean
  // of a plain walk and one with a stop.
  auto s = walker_job(40);
  set_param(s, "modulation.schedules", "[\"0 bias=1\", \"15 stop; 19 go\"]");
  const auto fast = genome_file("genomes/cpg_biped14_exact_fast.textproto");
  const auto e = builtin_problems().make(s)->evaluate(fast, 1);
  EXPECT_NEAR(e.fitness, 6.0115371277069709, 1e-6);
  EXPECT_EQ(e.measures.at("fell"), 0.0);  // the plain walk's measures
  EXPECT_GT(e.measures.at("distance"), 22.0);
  EXPECT_GT(e.measures.at("single_support"), 0.5);
  EXPECT_LT(e.measures.at("airborne"), 0.05);
  EXPECT_GE(e.measures.at("swings"), 120.0);
  EXPECT_EQ(e.measures.at("schedule_falls"), 1.0);  // the stop-and-go run falls
  // Evolved on from it on 60 s: the longest-lasting walk (467 s of a 20-minute replay).
  auto sixty = walker_job(60);
  const auto longer = builtin_problems().make(sixty)->evaluate(genome_file("genomes/cpg_biped14_exact_60s.textproto"), 1);
  EXPECT_NEAR(longer.fitness, 17.378224214322735, 1e-6);
  EXPECT_EQ(longer.measures.at("fell"), 0.0);
  EXPECT_GT(longer.measures.at("distance"), 34.0);
  EXPECT_GT(longer.measures.at("single_support"), 0.6);
}

TEST(CpgBiped14, TheEnduranceWalkerWalksTwentyMinutesWithoutAFall) {
  // examples/genomes/cpg_biped14_exact_20min.textproto, from
  // examples/cpg_biped14_exact_endurance.textproto (every evaluation 1 200 s): where its seed,
  // the 60 s walker, falls at 467 s, it walks the 20 minutes (about 12 s of CPU).
  auto s = walker_job(1200);
  const auto e = builtin_problems().make(s)->evaluate(genome_file("genomes/cpg_biped14_exact_20min.textproto"), 1);
  EXPECT_NEAR(e.fitness, 359.23011882674632, 1e-6);
  EXPECT_EQ(e.measures.at("fell"), 0.0);
  EXPECT_NEAR(e.measures.at("time"), 1200.0, 1e-6);
  EXPECT_GT(e.measures.at("distance"), 700.0);
  EXPECT_LT(std::abs(e.measures.at("deviation")), 10.0);
  EXPECT_LT(e.measures.at("heading_mean_abs"), 0.1);
  EXPECT_GT(e.measures.at("swings"), 4000.0);
  // It walks: in no 0.5 s window are its joints still while its feet travel.
  EXPECT_EQ(e.measures.at("coast_travel"), 0.0);
}

TEST(CpgBiped14, TheWeldedWorldsWalkerWalksTwentyMinutesWithoutAFall) {
  // examples/genomes/cpg_biped14_welded_20min.textproto: evolved afresh with the locks welded
  // (examples/cpg_biped14_welded.textproto, 20 s; then 40 s and 1 200 s evaluations with a
  // Gaussian creep, cpg_biped14_welded_endurance.textproto), where the exact world's
  // 20-minute walker falls at 7.9 s.
  auto s = walker_job(1200);
  set_param(s, "joints.weld_held", "true");
  const auto e = builtin_problems().make(s)->evaluate(genome_file("genomes/cpg_biped14_welded_20min.textproto"), 1);
  EXPECT_NEAR(e.fitness, 171.21467272090285, 1e-6);
  EXPECT_EQ(e.measures.at("fell"), 0.0);
  EXPECT_NEAR(e.measures.at("time"), 1200.0, 1e-6);
  EXPECT_GT(e.measures.at("distance"), 400.0);
  EXPECT_LT(std::abs(e.measures.at("deviation")), 12.0);
  EXPECT_GT(e.measures.at("single_support"), 0.5);
  const auto old = builtin_problems().make(s)->evaluate(genome_file("genomes/cpg_biped14_exact_20min.textproto"), 1);
  EXPECT_EQ(old.measures.at("fell"), 1.0);
  EXPECT_LT(old.measures.at("time"), 10.0);
}

TEST(CpgBiped14, TheWeldedWorldsStopAndGoWalkerStandsStillAndWalksOn) {
  // examples/genomes/cpg_biped14_welded_stop_go.textproto: the welded 20-minute walker evolved
  // on with the stop in every evaluation (cpg_biped14_welded_endurance.textproto, 24 s,
  // schedule "8 stop; 12 go"), where its seed falls 2.5 s after the go.
  auto s = walker_job(24);
  set_param(s, "joints.weld_held", "true");
  set_param(s, "modulation.schedules", "[\"8 stop; 12 go\"]");
  const auto problem = builtin_problems().make(s);
  const auto walker = genome_file("genomes/cpg_biped14_welded_stop_go.textproto");
  const auto e = problem->evaluate(walker, 1);
  EXPECT_NEAR(e.fitness, 2.4279331951462733, 1e-6);
  EXPECT_EQ(e.measures.at("fell"), 0.0);
  EXPECT_GT(e.measures.at("single_support"), 0.4);  // a walk
  const auto seed = problem->evaluate(genome_file("genomes/cpg_biped14_welded_20min.textproto"), 1);
  EXPECT_EQ(seed.measures.at("fell"), 1.0);
  EXPECT_LT(seed.measures.at("time"), 16.0);
  expect_stop_and_go(*problem, walker, "welded_stop_go_walker");
}

TEST(CpgBiped14, TheWeldedWorldsSlowWalkerSwitchesToTheTwentyMinuteWalker) {
  // examples/genomes/cpg_biped14_welded_switch_slow.textproto: seed 3's welded 20-minute walker
  // (0.09 m/s) evolved on with a switch at 10 s to seed 2's (the bias lowered to 0.8 and
  // ramped back over 2 s) in every evaluation (cpg_biped14_welded_endurance.textproto, 24 s).
  auto s = walker_job(24);
  set_param(s, "joints.weld_held", "true");
  set_param(s, "modulation.schedules", "[\"10 switch\"]");
  set_param(s, "modulation.switch_genome", "\"" + std::string(find_data_file("genomes/cpg_biped14_welded_20min.textproto", "genome file")) + "\"");
  set_param(s, "modulation.switch_bias", "0.8");
  const auto slow = genome_file("genomes/cpg_biped14_welded_switch_slow.textproto");
  EXPECT_NEAR(builtin_problems().make(s)->evaluate(slow, 1).fitness, 2.7355842411181466, 1e-6);
  set_param(s, "max_time", "40");
  const auto dir = replay_dir("welded_switch_walker");
  ASSERT_TRUE(builtin_problems().make(s)->write_replay(slow, 1, dir, "best"));
  const auto rows = read_rows(dir / "best_speed.csv");
  ASSERT_EQ(rows.size(), 8000u);
  const double before = mean_speed(rows, 3.0, 10.0);
  const double after = mean_speed(rows, 13.0, 40.0);
  EXPECT_LT(before, 0.15);
  EXPECT_GT(after, 0.3);
  EXPECT_EQ(rows[2010][5], 1.0);           // the network column, just after 10 s
  EXPECT_NEAR(rows.back()[0], 40.0, 0.01);  // no fall
  if (!::testing::Test::HasFailure()) std::filesystem::remove_all(dir);
}

TEST(CpgBiped14, TheBiasSetsTheWalkersSpeedAtRunTime) {
  // examples/genomes/cpg_biped14_exact_bias_speed.textproto: evolved on the mean of four walks.
  auto s = walker_job(40);
  set_param(s, "modulation.schedules", "[\"0 bias=1\", \"0 bias=0.9\", \"0 bias=1.1\", \"0 time=1.1\"]");
  const auto walker = genome_file("genomes/cpg_biped14_exact_bias_speed.textproto");
  const auto e = builtin_problems().make(s)->evaluate(walker, 1);
  EXPECT_NEAR(e.fitness, 5.9509741488053143, 1e-6);
  EXPECT_EQ(e.measures.at("schedule_falls"), 1.0);  // the time-constant walk falls
  // Slowed at 15 s and brought back at 30 s, then sped up from 15 s, without a fall.
  clear_param(s, "modulation.schedules");
  set_param(s, "max_time", "45");
  const auto dir = replay_dir("bias_speed");
  set_param(s, "modulation.schedules", "[\"15 bias=0.8; 30 bias=1\"]");
  ASSERT_TRUE(builtin_problems().make(s)->write_replay(walker, 1, dir, "slow"));
  set_param(s, "modulation.schedules", "[\"15 bias=1.1\"]");
  ASSERT_TRUE(builtin_problems().make(s)->write_replay(walker, 1, dir, "fast"));
  const auto slow = read_rows(dir / "slow_speed.csv");
  const auto fast = read_rows(dir / "fast_speed.csv");
  ASSERT_EQ(slow.size(), 9000u);  // no fall
  ASSERT_EQ(fast.size(), 9000u);
  const double normal = mean_speed(slow, 5.0, 15.0);
  EXPECT_GT(normal, 0.4);
  EXPECT_LT(mean_speed(slow, 20.0, 30.0), 0.7 * normal);
  EXPECT_GT(mean_speed(slow, 35.0, 45.0), 0.9 * normal);
  EXPECT_GT(mean_speed(fast, 20.0, 45.0), 1.3 * normal);
  if (!::testing::Test::HasFailure()) std::filesystem::remove_all(dir);
}

TEST(CpgBiped14, ASlowWalkerSwitchesToAFastNetworkAndWalksOnWithoutAFall) {
  // examples/genomes/cpg_biped14_exact_switch_slow.textproto's job: the exact job, 24 s, a switch
  // at 10 s to the stop-and-go walker with the bias lowered to 0.8 and ramped back over 2 s.
  auto s = exact_job(24);
  set_param(s, "fitness.single_support_target", "0.4");
  set_param(s, "modulation.schedules", "[\"10 switch\"]");
  set_param(s, "modulation.switch_genome", "\"" + std::string(find_data_file("genomes/cpg_biped14_exact_stop_go.textproto", "genome file")) + "\"");
  const auto slow = genome_file("genomes/cpg_biped14_exact_switch_slow.textproto");
  const auto e = builtin_problems().make(s)->evaluate(slow, 1);
  EXPECT_NEAR(e.fitness, 2.9356130101616071, 1e-6);
  EXPECT_EQ(e.measures.at("fell"), 0.0);
  EXPECT_GT(e.measures.at("single_support"), 0.4);
  // Switched at other times it walks 40 s too, three times as fast after the switch.
  set_param(s, "max_time", "40");
  for (const double at : {8.0, 15.0}) {
    set_param(s, "modulation.schedules", "[\"" + std::to_string(at) + " switch" + "\"]");
    const auto dir = replay_dir("switch_walker");
    ASSERT_TRUE(builtin_problems().make(s)->write_replay(slow, 1, dir, "best"));
    const auto rows = read_rows(dir / "best_speed.csv");
    ASSERT_EQ(rows.size(), 8000u);
    const double before = mean_speed(rows, 3.0, at);
    const double after = mean_speed(rows, at + 3.0, 40.0);
    EXPECT_LT(before, 0.15) << at;
    EXPECT_GT(after, 0.2) << at;
    EXPECT_GT(after, 1.8 * before) << at;
    EXPECT_EQ(rows[static_cast<std::size_t>(at / 0.005) + 10][5], 1.0) << at;  // the network column
    EXPECT_NEAR(rows.back()[0], 40.0, 0.01) << at;                               // no fall
    if (!::testing::Test::HasFailure()) std::filesystem::remove_all(dir);
  }
}

TEST(CpgBiped14, HeadingIsTheTurnOfThePelvisAboutTheVertical) {
  // Without its CPGs' output (bias 0) the walker stands and keeps facing forward.
  const auto walker = genome_file("genomes/cpg_biped14_exact_stop_go.textproto");
  auto s = exact_job(4);
  set_param(s, "modulation.bias_scale", "0");
  const auto held = builtin_problems().make(s)->evaluate(walker, 1);
  ASSERT_EQ(held.measures.at("fell"), 0.0);
  EXPECT_LT(std::abs(held.measures.at("distance")), 0.05);
  EXPECT_LT(std::abs(held.measures.at("heading")), 0.01);
  // Walking, it wanders: by 140 s it has turned round and walks back (docs/papers/cpg.md).
  s = exact_job(140);
  const auto long_walk = builtin_problems().make(s)->evaluate(walker, 1);
  EXPECT_GT(std::abs(long_walk.measures.at("heading")), 2.5);
  EXPECT_EQ(long_walk.measures.at("fell"), 0.0);
  set_param(s, "max_time", "24");
  const auto walk = builtin_problems().make(s)->evaluate(walker, 1);
  EXPECT_LT(std::abs(walk.measures.at("heading")), 0.6);
  EXPECT_GT(walk.measures.at("heading_mean_abs"), 0.05);
  // heading_penalty k takes k times the mean |heading| off F.
  set_param(s, "fitness.heading_penalty", "2");
  const auto penalised = builtin_problems().make(s)->evaluate(walker, 1);
  EXPECT_NEAR(penalised.fitness, walk.fitness - 2 * walk.measures.at("heading_mean_abs"), 1e-9);
  EXPECT_EQ(penalised.measures.at("distance"), walk.measures.at("distance"));
}

TEST(CpgBiped14, ASmallPushSwaysTheStandingRobotAndAHardOneThrowsItOverTheWayItWasPushed) {
  // The stop-and-go walker without its CPGs' output (bias 0) stands; pushes on the torso.
  const auto walker = genome_file("genomes/cpg_biped14_exact_stop_go.textproto");
  auto s = exact_job(4);
  set_param(s, "modulation.bias_scale", "0");
  auto with = [&](const std::string& schedule) {
    auto pushed = s;
    set_param(pushed, "modulation.schedules", "[\"" + schedule + "\"]");
    return builtin_problems().make(pushed)->evaluate(walker, 1);
  };
  const auto still = builtin_problems().make(s)->evaluate(walker, 1);
  const auto nothing = with("2 push=0,0,0.5");
  EXPECT_EQ(nothing.fitness, still.fitness);
  EXPECT_EQ(nothing.measures.at("distance"), still.measures.at("distance"));
  // 5 N for 0.2 s (1 N s on 7 kg) either way: it sways and comes back to within 1 cm.
  for (const char* schedule : {"2 push=5,0,0.2", "2 push=-5,0,0.2", "2 push=0,5,0.2", "2 push=0,-5,0.2"}) {
    const auto e = with(schedule);
    EXPECT_EQ(e.measures.at("fell"), 0.0) << schedule;
    EXPECT_NE(e.measures.at("distance"), still.measures.at("distance")) << schedule;
    EXPECT_LT(std::abs(e.measures.at("distance")) + std::abs(e.measures.at("deviation")), 0.01) << schedule;
  }
  // 30 N sideways or 100 N ahead throws it over, the way it was pushed.
  const auto left = with("2 push=0,30,0.2");
  const auto right = with("2 push=0,-30,0.2");
  const auto ahead = with("2 push=100,0,0.3");
  for (const auto& e : {left, right, ahead}) EXPECT_EQ(e.measures.at("fell"), 1.0);
  EXPECT_GT(left.measures.at("deviation"), 0.3);
  EXPECT_LT(right.measures.at("deviation"), -0.3);
  EXPECT_GT(ahead.measures.at("distance"), 0.3);
}

TEST(CpgBiped14, RandomPushesFollowTheTaskSeedAndComeAfterTheSupport) {
  // The stand of the test above, 8 s, three 30 N pushes of 0.2 s (each enough to throw it).
  const auto walker = genome_file("genomes/cpg_biped14_exact_stop_go.textproto");
  auto s = exact_job(8);
  set_param(s, "modulation.bias_scale", "0");
  set_param(s, "random_pushes.count", "3");
  set_param(s, "random_pushes.force", "30");
  set_param(s, "random_pushes.seconds", "0.2");
  const auto problem = builtin_problems().make(s);
  EXPECT_FALSE(problem->seed_independent());
  std::vector<double> fall_times;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const auto e = problem->evaluate(walker, seed);
    EXPECT_EQ(e.measures.at("fell"), 1.0) << seed;
    // Not before 2 s (the support's first second and one more) and a push's fall takes time.
    EXPECT_GT(e.measures.at("time"), 2.2) << seed;
    EXPECT_EQ(problem->evaluate(walker, seed).fitness, e.fitness);
    fall_times.push_back(e.measures.at("time"));
  }
  std::sort(fall_times.begin(), fall_times.end());
  EXPECT_GT(fall_times.back() - fall_times.front(), 0.5);  // the pushes came at other times
  // Pushes of 0 N change nothing.
  set_param(s, "random_pushes.force", "0");
  clear_param(s, "modulation.bias_scale");
  auto plain = s;
  clear_param(plain, "random_pushes.count");
  EXPECT_EQ(builtin_problems().make(s)->evaluate(walker, 3).fitness,
            builtin_problems().make(plain)->evaluate(walker, 3).fitness);
}

TEST(CpgBiped14, TrialsKeepTheMeanOfWalksWithTheirOwnSeeds) {
  // The 60 s walker on 25 s with two random 5 N pushes: F of trials 3 is the mean of the three
  // walks of seeds trial_seed(seed, k).
  auto s = exact_job(25);
  set_param(s, "random_pushes.count", "2");
  set_param(s, "random_pushes.force", "5");
  const auto walker = genome_file("genomes/cpg_biped14_exact_60s.textproto");
  const auto single = builtin_problems().make(s);
  double sum = 0.0, lo = 1e9, hi = -1e9;
  for (int k = 0; k < 3; ++k) {
    const double f = single->evaluate(walker, detail::trial_seed(11, k)).fitness;
    sum += f;
    lo = std::min(lo, f);
    hi = std::max(hi, f);
  }
  EXPECT_GT(hi - lo, 1e-6);  // the walks differ
  set_param(s, "trials", "3");
  const auto e = builtin_problems().make(s)->evaluate(walker, 11);
  EXPECT_NEAR(e.fitness, sum / 3, 1e-12);
  EXPECT_EQ(e.measures.at("walks"), 3.0);
  EXPECT_NEAR(e.measures.at("schedule_worst"), lo, 1e-12);
  // push_seed: every genome and task seed meets the same pushes (trial k's drawn from
  // trial_seed(push_seed, k)), and the problem is seed-independent again.
  set_param(s, "random_pushes.seed", "5");
  const auto common = builtin_problems().make(s);
  EXPECT_TRUE(common->seed_independent());
  const auto c1 = common->evaluate(walker, 1);
  EXPECT_EQ(common->evaluate(walker, 2).fitness, c1.fitness);
  set_param(s, "trials", "1");
  const auto first_trial = builtin_problems().make(s)->evaluate(walker, 9);
  EXPECT_EQ(first_trial.measures.at("distance"), c1.measures.at("distance"));  // trial 0's walk
  EXPECT_NE(first_trial.fitness, c1.fitness);  // the other trials met other pushes
  set_param(s, "trials", "3");
  clear_param(s, "random_pushes.seed");
  // With two schedules each trial walks both: 4 walks.
  set_param(s, "trials", "2");
  set_param(s, "modulation.schedules", "[\"0 bias=1\", \"10 push=0,3\"]");
  EXPECT_EQ(builtin_problems().make(s)->evaluate(walker, 11).measures.at("walks"), 4.0);
}

TEST(CpgBiped14, TheSixtySecondWalkerFallsFromASmallSidewaysPush) {
  // docs/papers/cpg.md: the walkers evolved without pushes are fragile; 5 N for 0.1 s to the
  // right at 20 s (0.5 N s, 7 cm/s on 7 kg) fells the 60 s walker within 2 s.
  auto s = walker_job(40);
  const auto walker = genome_file("genomes/cpg_biped14_exact_60s.textproto");
  const auto undisturbed = builtin_problems().make(s)->evaluate(walker, 1);
  EXPECT_EQ(undisturbed.measures.at("fell"), 0.0);
  set_param(s, "modulation.schedules", "[\"20 push=0,-5\"]");
  const auto pushed = builtin_problems().make(s)->evaluate(walker, 1);
  EXPECT_EQ(pushed.measures.at("fell"), 1.0);
  EXPECT_LT(pushed.measures.at("time"), 22.0);
}

TEST(CpgBiped14, TheSteeringReflexTurnsTheRobotBackAndNeedsTheHipsYawFree) {
  const auto walker = genome_file("genomes/cpg_biped14_exact_fast.textproto");
  auto s = exact_job(12);
  set_param(s, "joints.held", "[\"left_hip.2\", \"right_hip.2\", \"left_ankle.1\", \"left_ankle.2\", \"right_ankle.1\", \"right_ankle.2\"]");
  set_param(s, "joint_gains", "[{ key: \"hip3\" value: 0 }]");
  auto steered = s;
  set_param(steered, "steer_gain", "1");
  // Standing (bias 0) the robot faces forward within 2e-4 rad: the reflex changes next to
  // nothing, and turns the robot back, not further.
  auto stand = s, stand_steered = steered;
  set_param(stand, "modulation.bias_scale", "0");
  set_param(stand_steered, "modulation.bias_scale", "0");
  const auto a = builtin_problems().make(stand)->evaluate(walker, 1);
  const auto b = builtin_problems().make(stand_steered)->evaluate(walker, 1);
  ASSERT_LT(std::abs(a.measures.at("heading")), 1e-3);
  EXPECT_NEAR(b.fitness, a.fitness, 1e-3);
  EXPECT_LT(std::abs(b.measures.at("heading")), 0.75 * std::abs(a.measures.at("heading")));
  // Walking, the pelvis's heading wanders and the reflex changes the walk.
  const auto free_walk = builtin_problems().make(s)->evaluate(walker, 1);
  const auto steered_walk = builtin_problems().make(steered)->evaluate(walker, 1);
  ASSERT_GT(free_walk.measures.at("heading_mean_abs"), 0.05);
  EXPECT_NE(steered_walk.measures.at("distance"), free_walk.measures.at("distance"));
  // It needs angle mode and both hips' yaw free.
  set_param(steered, "joints.held", "[\"left_hip3\"]");
  expect_refused(steered, "problem.cpg_biped14.steer_gain: the steering reflex moves left_hip3, which joints.held holds");
  auto torque = spec(1.0);
  set_param(torque, "mode", "TORQUE");
  set_param(torque, "steer_gain", "1");
  expect_refused(torque, "steering reflex needs mode ANGLE");
}

TEST(CpgBiped14, TimeConstantScalingAtRunTimeSlowsTheJointOscillation) {
  auto s = supported(12.0);
  set_param(s, "modulation.schedules", "[\"6 time=1.5\"]");
  const auto dir = replay_dir("time");
  ASSERT_TRUE(builtin_problems().make(s)->write_replay(genome_of(unconnected()), 1, dir, "best"));
  const auto rows = read_rows(dir / "best_joints.csv");
  ASSERT_EQ(rows.size(), 2400u);
  const double before = mean_period(rows, 4, 2.0, 6.0);  // left ankle (the hip touches down noisily)
  const double after = mean_period(rows, 4, 7.5, 12.0);
  EXPECT_NEAR(before, 0.563, 0.05);  // the paper's half-centre period
  EXPECT_NEAR(after / before, 1.5, 0.1);
  const auto speed = read_rows(dir / "best_speed.csv");
  EXPECT_EQ(speed[1000][4], 1.0);  // time_scale column, t = 5 s
  EXPECT_EQ(speed[1300][4], 1.5);  // t = 6.5 s
  if (!::testing::Test::HasFailure()) std::filesystem::remove_all(dir);
}

TEST(CpgBiped14, SwitchingNetworksLowersTheBiasAndRampsItBackWhileTheJointsChangeTheirRhythm) {
  const auto dir = replay_dir("switch");
  std::filesystem::create_directories(dir);
  // The network switched to: the same unconnected CPGs, but every hip1 output fed to the
  // knee with weight 2 (connection group 2), which changes the knee's rhythm.
  std::vector<double> other = unconnected();
  for (int c = 8; c < 12; ++c) {
    other[static_cast<std::size_t>(c)] = 1.0;
    other[static_cast<std::size_t>(cpg::kPaper6Connections + c)] = (c % 2 == 0) ? 1.0 : -1.0;
  }
  {
    std::ofstream out(dir / "other.textproto");
    out << "real { values: [";
    for (std::size_t i = 0; i < other.size(); ++i) out << (i ? ", " : "") << other[i];
    out << "] }\n";
  }
  auto s = supported(10.0);
  set_param(s, "modulation.schedules", "[\"4 switch\"]");
  set_param(s, "modulation.switch_genome", "\"" + std::string((dir / "other.textproto").string()) + "\"");
  set_param(s, "modulation.switch_bias", "0.5");
  set_param(s, "modulation.switch_ramp", "2");
  ASSERT_TRUE(builtin_problems().make(s)->write_replay(genome_of(unconnected()), 1, dir, "switched"));
  auto plain = supported(10.0);
  ASSERT_TRUE(builtin_problems().make(plain)->write_replay(genome_of(unconnected()), 1, dir, "plain"));
  const auto switched = read_rows(dir / "switched_speed.csv");
  const auto joints = read_rows(dir / "switched_joints.csv");
  const auto unswitched = read_rows(dir / "plain_joints.csv");
  ASSERT_EQ(switched.size(), 2000u);
  ASSERT_EQ(joints.size(), 2000u);
  ASSERT_EQ(unswitched.size(), 2000u);
  EXPECT_EQ(switched[799][5], 0.0);          // network column: before t = 4 s
  EXPECT_EQ(switched[800][5], 1.0);          // after
  EXPECT_DOUBLE_EQ(switched[800][3], 0.5);   // bias lowered at the switch
  EXPECT_NEAR(switched[1000][3], 0.75, 1e-9);  // half-way back at 5 s
  EXPECT_DOUBLE_EQ(switched[1400][3], 1.0);  // back at 7 s
  // Identical before the switch, a different knee rhythm after it.
  EXPECT_EQ(joints[700][2], unswitched[700][2]);
  double difference = 0.0;
  for (std::size_t i = 1600; i < 2000; ++i) difference = std::max(difference, std::abs(joints[i][2] - unswitched[i][2]));
  EXPECT_GT(difference, 0.1);
  std::ifstream svg(dir / "switched_speed.svg");
  std::stringstream text;
  text << svg.rdbuf();
  EXPECT_NE(text.str().find(">switch</text>"), std::string::npos);
  if (!::testing::Test::HasFailure()) std::filesystem::remove_all(dir);
}

TEST(CpgBiped14, ScheduleErrorsNameTheOption) {
  auto s = spec(1.0);
  set_param(s, "modulation.schedules", "[\"2 switch\"]");
  expect_refused(s, "problem.cpg_biped14.modulation.schedules: 'switch' needs modulation.switch_genome");
  set_param(s, "modulation.switch_genome", "\"/nonexistent/genome.textproto\"");
  expect_refused(s, "problem.cpg_biped14.modulation.switch_genome: cannot read '/nonexistent/genome.textproto'");
  auto t = spec(1.0);
  set_param(t, "modulation.schedules", "[\"1 sprint\"]");
  expect_refused(t, "problem.cpg_biped14.modulation.schedules: event 1 ('1 sprint'): unknown action 'sprint'");
}

TEST(CpgBiped14, TorqueModeMovesTheJointsOtherwiseThanTheServos) {
  auto s = supported(6.0);
  set_param(s, "mode", "TORQUE");
  set_param(s, "joints.held", "[\"left_hip.2\", \"right_hip.2\"]");
  const auto problem = builtin_problems().make(s);
  const auto a = problem->evaluate(genome_of(unconnected()), 1);
  const auto b = problem->evaluate(genome_of(unconnected()), 1);
  EXPECT_EQ(a.fitness, b.fitness);
  EXPECT_EQ(a.measures.at("blown_up"), 0.0);
  const auto dir = replay_dir("torque");
  ASSERT_TRUE(problem->write_replay(genome_of(unconnected()), 1, dir, "torque"));
  auto angle = supported(6.0);
  set_param(angle, "joints.held", "[\"left_hip.2\", \"right_hip.2\"]");
  ASSERT_TRUE(builtin_problems().make(angle)->write_replay(genome_of(unconnected()), 1, dir, "angle"));
  const auto torque_rows = read_rows(dir / "torque_joints.csv");
  const auto angle_rows = read_rows(dir / "angle_joints.csv");
  EXPECT_GT(knee_swing(torque_rows, 3.0, 6.0), 0.1);  // the torques move the knee
  double difference = 0.0;
  for (std::size_t i = 0; i < torque_rows.size(); ++i) {
    difference = std::max(difference, std::abs(torque_rows[i][2] - angle_rows[i][2]));
  }
  EXPECT_GT(difference, 0.05);  // not the servo's trajectory
  // The old form is refused, naming the typed field.
  proto::ProblemSpec old_form;
  old_form.set_name("cpg.biped14");
  (*old_form.mutable_options())["mode"] = "torque";
  EXPECT_THAT([&] { builtin_problems().make(old_form); },
              ::testing::ThrowsMessage<InvalidInput>(
                  ::testing::HasSubstr("this one is now problem.cpg_biped14.mode")));
  if (!::testing::Test::HasFailure()) std::filesystem::remove_all(dir);
}

TEST(CpgBiped14, RandomInitialCpgStatesFollowTheTaskSeed) {
  auto s = method1(4.0);
  set_param(s, "initial_state_noise", "0.3");
  const auto noisy = builtin_problems().make(s);
  const auto fixed = builtin_problems().make(method1(4.0));
  const auto g = genome_of(kMethod1Walker);
  EXPECT_EQ(fixed->evaluate(g, 1).fitness, fixed->evaluate(g, 2).fitness);  // seed unused
  const double a = noisy->evaluate(g, 1).fitness;
  EXPECT_EQ(noisy->evaluate(g, 1).fitness, a);  // same seed, same start
  EXPECT_NE(noisy->evaluate(g, 2).fitness, a);
  EXPECT_NE(fixed->evaluate(g, 1).fitness, a);
}

TEST(CpgBiped14, BadGenomesAndOptionsAreInvalidInput) {
  const auto problem = builtin_problems().make(spec(1.0));
  auto g = random_genes(1);
  g.pop_back();
  EXPECT_THROW(problem->evaluate(genome_of(g), 1), InvalidInput);
  g = random_genes(1);
  g[40] = 7.0;  // a weight beyond ±2
  EXPECT_THROW(problem->evaluate(genome_of(g), 1), InvalidInput);
  auto s = spec(1.0);
  set_param(s, "joints.held", "[\"left_hip.2\", \"left_elbow\"]");
  EXPECT_THROW(builtin_problems().make(s), InvalidInput);
  expect_refused(s, "problem.cpg_biped14.joints.held: the model has no joint or DOF \"left_elbow\"");
}

}  // namespace
}  // namespace evo::sim
