// sim/time_plot.hpp: CSV tables of named columns and time-series charts as SVG (series,
// event markers, x-y panels), written through checked files.
#include "sim/time_plot.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace evo::sim {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

// How often `needle` occurs in `text`.
std::size_t count(const std::string& text, const std::string& needle) {
  std::size_t n = 0;
  for (std::size_t at = text.find(needle); at != std::string::npos;
       at = text.find(needle, at + needle.size()))
    ++n;
  return n;
}

// The points of the k-th polyline of `svg`.
std::size_t points_of(const std::string& svg, std::size_t k) {
  std::size_t at = 0;
  for (std::size_t i = 0; i <= k; ++i) {
    at = svg.find("points=\"", at);
    if (at == std::string::npos) return 0;
    at += 8;
  }
  const std::string points = svg.substr(at, svg.find('"', at) - at);
  return count(points, ",");
}

std::string chart_svg(const TimeChart& chart) {
  std::ostringstream out;
  write_svg(chart, out);
  return out.str();
}

TEST(TimePlot, CsvHasTheColumnsInOrderAndOneLinePerRow) {
  const std::vector<double> t{0.005, 0.01, 0.015}, x{1.0, 0.1234567891, -2.5}, flag{0.0, 1.0, 1.0};
  std::ostringstream out;
  write_csv({{"t", t}, {"x", x}, {"left_contact", flag}}, out);
  EXPECT_EQ(out.str(),
            "t,x,left_contact\n"
            "0.005,1,0\n"
            "0.01,0.123457,1\n"
            "0.015,-2.5,1\n");
}

TEST(TimePlot, ExactCsvNumbersReadBackAsTheSameDoubles) {
  const std::vector<double> v{0.1, 1.0 / 3.0, 1e-300};
  std::ostringstream out;
  write_csv({{"v", v}}, out, CsvNumbers::kExact);
  std::istringstream in(out.str());
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "v");
  for (const double expected : v) {
    ASSERT_TRUE(std::getline(in, line));
    EXPECT_EQ(std::stod(line), expected);
  }
  EXPECT_EQ(exact_number(std::numeric_limits<double>::quiet_NaN()), "nan");
  EXPECT_EQ(exact_number(-std::numeric_limits<double>::infinity()), "-inf");
}

TEST(TimePlot, CsvColumnsOfDifferentLengthsAreRefusedByName) {
  const std::vector<double> a{1, 2}, b{1};
  std::ostringstream out;
  try {
    write_csv({{"a", a}, {"b", b}}, out);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("'b'"));
  }
}

TEST(TimePlot, ChartDrawsEverySeriesWithTheTitleAndLegend) {
  const std::vector<double> t{0, 1, 2, 3}, a{0, 1, 0, -1}, b{2, 2, 2, 2};
  TimeChart chart;
  chart.title = "speed & bias <test>";
  chart.time = t;
  chart.series = {{"speed", "blue", a, ValueRange{-1, 1}}, {"bias", "grey", b, std::nullopt}};
  const std::string svg = chart_svg(chart);
  EXPECT_THAT(svg, HasSubstr("<svg xmlns=\"http://www.w3.org/2000/svg\""));
  EXPECT_THAT(svg, HasSubstr(">speed &amp; bias &lt;test&gt;</text>"));  // escaped
  EXPECT_THAT(svg, HasSubstr("speed (blue, -1 to 1)"));
  EXPECT_THAT(svg, HasSubstr("bias (grey)"));
  EXPECT_EQ(count(svg, "<polyline"), 2u);
  EXPECT_EQ(count(svg, "stroke=\"blue\""), 1u);
  EXPECT_EQ(points_of(svg, 0), 4u);
  EXPECT_EQ(points_of(svg, 1), 4u);  // a constant series is drawn too
  EXPECT_EQ(svg.substr(svg.size() - 7), "</svg>\n");
}

TEST(TimePlot, LongSeriesAreThinnedButKeepTheirLastPoint) {
  std::vector<double> t(10005), v(10005);
  for (std::size_t i = 0; i < t.size(); ++i) {
    t[i] = 0.001 * static_cast<double>(i);
    v[i] = std::sin(t[i]);
  }
  TimeChart chart;
  chart.time = t;
  chart.series = {{"v", "red", v, std::nullopt}};
  chart.max_points = 1000;
  const std::string svg = chart_svg(chart);
  EXPECT_EQ(points_of(svg, 0), 1001u + 1u);  // every 10th of 10005, and the last
}

