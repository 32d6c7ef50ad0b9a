// Paper VI's CPG network: the fixed half-centres (knees and waist1 at double frequency),
// mirror symmetry of the 32 connections, and the feedback network gated by foot contact.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "algorithms/cpg/analysis.hpp"
#include "algorithms/cpg/paper6_network.hpp"
#include "algorithms/rng.hpp"

namespace evo::algorithms::cpg {
namespace {

std::vector<double> random_genes(std::uint64_t seed) {
  Rng rng(seed);
  const auto lo = Paper6Network::lower();
  const auto hi = Paper6Network::upper();
  std::vector<double> g(lo.size());
  for (std::size_t i = 0; i < g.size(); ++i) g[i] = lo[i] + (hi[i] - lo[i]) * rng.uniform01();
  return g;
}

std::vector<double> no_connections() {
  std::vector<double> g = Paper6Network::lower();
  for (int c = 0; c < kPaper6Connections; ++c) g[static_cast<std::size_t>(c)] = 0.0;
  return g;
}

TEST(Paper6Network, KneesAndSagittalWaistOscillateAtDoubleFrequency) {
  const Paper6Network net(no_connections(), false);
  Rk4Integrator rk4(net.network(), 0.001);
  std::vector<double> hip, knee, waist1, waist2;
  for (int i = 0; i < 20000; ++i) {
    ASSERT_TRUE(rk4.step());
    hip.push_back(Paper6Network::joint_output(rk4, kLeftHip1));
    knee.push_back(Paper6Network::joint_output(rk4, kLeftKnee));
    waist1.push_back(Paper6Network::joint_output(rk4, kWaist1));
    waist2.push_back(Paper6Network::joint_output(rk4, kWaist2));
  }
  const double hip_period = mean_period(hip, 0.001, 10000);
  EXPECT_NEAR(hip_period, 0.563, 0.01);
  EXPECT_NEAR(mean_period(knee, 0.001, 10000), hip_period / 2, 0.005);
  EXPECT_NEAR(mean_period(waist1, 0.001, 10000), hip_period / 2, 0.005);
  EXPECT_NEAR(mean_period(waist2, 0.001, 10000), hip_period, 0.01);
}

TEST(Paper6Network, TheRightSideMirrorsTheLeft) {
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const auto genes = random_genes(seed);
    const Paper6Network net(genes, true);
    int present = 0;
    for (int c = 0; c < kPaper6Connections; ++c) present += genes[static_cast<std::size_t>(c)] >= 0.5 ? 1 : 0;
    // Left side: hip1 -> hip2, hip3, knee, ankle, foot; the mirrored right side has the same weights.
    int nonzero = 0;
    for (int k = 1; k <= 5; ++k) {
      for (int a = 0; a < 2; ++a) {
        for (int b = 0; b < 2; ++b) {
          const double left = net.weight(2 * (kLeftHip1 + k) + b, 2 * kLeftHip1 + a);
          const double right = net.weight(2 * (kRightHip1 + k) + b, 2 * kRightHip1 + a);
          EXPECT_EQ(left, right);
          nonzero += left != 0.0 ? 1 : 0;
        }
      }
    }
    for (int a = 0; a < 2; ++a) {
      for (int b = 0; b < 2; ++b) {
        // Hip to contralateral hip, and to the sagittal waist: the same both ways.
        EXPECT_EQ(net.weight(2 * kRightHip1 + b, 2 * kLeftHip1 + a), net.weight(2 * kLeftHip1 + b, 2 * kRightHip1 + a));
        EXPECT_EQ(net.weight(2 * kWaist1 + b, 2 * kLeftHip1 + a), net.weight(2 * kWaist1 + b, 2 * kRightHip1 + a));
        // To the frontal waist the right side's target neurons are swapped.
        EXPECT_EQ(net.weight(2 * kWaist2 + b, 2 * kLeftHip1 + a), net.weight(2 * kWaist2 + (1 - b), 2 * kRightHip1 + a));
        nonzero += net.weight(2 * kRightHip1 + b, 2 * kLeftHip1 + a) != 0.0 ? 1 : 0;
        nonzero += net.weight(2 * kWaist1 + b, 2 * kLeftHip1 + a) != 0.0 ? 1 : 0;
        nonzero += net.weight(2 * kWaist2 + b, 2 * kLeftHip1 + a) != 0.0 ? 1 : 0;
      }
    }
    EXPECT_EQ(nonzero, present) << seed;  // each present gene is one (mirrored) connection
    // Nothing else feeds the hips: hip1 receives only from the contralateral hip1 (and itself).
    for (int from = 0; from < 28; ++from) {
      if (from / 2 == kLeftHip1 || from / 2 == kRightHip1) continue;
      EXPECT_EQ(net.weight(2 * kLeftHip1, from), 0.0);
      EXPECT_EQ(net.weight(2 * kRightHip1 + 1, from), 0.0);
    }
  }
}

TEST(Paper6Network, FeedbackIsGatedByFootContact) {
  auto genes = no_connections();
  const std::size_t f = 2 * kPaper6Connections;
  for (int i = 0; i < 16; ++i) genes[f + static_cast<std::size_t>(i)] = 0.1 * (i + 1);  // w1f=0.1, w1e=0.2, ...
  genes[f + 16] = 0.5;   // c1
  genes[f + 17] = -1.0;  // c2
  genes[f + 18] = 1.5;   // c3
  genes[f + 19] = 0.25;  // c4
  const Paper6Network net(genes, true);
  Paper6Sensors s;
  s.torso = 0.1;
  s.thigh = {0.3, -0.2};
  s.shank = {0.05, -0.1};
  s.hip3 = {0.02, -0.04};
  std::vector<double> f_on(28), f_off(28);
  s.contact = {true, false};  // left stance, right swing
  net.feedback(s, f_on.data());
  // hip2,l = e_l [w4 θl,u]: on with the left foot down; ankle_l likewise (w7).
  EXPECT_NEAR(f_on[2 * kLeftHip2], 0.7 * 0.3, 1e-12);      // w4f
  EXPECT_NEAR(f_on[2 * kLeftHip2 + 1], 0.8 * 0.3, 1e-12);  // w4e
  EXPECT_NEAR(f_on[2 * kLeftAnkle], 1.3 * 0.3, 1e-12);     // w7f
  EXPECT_EQ(f_on[2 * kRightHip2], 0.0);                    // right foot up
  // knee_l = e_r [w6 θr,l]: off while the right foot is up; knee_r = e_l [w6 θl,l] on.
  EXPECT_EQ(f_on[2 * kLeftKnee], 0.0);
  EXPECT_NEAR(f_on[2 * kRightKnee], 1.1 * 0.05, 1e-12);
  // hip1,l = w3 (θl,u − θr,u + c3 e_r): e_r = 0.
  EXPECT_NEAR(f_on[2 * kLeftHip1], 0.5 * (0.3 + 0.2), 1e-12);
  EXPECT_NEAR(f_on[2 * kRightHip1], 0.5 * (-0.2 - 0.3 + 1.5), 1e-12);
  // waist1 = w1 (c1 θw + p_r (c2 θr,u + θr,l) + p_l (...)): only the right (swing) term.
  EXPECT_NEAR(f_on[2 * kWaist1], 0.1 * (0.5 * 0.1 + (-1.0 * -0.2 - 0.1)), 1e-12);
  // foot_l = e_l [w8 θl,l] + e_r [c4 w8 θr,l].
  EXPECT_NEAR(f_on[2 * kLeftFoot], 1.5 * 0.05, 1e-12);
  EXPECT_NEAR(f_on[2 * kRightFoot], 1.5 * 0.25 * 0.05, 1e-12);
  // hip3 ungated (w5).
  EXPECT_NEAR(f_on[2 * kLeftHip3], 0.9 * 0.02, 1e-12);

  s.contact = {false, true};  // swap: the gated paths swap too
  net.feedback(s, f_off.data());
  EXPECT_EQ(f_off[2 * kLeftHip2], 0.0);
  EXPECT_NEAR(f_off[2 * kRightHip2], 0.7 * -0.2, 1e-12);
  EXPECT_NEAR(f_off[2 * kLeftKnee], 1.1 * -0.1, 1e-12);

  const Paper6Network off(genes, false);
  off.feedback(s, f_off.data());
  for (const double v : f_off) EXPECT_EQ(v, 0.0);
}

// Runs `seconds` with the bias scaled by scale(t); returns ψ of `joint` every millisecond.
template <class Scale>
std::vector<double> run_modulated(Rk4Integrator& rk4, double seconds, int joint, Scale scale) {
  std::vector<double> out;
  std::vector<double> external(28);
  const long steps = std::lround(seconds / rk4.step_size());
  for (long i = 0; i < steps; ++i) {
    std::fill(external.begin(), external.end(), 0.0);
    Paper6Network::add_bias_scale(scale(rk4.time()), external.data());
    EXPECT_TRUE(rk4.step(external.data()));
    out.push_back(Paper6Network::joint_output(rk4, joint));
  }
  return out;
}

TEST(Paper6Network, JointGeneGroupsPartitionTheGenome) {
  const auto groups = Paper6Network::gene_groups();
  std::vector<int> owners(kPaper6Genes, 0);
  for (const char* joint : {"hip1", "hip2", "hip3", "knee", "ankle", "foot", "waist1", "waist2"}) {
    ASSERT_EQ(groups.count(joint), 1u) << joint;
    for (const std::uint32_t g : groups.at(joint)) ++owners[g];
  }
  for (int g = 0; g < kPaper6Genes; ++g) EXPECT_EQ(owners[static_cast<std::size_t>(g)], 1) << "gene " << g;
  // The feedback constants: c1, c2 are waist1's (genes 80, 81), c3 hip1's, c4 the foot's.
  EXPECT_EQ(groups.at("waist1").back(), 81u);
  EXPECT_EQ(groups.at("hip1").back(), 82u);
  EXPECT_EQ(groups.at("foot").back(), 83u);
  EXPECT_EQ(groups.at("ankles").size(), groups.at("ankle").size() + groups.at("foot").size());
  EXPECT_EQ(groups.at("connections").size(), 64u);
  EXPECT_EQ(groups.at("feedback").front(), 64u);
}

TEST(Paper6Modulation, BiasScaleSetsTheAmplitudeAndZeroStopsTheGaitUntilItIsRampedBack) {
  const Paper6Network net(no_connections(), false);
  Rk4Integrator hip(net.network(), 0.001);
  const auto walking = run_modulated(hip, 10.0, kLeftHip1, [](double) { return 1.0; });
  const double amplitude = peak_to_peak(walking, 5000);
  const auto half = run_modulated(hip, 10.0, kLeftHip1, [](double) { return 0.5; });
  EXPECT_NEAR(peak_to_peak(half, 5000) / amplitude, 0.5, 0.01);
  // Stop: the bias goes to 0 and the joint comes to rest; go: ramped back over 1 s.
  const auto stopped = run_modulated(hip, 5.0, kLeftHip1, [](double) { return 0.0; });
  EXPECT_LT(peak_to_peak(stopped, 3000), 0.01);
  const double t0 = hip.time();
  const auto going = run_modulated(hip, 6.0, kLeftHip1, [t0](double t) { return std::min(1.0, (t - t0) / 1.0); });
  EXPECT_NEAR(peak_to_peak(going, 3000) / amplitude, 1.0, 0.01);

  // hip2 keeps its bias: it swings on while the others stop.
  Rk4Integrator hip2(net.network(), 0.001);
  const auto frontal = run_modulated(hip2, 10.0, kLeftHip2, [](double) { return 0.0; });
  EXPECT_NEAR(peak_to_peak(frontal, 5000), amplitude, 0.01);
}

TEST(Paper6Modulation, SwitchingToSlowerTimeConstantsKeepsTheStateAndLowersTheFrequency) {
  const auto genes = no_connections();
  const Paper6Network normal(genes, false, 1.0);
  const Paper6Network slow(genes, false, 1.5);
  Rk4Integrator rk4(normal.network(), 0.001);
  const auto before = run_modulated(rk4, 10.0, kLeftHip1, [](double) { return 1.0; });
  const std::vector<double> state = rk4.state();
  rk4.set_network(slow.network());
  EXPECT_EQ(rk4.state(), state);  // the switch keeps the state
  const auto after = run_modulated(rk4, 10.0, kLeftHip1, [](double) { return 1.0; });
  EXPECT_NEAR(mean_period(after, 0.001, 3000) / mean_period(before, 0.001, 3000), 1.5, 0.01);
  EXPECT_NEAR(peak_to_peak(after, 3000), peak_to_peak(before, 3000), 0.01);  // same amplitude
}

}  // namespace
}  // namespace evo::algorithms::cpg
