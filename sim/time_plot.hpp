#pragma once
// Time plots: the one place the problems' replay pictures and tables are drawn and written.
// A TimeChart is an SVG picture of named time series (each with its colour and the value
// range it is drawn in, overlaid in one plot or stacked in strips of their own), vertical
// event markers with labels, x-y panels such as phase portraits (a joint's rate against its
// angle) beside or below the time plot, a title and a legend. A CSV table is a list of named
// columns of equal length. Every file is written through a checked std::ofstream: a file that
// cannot be opened or written throws std::runtime_error("cannot write <path>").
//
// Use:
//   TimeChart chart;
//   chart.title = "forward speed against t";
//   chart.time = trace.time;
//   chart.series = {{"speed m/s", "blue", speed, ValueRange{0.0, 1.0}}};
//   chart.markers = {{2.0, "stop"}};
//   write_svg_file(chart, dir / "run_speed.svg");
//   write_csv_file({{"t", trace.time}, {"speed", speed}}, dir / "run_speed.csv");
// The chart and the columns refer to the caller's data (spans): keep it alive until written.

#include <cstddef>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <ostream>
#include <span>
#include <string>
#include <vector>

namespace evo::sim {

/// A closed range of values [lo, hi] (lo < hi) mapped onto a plot's height or width; values
/// outside it are drawn at its edges.
struct ValueRange {
  double lo{0.0};
  double hi{1.0};
};

/// One curve of a TimeChart: values[i] at the chart's time[i].
struct TimeSeries {
  std::string name;    // in the legend; stacked: also at the left of its strip
  std::string colour;  // an SVG colour ("blue", "#1f77b4")
  std::span<const double> values;
  /// The range the curve is drawn in; none: its values' own minimum to maximum.
  std::optional<ValueRange> range;
};

/// A dashed vertical line across the time plot at `time` (s), `label` at its top. Markers
/// outside the chart's time range are left out.
struct EventMarker {
  double time{0.0};
  std::string label;
};

/// y against x in a framed box of its own, `title` above it (a phase portrait: a joint's
/// angular velocity against its angle). Ranges as TimeSeries::range.
struct XyPanel {
  std::string title;
  std::string colour{"black"};
  std::span<const double> x, y;  // of equal length
  std::optional<ValueRange> x_range, y_range;
};

/// Where a TimeChart's x-y panels go: in a row right of the time plot or below it.
enum class PanelPlacement { kRight, kBelow };

/// An SVG chart of time series (see the file comment). Sizes in SVG pixels.
struct TimeChart {
  std::string title;
  std::span<const double> time;  // s, ascending
  /// The time axis; none: time.front() to time.back().
  std::optional<ValueRange> time_range;
  std::vector<TimeSeries> series;  // each of time.size() values
  /// false: the series overlaid in one plot; true: each in a strip of its own (plot_height /
  /// the number of series), its name at the left and its range at the right.
  bool stacked{false};
  std::vector<EventMarker> markers;
  std::vector<XyPanel> panels;
  PanelPlacement placement{PanelPlacement::kRight};
  double plot_width{580.0}, plot_height{270.0};
  double panel_width{280.0}, panel_height{270.0};
  /// At most about this many points per curve: a longer curve is drawn at every k-th sample
  /// (its last one included).
  std::size_t max_points{2000};
};

/// Draws `chart` as one SVG document.
/// @throws std::invalid_argument naming a series or panel whose length does not match.
void write_svg(const TimeChart& chart, std::ostream& out);
/// write_svg into the file `path` (its folder must exist).
/// @throws std::runtime_error("cannot write <path>"); std::invalid_argument as write_svg.
void write_svg_file(const TimeChart& chart, const std::filesystem::path& path);

/// One column of a CSV table: its header name and its values.
struct CsvColumn {
  std::string name;
  std::span<const double> values;
};

/// How a CSV writes its numbers: kShort as an std::ostream does by default (6 significant
/// digits, 1 for 1.0), kExact as exact_number (round-trips every double).
enum class CsvNumbers { kShort, kExact };

/// A header line of the column names, then one line per row, comma-separated.
/// @throws std::invalid_argument naming a column whose length differs from the first's.
void write_csv(const std::vector<CsvColumn>& columns, std::ostream& out,
               CsvNumbers numbers = CsvNumbers::kShort);
/// write_csv into the file `path` (its folder must exist).
/// @throws std::runtime_error("cannot write <path>"); std::invalid_argument as write_csv.
void write_csv_file(const std::vector<CsvColumn>& columns, const std::filesystem::path& path,
                    CsvNumbers numbers = CsvNumbers::kShort);

/// `value` with 17 significant digits ("%.17g": reads back as the same double); "nan", "inf",
/// "-inf" for the non-finite.
std::string exact_number(double value);

/// Writes the file `path` with `write` through a checked std::ofstream, closed at the end.
/// @throws std::runtime_error("cannot write <path>") when it cannot be opened or written.
void write_text_file(const std::filesystem::path& path,
                     const std::function<void(std::ostream&)>& write);

}  // namespace evo::sim
