#include "coordinator/plot.hpp"

#include <gtest/gtest.h>

#include "tests/support/harness.hpp"
#include <stdlib.h>

#include <filesystem>
#include <fstream>
#include <cmath>
#include <sstream>
#include <vector>
#include <string>

namespace evo::coordinator {
namespace {

namespace fs = std::filesystem;

std::size_t count_of(const std::string& text, const std::string& needle) {
  std::size_t n = 0;
  for (auto pos = text.find(needle); pos != std::string::npos; pos = text.find(needle, pos + 1)) ++n;
  return n;
}

class FitnessPlotTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::make_temp_dir("evo-plot");
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(FitnessPlotTest, DrawsBestAndMeanPerDemeAndATickPerMigration) {
  std::ofstream(dir_ / "stats.csv")
      << "evaluations,deme,best,mean,std,diversity,size,invalid,barrier_waits,migrations_in,"
         "migrations_out\n"
      << "0,0,-inf,nan,nan,0,0,0,0,0,0\n0,1,-inf,nan,nan,0,0,0,0,0,0\n"
      << "50,0,-3,-9,1,0.5,50,0,0,0,0\n50,1,-4,-8,1,0.5,50,0,0,0,0\n"
      << "100,0,-1,-5,1,0.4,50,0,0,1,1\n100,1,-2,-6,1,0.4,50,0,0,1,1\n";
  std::ofstream(dir_ / "migrations.csv")
      << "sequence,evaluations,from_deme,to_deme,count,best_fitness\n0,60,0,1,2,-3\n1,61,1,0,2,-4\n";
  ASSERT_TRUE(write_fitness_plot(dir_, "job <x>"));
  std::ifstream in(dir_ / "fitness.svg");
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string svg = buffer.str();
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  EXPECT_EQ(count_of(svg, "<polyline"), 4u);          // best and mean of two demes
  EXPECT_EQ(count_of(svg, "<polyline class=\"mean\" data-deme=\"0\" fill=\"none\" stroke=\"#1f77b4\" "
                          "stroke-width=\"1.5\" stroke-dasharray"),
            1u);                                      // the means are dashed
  EXPECT_EQ(count_of(svg, "<polyline class=\"mean\""), 2u);
  EXPECT_EQ(count_of(svg, "stroke=\"#999\""), 2u);    // one tick per migration
  EXPECT_NE(svg.find("job &lt;x&gt;"), std::string::npos);  // the title is escaped
  EXPECT_EQ(svg.find("nan"), std::string::npos);      // rows without data are skipped
  EXPECT_FALSE(fs::exists(dir_ / "fitness.svg.tmp"));
}

// The y of each point of a polyline's points="x,y x,y ...".
std::vector<std::pair<double, double>> points_of(const std::string& svg, const std::string& polyline_start) {
  std::vector<std::pair<double, double>> points;
  const auto at = svg.find(polyline_start);
  if (at == std::string::npos) return points;
  const auto begin = svg.find("points=\"", at) + 8;
  std::istringstream in(svg.substr(begin, svg.find('"', begin) - begin));
  for (std::string pair; in >> pair;) {
    const auto comma = pair.find(',');
    points.emplace_back(std::stod(pair.substr(0, comma)), std::stod(pair.substr(comma + 1)));
  }
  return points;
}

// A run whose best keeps improving by ever smaller steps (gap 1000 * 0.5^k): on the linear
// axis the second half of the run is a flat line; on the gap axis it falls as steeply as the
// first half. Maximised, negative fitness.
TEST_F(FitnessPlotTest, TheGapScaleShowsLateProgressOfAMaximisedNegativeFitness) {
  std::ofstream stats(dir_ / "stats.csv");
  stats << "evaluations,deme,best,mean\n";
  for (int k = 0; k <= 20; ++k) {
    const double gap = 1000 * std::pow(0.5, k);
    stats << k * 100 << ",0," << -5 - gap << "," << -5 - 3 * gap << "\n";
  }
  stats.close();
  std::ofstream(dir_ / "summary.json") << "{\n  \"minimize\": false\n}\n";
  const std::string gap = fitness_plot_svg(dir_, "late", FitnessScale::kGap);
  const std::string value = fitness_plot_svg(dir_, "late", FitnessScale::kValue);
  EXPECT_NE(gap.find("f* = -5.00095 (maximised)"), std::string::npos) << gap;
  EXPECT_NE(gap.find("f* − fitness"), std::string::npos);
  EXPECT_NE(gap.find("log scale"), std::string::npos);
  const auto gap_best = points_of(gap, "<polyline class=\"best\"");
  const auto value_best = points_of(value, "<polyline class=\"best\"");
  ASSERT_EQ(gap_best.size(), 21u);
  ASSERT_EQ(value_best.size(), 21u);
  // Pixels the best line moves in the second half of the run (evaluations 1000 to 2000).
  const double gap_late = gap_best[20].second - gap_best[10].second;
  const double value_late = value_best[10].second - value_best[20].second;
  EXPECT_GT(gap_late, 100) << "lower is better on the gap axis";
  EXPECT_LT(value_late, 1);
  // Progress at an even pace: the gap halves every 100 evaluations, so each step is as long.
  EXPECT_NEAR(gap_best[5].second - gap_best[0].second, gap_best[10].second - gap_best[5].second, 0.5);
  // The run's best itself sits on the band marked 0, under every other point.
  for (std::size_t i = 0; i < 20; ++i) EXPECT_LT(gap_best[i].second, gap_best[20].second);
  EXPECT_NE(gap.find(">0 (f*)</text>"), std::string::npos);
}

// Minimised: f - f*, and the sense comes from summary.json, or from best and mean without it.
TEST_F(FitnessPlotTest, TheGapOfAMinimisedFitnessIsFitnessMinusTheBest) {
  std::ofstream(dir_ / "stats.csv") << "evaluations,deme,best,mean\n10,0,3,9\n20,0,1,4\n10,1,2,8\n20,1,0.5,2\n";
  const FitnessHistory history = read_fitness_history(dir_);
  EXPECT_TRUE(history.minimize);  // best below mean
  EXPECT_EQ(history.best, 0.5);
  EXPECT_EQ(history.evaluations, 20);
  const std::string gap = fitness_plot_svg(dir_, "min", FitnessScale::kGap);
  EXPECT_NE(gap.find("f* = 0.5 (minimised)"), std::string::npos);
  EXPECT_NE(gap.find("fitness − f*"), std::string::npos);
  std::ofstream(dir_ / "summary.json") << "{\n  \"minimize\": false\n}\n";
  EXPECT_FALSE(read_fitness_history(dir_).minimize);  // summary.json decides
  EXPECT_EQ(read_fitness_history(dir_).best, 3);
}

// 200 000 rows of one deme: a point per half pixel column at most 4 times over, and the
// column's extremes kept (the line looks the same).
TEST_F(FitnessPlotTest, ALongRunIsDrawnWithAFewPointsPerPixel) {
  std::ofstream stats(dir_ / "stats.csv");
  stats << "evaluations,deme,best,mean\n";
  for (int k = 1; k <= 200000; ++k) stats << k << ",0," << -1000.0 / k << "," << (k == 123457 ? -9000 : -2000) << "\n";
  stats.close();
  const std::string svg = fitness_plot_svg(dir_, "long", FitnessScale::kValue);
  const auto best = points_of(svg, "<polyline class=\"best\"");
  const auto mean = points_of(svg, "<polyline class=\"mean\"");
  EXPECT_GT(best.size(), 600u);
  EXPECT_LE(best.size(), 4u * 2u * 660u);
  EXPECT_LE(mean.size(), 4u * 2u * 660u);
  // The single low mean is still drawn: the lowest point of the line, at the plot's bottom.
  double lowest = 0;
  for (const auto& [x, y] : mean) lowest = std::max(lowest, y);
  EXPECT_NEAR(lowest, 340 - 52 - 0.03 / 1.06 * (340 - 56 - 52), 1.0);
  EXPECT_LT(svg.size(), 400000u);
}

TEST_F(FitnessPlotTest, WritesNothingWithoutData) {
  std::ofstream(dir_ / "stats.csv") << "evaluations,deme,best,mean\n0,0,-inf,nan\n";
  EXPECT_FALSE(write_fitness_plot(dir_, "empty"));
  EXPECT_FALSE(fs::exists(dir_ / "fitness.svg"));
}

}  // namespace
}  // namespace evo::coordinator
