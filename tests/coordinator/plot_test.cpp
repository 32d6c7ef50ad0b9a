#include "coordinator/plot.hpp"

#include <gtest/gtest.h>

#include "tests/support/harness.hpp"
#include <stdlib.h>

#include <filesystem>
#include <fstream>
#include <sstream>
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
  EXPECT_EQ(count_of(svg, "stroke-dasharray"), 2u);   // the means are dashed
  EXPECT_EQ(count_of(svg, "stroke=\"#999\""), 2u);    // one tick per migration
  EXPECT_NE(svg.find("job &lt;x&gt;"), std::string::npos);  // the title is escaped
  EXPECT_EQ(svg.find("nan"), std::string::npos);      // rows without data are skipped
  EXPECT_FALSE(fs::exists(dir_ / "fitness.svg.tmp"));
}

TEST_F(FitnessPlotTest, WritesNothingWithoutData) {
  std::ofstream(dir_ / "stats.csv") << "evaluations,deme,best,mean\n0,0,-inf,nan\n";
  EXPECT_FALSE(write_fitness_plot(dir_, "empty"));
  EXPECT_FALSE(fs::exists(dir_ / "fitness.svg"));
}

}  // namespace
}  // namespace evo::coordinator
