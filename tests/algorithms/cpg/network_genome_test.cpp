// The pilot study's network genome: layout, bounds and decoding (active units, output and
// sign bits, thresholded connection presence, weights, time scale).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "algorithms/cpg/network_genome.hpp"

namespace evo::algorithms::cpg {
namespace {

using L = NetworkLayout;

TEST(NetworkLayout, HasOneChromosomePerUnitWithAConnectionGeneGroupPerSource) {
  const NetworkLayout matsuoka(Model::kMatsuoka, 5);
  EXPECT_EQ(matsuoka.genes_per_unit(), 6 + 5 * 2);
  EXPECT_EQ(matsuoka.size(), 80u);
  const NetworkLayout oscillator(Model::kOscillator, 5);
  EXPECT_EQ(oscillator.genes_per_unit(), 6 + 5 * 3);  // present, a, b
  EXPECT_EQ(oscillator.connection(2, 4, 2), 2u * 21u + 6u + 4u * 3u + 2u);
}

TEST(NetworkLayout, BoundsAreBitsForFlagsAndModelRangesForValues) {
  const NetworkLayout layout(Model::kMatsuoka, 3);
  const auto lo = layout.lower();
  const auto hi = layout.upper();
  ASSERT_EQ(lo.size(), layout.size());
  EXPECT_EQ(lo[layout.gene(1, L::kActive)], 0.0);
  EXPECT_EQ(hi[layout.gene(1, L::kActive)], 1.0);
  EXPECT_EQ(lo[layout.connection(2, 0, 0)], 0.0);
  EXPECT_EQ(hi[layout.connection(2, 0, 0)], 1.0);
  EXPECT_EQ(lo[layout.connection(2, 0, 1)], -3.0);
  EXPECT_EQ(hi[layout.connection(2, 0, 1)], 3.0);
  EXPECT_EQ(hi[layout.gene(0, L::kBias)], 2.0);
  EXPECT_EQ(lo[layout.gene(0, L::kTimeScale)], -2.0);
}

TEST(NetworkLayout, DecodeKeepsOnlyActiveUnitsAndPresentConnections) {
  const NetworkLayout layout(Model::kMatsuoka, 3);
  std::vector<double> g = layout.lower();  // everything off / at its lower bound
  // Units 0 and 2 active; unit 1 inactive (its connections must vanish).
  g[layout.gene(0, L::kActive)] = 0.5;  // exactly the threshold counts as on
  g[layout.gene(2, L::kActive)] = 0.9;
  g[layout.gene(1, L::kActive)] = 0.49;
  g[layout.gene(0, L::kOutput)] = 1.0;
  g[layout.gene(0, L::kSign)] = 0.7;     // +1
  g[layout.gene(2, L::kOutput)] = 0.8;
  g[layout.gene(2, L::kSign)] = 0.2;     // -1
  g[layout.gene(2, L::kBias)] = 1.25;
  g[layout.gene(2, L::kTimeScale)] = 1.0;  // 2^1
  g[layout.gene(2, L::kInitial)] = 0.3;
  // 0 -> 2 present with weight -2; 2 -> 0 present with weight 1.5 but 1 -> 0 from an inactive unit.
  g[layout.connection(2, 0, 0)] = 0.6;
  g[layout.connection(2, 0, 1)] = -2.0;
  g[layout.connection(0, 2, 0)] = 0.95;
  g[layout.connection(0, 2, 1)] = 1.5;
  g[layout.connection(0, 1, 0)] = 1.0;
  g[layout.connection(0, 1, 1)] = 2.5;
  // Self-connection of 0 absent although its weight gene is set.
  g[layout.connection(0, 0, 0)] = 0.1;
  g[layout.connection(0, 0, 1)] = 2.9;

  const CpgNetwork net = layout.decode(g);
  ASSERT_EQ(net.units(), 2);
  EXPECT_TRUE(net.unit(0).output);
  EXPECT_EQ(net.unit(0).sign, 1.0);
  EXPECT_EQ(net.unit(1).sign, -1.0);
  EXPECT_EQ(net.unit(1).bias, 1.25);
  EXPECT_EQ(net.unit(1).time_scale, 2.0);
  EXPECT_EQ(net.unit(1).initial, 0.3);
  EXPECT_EQ(net.weight(1, 0), -2.0);  // into (old) unit 2 from unit 0
  EXPECT_EQ(net.weight(0, 1), 1.5);
  EXPECT_EQ(net.weight(0, 0), 0.0);
  EXPECT_EQ(net.weight(1, 1), 0.0);
  EXPECT_EQ(net.state_size(), 4);
}

TEST(NetworkLayout, AllUnitsInactiveGivesAnEmptyNetworkWithZeroOutput) {
  const NetworkLayout layout(Model::kEkeberg, 5);
  const CpgNetwork net = layout.decode(layout.lower());
  EXPECT_EQ(net.units(), 0);
  EXPECT_EQ(net.output(nullptr), 0.0);
}

}  // namespace
}  // namespace evo::algorithms::cpg
