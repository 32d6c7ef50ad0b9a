#pragma once
// cpg.biped14's test helpers: spec builders, replay readers and the pinned Method 1 walker.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "algorithms/contracts.hpp"
#include "algorithms/cpg/paper6_network.hpp"
#include "proto/evo.pb.h"
#include "sim/problems/builtin.hpp"
#include "tests/sim/problems/typed_spec.hpp"

namespace evo::sim {
namespace {

namespace cpg = algorithms::cpg;

inline proto::ProblemSpec spec(double duration) {
  proto::ProblemSpec s;
  s.set_name("cpg.biped14");
  set_param(s, "max_time", duration);
  return s;
}

// make(s) refuses the spec with an InvalidInput whose message contains `message`.
inline void expect_refused(const proto::ProblemSpec& s, const std::string& message) {
  EXPECT_THAT([&] { builtin_problems().make(s); },
              ::testing::ThrowsMessage<InvalidInput>(::testing::HasSubstr(message)));
}

inline proto::Genome genome_of(const std::vector<double>& genes) {
  proto::Genome g;
  for (const double v : genes) g.mutable_real()->add_values(v);
  return g;
}

// The left knee angle's swing over [from, to) s in a replay's _joints.csv: the range from its
// 5th to its 95th percentile (a few steps of solver jitter are not a swing).
inline double knee_swing(const std::vector<std::vector<double>>& rows, double from, double to) {
  std::vector<double> knee;
  for (const auto& r : rows) {
    if (r[0] >= from && r[0] < to) knee.push_back(r[2]);
  }
  if (knee.empty()) return 0.0;
  std::sort(knee.begin(), knee.end());
  const auto at = [&](double q) { return knee[static_cast<std::size_t>(q * static_cast<double>(knee.size() - 1))]; };
  return at(0.95) - at(0.05);
}

// Rows of a replay CSV (header skipped).
inline std::vector<std::vector<double>> read_rows(const std::filesystem::path& path) {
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

// The four-point support (0.02 m, 2 m) holds the robot up whatever the network does.
// The support-held and Method 1 tests run in the world the Method 1 walker was evolved in
// (physics "reference"): the walkers and the unconnected network on the low support are
// chaotic, and in the faster default world they fall at other times (docs/benchmarks.md).
inline proto::ProblemSpec supported(double duration) {
  auto s = spec(duration);
  set_param(s, "physics.iterations", 20); set_param(s, "physics.joint_cfm", 1e-10); set_param(s, "servos.stop_margin", 0.0);
  set_param(s, "support.kind", "FOUR_POINT");
  set_param(s, "support.height", "0.02");
  set_param(s, "feedback", "false");
  return s;
}

inline std::vector<double> unconnected() {
  std::vector<double> g = cpg::Paper6Network::lower();
  for (int c = 0; c < cpg::kPaper6Connections; ++c) g[static_cast<std::size_t>(c)] = 0.0;
  return g;
}

inline std::filesystem::path replay_dir(const std::string& name) {
  return std::filesystem::temp_directory_path() / ("cpg_biped14_" + name + "_" + std::to_string(::getpid()));
}

// The best of a 3 000-evaluation Method 1 run (examples/cpg/genomes/method1_best.textproto):
// on the four-point support (0.1 m, 1 m), no feedback, it shuffles forward at about 0.25 m/s.
inline const std::vector<double> kMethod1Walker = {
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

inline proto::ProblemSpec method1(double duration) {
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
inline double mean_speed(const std::vector<std::vector<double>>& rows, double from, double to) {
  double x0 = 0.0, x1 = 0.0;
  for (const auto& r : rows) {
    if (r[0] <= from) x0 = r[1];
    if (r[0] <= to) x1 = r[1];
  }
  return (x1 - x0) / (to - from);
}

// Method 3 phase 2 (examples/cpg/method3_phase2.textproto): its file's problem, in the
// world its shipped walker was evolved in: servo set points allowed on the stops.
inline proto::ProblemSpec method3_phase2() {
  auto s = spec(40.0);
  set_param(s, "servos.stop_margin", "0");
  set_param(s, "support.kind", "TWO_POINT");
  set_param(s, "support.duration", "FIRST_SECONDS");
  set_param(s, "joints.held", "[\"left_hip3\", \"right_hip3\"]");
  set_param(s, "joint_gains", "[{ key: \"hip2\" value: 0.25 }, { key: \"ankle\" value: 0.25 }, { key: \"foot\" value: 0.25 }]");
  set_param(s, "angle_gain", "0.5");
  return s;
}

// Method 3's phase 1 set-up with PD servos and fall shaping (the PD shuffle's run).
inline proto::ProblemSpec method3_phase1_pd() {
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

// examples/cpg/pd_exact.textproto's problem: Method 3 phase 1, PD k_d 0.3, the exact
// solver, step fitness.
inline proto::ProblemSpec exact_job(double seconds) {
  auto s = method3_phase1_pd();
  set_param(s, "max_time", seconds);
  set_param(s, "physics.stepper", "EXACT");
  set_param(s, "pd.damping", "0.3");
  set_param(s, "fitness.step_fitness", "1");
  return s;
}

// The runs that evolved the walkers on from seed 2's: exact_job with single_support_target 0.4
// and heading_penalty 2 (examples/cpg/pd_exact_endurance.textproto's fitness).
inline proto::ProblemSpec walker_job(double seconds) {
  auto s = exact_job(seconds);
  set_param(s, "fitness.single_support_target", "0.4");
  set_param(s, "fitness.heading_penalty", "2");
  return s;
}

}  // namespace
}  // namespace evo::sim