TEST(TimePlot, MarkersInTheTimeRangeAreDrawnWithTheirLabels) {
  const std::vector<double> t{0.5, 1, 2, 4}, v{0, 1, 2, 3};
  TimeChart chart;
  chart.time = t;
  chart.time_range = ValueRange{0.0, 4.0};
  chart.series = {{"v", "red", v, std::nullopt}};
  chart.markers = {{0.0, "bias=0.5"}, {2.0, "switch"}, {5.0, "late"}};
  const std::string svg = chart_svg(chart);
  EXPECT_EQ(count(svg, "stroke-dasharray"), 2u);
  EXPECT_THAT(svg, HasSubstr(">bias=0.5</text>"));
  EXPECT_THAT(svg, HasSubstr(">switch</text>"));
  EXPECT_THAT(svg, Not(HasSubstr(">late</text>")));
  EXPECT_THAT(svg, HasSubstr("events (orange)"));
}

TEST(TimePlot, XyPanelsAreFramedAndTitled) {
  const std::vector<double> t{0, 1, 2}, angle{0, 0.5, 1}, rate{0, 0.5, 0.5};
  TimeChart chart;
  chart.time = t;
  chart.series = {{"knee", "red", angle, std::nullopt}};
  chart.panels = {{"knee phase portrait", "black", angle, rate, std::nullopt, std::nullopt},
                  {"second", "green", angle, rate, std::nullopt, std::nullopt}};
  for (const PanelPlacement placement : {PanelPlacement::kRight, PanelPlacement::kBelow}) {
    chart.placement = placement;
    const std::string svg = chart_svg(chart);
    EXPECT_THAT(svg, HasSubstr(">knee phase portrait</text>"));
    EXPECT_EQ(count(svg, "<polyline"), 3u);
    EXPECT_EQ(count(svg, "stroke=\"#999\""), 2u);  // the panels' frames
    EXPECT_EQ(points_of(svg, 1), 3u);
  }
}

TEST(TimePlot, StackedSeriesGetTheirNamesAndRanges) {
  const std::vector<double> t{0, 1}, a{0, 1}, b{-2, 2};
  TimeChart chart;
  chart.time = t;
  chart.stacked = true;
  chart.series = {{"left_knee", "red", a, std::nullopt}, {"right_knee", "blue", b, std::nullopt}};
  const std::string svg = chart_svg(chart);
  EXPECT_THAT(svg, HasSubstr(">left_knee</text>"));
  EXPECT_THAT(svg, HasSubstr(">-2 to 2</text>"));
  EXPECT_EQ(count(svg, "<polyline"), 2u);
}

TEST(TimePlot, SeriesOfTheWrongLengthAreRefusedByName) {
  const std::vector<double> t{0, 1, 2}, v{0, 1};
  TimeChart chart;
  chart.time = t;
  chart.series = {{"short one", "red", v, std::nullopt}};
  std::ostringstream out;
  EXPECT_THROW(write_svg(chart, out), std::invalid_argument);
  try {
    write_svg(chart, out);
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("'short one'"));
  }
}

TEST(TimePlot, FilesAreWrittenAndAFailedWriteNamesThePath) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("time_plot_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::vector<double> t{0, 1}, v{3, 4};
  write_csv_file({{"t", t}, {"v", v}}, dir / "a.csv");
  std::ifstream in(dir / "a.csv");
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(text.str(), "t,v\n0,3\n1,4\n");
  TimeChart chart;
  chart.time = t;
  chart.series = {{"v", "red", v, std::nullopt}};
  write_svg_file(chart, dir / "a.svg");
  EXPECT_TRUE(std::filesystem::exists(dir / "a.svg"));
  const auto missing = dir / "no such folder" / "a.csv";
  try {
    write_csv_file({{"t", t}}, missing);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "cannot write " + missing.string());
  }
  try {
    write_svg_file(chart, dir / "no such folder" / "a.svg");
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("no such folder/a.svg"));
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace evo::sim
