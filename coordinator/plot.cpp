#include "coordinator/plot.hpp"

#include "coordinator/svg.hpp"

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <vector>

namespace evo::coordinator {

namespace {

struct Point {
  double evaluations;
  double best;
  double mean;
};

using svg::escape;
using svg::label;
using svg::number;
using svg::split_csv;

}  // namespace

std::string fitness_plot_svg(const std::filesystem::path& run_dir, const std::string& title) {
  std::map<int, std::vector<Point>> demes;
  {
    std::ifstream in(run_dir / "stats.csv");
    std::string line;
    std::getline(in, line);  // header
    while (std::getline(in, line)) {
      const auto parts = split_csv(line);
      if (parts.size() < 4) continue;
      const Point p{number(parts[0]), number(parts[2]), number(parts[3])};
      if (std::isfinite(p.best) && std::isfinite(p.mean)) demes[std::stoi(parts[1])].push_back(p);
    }
  }
  std::vector<double> migrations;
  {
    std::ifstream in(run_dir / "migrations.csv");
    std::string line;
    std::getline(in, line);
    while (std::getline(in, line)) {
      const auto parts = split_csv(line);
      if (parts.size() >= 2) migrations.push_back(number(parts[1]));
    }
  }
  double x_max = 1, y_min = std::numeric_limits<double>::infinity(), y_max = -y_min;
  for (const auto& [deme, points] : demes) {
    for (const auto& p : points) {
      x_max = std::max(x_max, p.evaluations);
      y_min = std::min({y_min, p.best, p.mean});
      y_max = std::max({y_max, p.best, p.mean});
    }
  }
  if (!std::isfinite(y_min)) return "";
  if (y_max - y_min < 1e-12) y_max = y_min + 1;
  const double width = 900, height = 500, left = 80, right = 160, top = 40, bottom = 60;
  const double plot_w = width - left - right, plot_h = height - top - bottom;
  auto sx = [&](double x) { return left + plot_w * x / x_max; };
  auto sy = [&](double y) { return top + plot_h * (1.0 - (y - y_min) / (y_max - y_min)); };

  std::ostringstream out;
  out.precision(6);
  out << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\"" << height
      << "\" font-family=\"sans-serif\" font-size=\"12\">\n"
      << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
      << "<text x=\"" << left << "\" y=\"24\" font-size=\"15\">" << escape(title)
      << ": best (solid) and mean (dashed) fitness per deme</text>\n"
      << "<rect x=\"" << left << "\" y=\"" << top << "\" width=\"" << plot_w << "\" height=\""
      << plot_h << "\" fill=\"none\" stroke=\"#444\"/>\n";
  for (int i = 0; i <= 5; ++i) {
    const double x = x_max * i / 5, y = y_min + (y_max - y_min) * i / 5;
    out << "<text x=\"" << sx(x) << "\" y=\"" << top + plot_h + 18
        << "\" text-anchor=\"middle\">" << std::llround(x) << "</text>\n"
        << "<text x=\"" << left - 6 << "\" y=\"" << sy(y) + 4 << "\" text-anchor=\"end\">"
        << label(y) << "</text>\n"
        << "<line x1=\"" << left << "\" x2=\"" << left + plot_w << "\" y1=\"" << sy(y)
        << "\" y2=\"" << sy(y) << "\" stroke=\"#eee\"/>\n";
  }
  out << "<text x=\"" << left + plot_w / 2 << "\" y=\"" << height - 14
      << "\" text-anchor=\"middle\">evaluations (ticks: migrations)</text>\n";
  for (double m : migrations) {
    out << "<line x1=\"" << sx(m) << "\" x2=\"" << sx(m) << "\" y1=\"" << top + plot_h
        << "\" y2=\"" << top + plot_h + 6 << "\" stroke=\"#999\"/>\n";
  }
  int index = 0;
  for (const auto& [deme, points] : demes) {
    const char* colour = svg::colour(index);
    for (int series = 0; series < 2; ++series) {
      out << "<polyline fill=\"none\" stroke=\"" << colour << "\" stroke-width=\"1.5\""
          << (series ? " stroke-dasharray=\"4 3\"" : "") << " points=\"";
      for (const auto& p : points) out << sx(p.evaluations) << "," << sy(series ? p.mean : p.best) << " ";
      out << "\"/>\n";
    }
    out << "<text x=\"" << left + plot_w + 12 << "\" y=\"" << top + 16 + 18 * index
        << "\" fill=\"" << colour << "\">deme " << deme << "</text>\n";
    ++index;
  }
  out << "</svg>\n";
  return out.str();
}

bool write_fitness_plot(const std::filesystem::path& run_dir, const std::string& title) {
  const std::string svg = fitness_plot_svg(run_dir, title);
  return !svg.empty() && svg::replace_file(run_dir / "fitness.svg", svg);
}

}  // namespace evo::coordinator
