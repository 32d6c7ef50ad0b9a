#include "sim/time_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace evo::sim {
namespace {

constexpr double kMargin = 10.0;
constexpr double kTop = 40.0;          // the time plot's top, below the title and the legend
constexpr double kStackedLeft = 70.0;  // room for the stacked strips' names
constexpr double kGap = 20.0;          // between the time plot and the panels, and panel to panel
constexpr double kMinSpan = 1e-9;      // a range narrower than this is widened to it

// `text` with the XML special characters escaped.
std::string xml(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// `given`, or the finite values' minimum to maximum (0 to 1 if there are none), at least
// kMinSpan wide.
ValueRange range_of(std::span<const double> values, const std::optional<ValueRange>& given) {
  ValueRange r{0.0, 1.0};
  if (given) {
    r = *given;
  } else {
    bool any = false;
    for (const double v : values) {
      if (!std::isfinite(v)) continue;
      r.lo = any ? std::min(r.lo, v) : v;
      r.hi = any ? std::max(r.hi, v) : v;
      any = true;
    }
  }
  if (!(r.hi - r.lo >= kMinSpan)) r.hi = r.lo + kMinSpan;
  return r;
}

// A box of the picture: [x, x + w] x [y, y + h], y downwards.
struct Box {
  double x, y, w, h;
};

// The polyline of points (xs[i], ys[i]) mapped into `box` by the ranges, clamped to them;
// every `stride`-th point and the last, non-finite points left out.
void polyline(std::ostream& out, std::span<const double> xs, std::span<const double> ys,
              const ValueRange& xr, const ValueRange& yr, const Box& box, const std::string& colour,
              std::size_t max_points) {
  const std::size_t n = std::min(xs.size(), ys.size());
  if (n == 0) return;
  out << "<polyline fill=\"none\" stroke=\"" << xml(colour) << "\" stroke-width=\"0.8\" points=\"";
  const std::size_t stride = std::max<std::size_t>(1, n / std::max<std::size_t>(1, max_points));
  auto point = [&](std::size_t i) {
    if (!std::isfinite(xs[i]) || !std::isfinite(ys[i])) return;
    const double x = box.x + box.w * (std::clamp(xs[i], xr.lo, xr.hi) - xr.lo) / (xr.hi - xr.lo);
    const double y =
        box.y + box.h - box.h * (std::clamp(ys[i], yr.lo, yr.hi) - yr.lo) / (yr.hi - yr.lo);
    out << x << ',' << y << ' ';
  };
  for (std::size_t i = 0; i < n; i += stride) point(i);
  if ((n - 1) % stride != 0) point(n - 1);
  out << "\"/>\n";
}

// "lo to hi" with a few significant digits.
std::string span_text(const ValueRange& r) {
  std::ostringstream s;
  s.precision(3);
  s << r.lo << " to " << r.hi;
  return s.str();
}

void check_length(std::size_t size, std::size_t expected, const std::string& what) {
  if (size != expected) {
    throw std::invalid_argument(what + " has " + std::to_string(size) + " values, the time axis " +
                                std::to_string(expected));
  }
}

}  // namespace

void write_svg(const TimeChart& chart, std::ostream& out) {
  const std::size_t n = chart.time.size();
  for (const TimeSeries& s : chart.series)
    check_length(s.values.size(), n, "series '" + s.name + "'");
  for (const XyPanel& p : chart.panels)
    check_length(p.y.size(), p.x.size(), "panel '" + p.title + "' y");
  const double left = chart.stacked ? kStackedLeft : kMargin;
  const double bottom = kTop + chart.plot_height;
  const double panels_x =
      chart.placement == PanelPlacement::kRight ? left + chart.plot_width + kGap : kMargin;
  const double panels_y = chart.placement == PanelPlacement::kRight ? kTop : bottom + 2 * kGap;
  const double panels = static_cast<double>(chart.panels.size());
  const double width =
      std::max(left + chart.plot_width, panels_x + panels * (chart.panel_width + kGap) - kGap) +
      kMargin;
  const double height =
      std::max(bottom, chart.panels.empty() ? 0.0 : panels_y + chart.panel_height) + kGap;
  out << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\"" << height
      << "\">\n"
      << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
      << "<text x=\"" << kMargin << "\" y=\"14\" font-size=\"12\">" << xml(chart.title)
      << "</text>\n";
  const ValueRange tr = chart.time_range ? range_of({}, chart.time_range)
                        : n > 0 ? range_of({}, ValueRange{chart.time.front(), chart.time.back()})
                                : ValueRange{0.0, 1.0};
  std::vector<ValueRange> ranges;
  std::string legend;
  for (const TimeSeries& s : chart.series) {
    ranges.push_back(range_of(s.values, s.range));
    legend += (legend.empty() ? "" : ", ") + s.name + " (" + s.colour +
              (s.range ? ", " + span_text(ranges.back()) : "") + ")";
  }
  std::ostringstream time_text;
  time_text.precision(4);
  time_text << tr.lo << " to " << tr.hi;
  legend += (legend.empty() ? "" : "; ") + std::string("t ") + time_text.str() + " s" +
            (chart.markers.empty() ? "" : "; events (orange)");
  out << "<text x=\"" << kMargin << "\" y=\"28\" font-size=\"10\">" << xml(legend) << "</text>\n"
      << "<line x1=\"" << left << "\" y1=\"" << bottom << "\" x2=\"" << left + chart.plot_width
      << "\" y2=\"" << bottom << "\" stroke=\"black\" stroke-width=\"0.5\"/>\n";
  const double strips =
      chart.stacked ? static_cast<double>(std::max<std::size_t>(1, chart.series.size())) : 1.0;
  const double strip = chart.plot_height / strips;
  for (std::size_t k = 0; k < chart.series.size(); ++k) {
    const TimeSeries& s = chart.series[k];
    Box box{left, kTop, chart.plot_width, chart.plot_height};
    if (chart.stacked) {
      box = {left, kTop + strip * static_cast<double>(k) + 2, chart.plot_width, strip - 4};
      const double middle = box.y + box.h / 2 + 3;
      out << "<text x=\"2\" y=\"" << middle << "\" font-size=\"9\" fill=\"" << xml(s.colour)
          << "\">" << xml(s.name) << "</text>\n"
          << "<text x=\"" << left + chart.plot_width + 2 << "\" y=\"" << middle
          << "\" font-size=\"8\">" << xml(span_text(ranges[k])) << "</text>\n";
    }
    polyline(out, chart.time, s.values, tr, ranges[k], box, s.colour, chart.max_points);
  }
  for (const EventMarker& m : chart.markers) {
    if (m.time < tr.lo || m.time > tr.hi) continue;
    const double x = left + chart.plot_width * (m.time - tr.lo) / (tr.hi - tr.lo);
    out << "<line x1=\"" << x << "\" y1=\"" << kTop << "\" x2=\"" << x << "\" y2=\"" << bottom
        << "\" stroke=\"orange\" stroke-dasharray=\"4,3\"/>\n"
        << "<text x=\"" << x + 2 << "\" y=\"" << kTop + 10
        << "\" font-size=\"10\" fill=\"darkorange\">" << xml(m.label) << "</text>\n";
  }
  for (std::size_t k = 0; k < chart.panels.size(); ++k) {
    const XyPanel& p = chart.panels[k];
    const Box box{panels_x + static_cast<double>(k) * (chart.panel_width + kGap), panels_y,
                  chart.panel_width, chart.panel_height};
    out << "<rect x=\"" << box.x << "\" y=\"" << box.y << "\" width=\"" << box.w << "\" height=\""
        << box.h << "\" fill=\"none\" stroke=\"#999\"/>\n"
        << "<text x=\"" << box.x << "\" y=\"" << box.y - 4 << "\" font-size=\"10\">" << xml(p.title)
        << "</text>\n";
    polyline(out, p.x, p.y, range_of(p.x, p.x_range), range_of(p.y, p.y_range),
             {box.x + 5, box.y + 5, box.w - 10, box.h - 10}, p.colour, chart.max_points);
  }
  out << "</svg>\n";
}

void write_svg_file(const TimeChart& chart, const std::filesystem::path& path) {
  write_text_file(path, [&](std::ostream& out) { write_svg(chart, out); });
}

void write_csv(const std::vector<CsvColumn>& columns, std::ostream& out, CsvNumbers numbers) {
  const std::size_t rows = columns.empty() ? 0 : columns.front().values.size();
  for (const CsvColumn& c : columns) {
    if (c.values.size() != rows) {
      throw std::invalid_argument("CSV column '" + c.name + "' has " +
                                  std::to_string(c.values.size()) + " values, column '" +
                                  columns.front().name + "' " + std::to_string(rows));
    }
  }
  for (std::size_t k = 0; k < columns.size(); ++k) out << (k ? "," : "") << columns[k].name;
  out << '\n';
  for (std::size_t i = 0; i < rows; ++i) {
    for (std::size_t k = 0; k < columns.size(); ++k) {
      if (k) out << ',';
      if (numbers == CsvNumbers::kExact) {
        out << exact_number(columns[k].values[i]);
      } else {
        out << columns[k].values[i];
      }
    }
    out << '\n';
  }
}

void write_csv_file(const std::vector<CsvColumn>& columns, const std::filesystem::path& path,
                    CsvNumbers numbers) {
  write_text_file(path, [&](std::ostream& out) { write_csv(columns, out, numbers); });
}

std::string exact_number(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", value);
  return buf;
}

void write_text_file(const std::filesystem::path& path,
                     const std::function<void(std::ostream&)>& write) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path.string());
  write(out);
  out.close();
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

}  // namespace evo::sim
