#include "coordinator/report.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <vector>

#include "coordinator/plot.hpp"
#include "coordinator/svg.hpp"

namespace evo::coordinator {

namespace {

namespace fs = std::filesystem;
using svg::escape;
using svg::label;
using svg::number;
using svg::split_csv;

std::string read_text(const fs::path& path, std::size_t limit) {
  std::ifstream in(path);
  std::stringstream buffer;
  if (in) buffer << in.rdbuf();
  std::string text = buffer.str();
  if (text.size() > limit) text = text.substr(0, limit) + "\n... (" + std::to_string(text.size()) + " bytes)";
  return text;
}

// Rows of a run-folder CSV (header skipped), as split fields.
std::vector<std::vector<std::string>> csv_rows(const fs::path& path) {
  std::vector<std::vector<std::string>> rows;
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    if (!line.empty()) rows.push_back(split_csv(line));
  }
  return rows;
}

// Migrations: deme lanes over evaluations, an arrow per migration.
std::string migrations_svg(const std::vector<std::vector<std::string>>& rows, int demes) {
  const double width = 900, height = 80 + 40.0 * std::max(demes, 1), left = 80, right = 40, top = 30;
  const double plot_w = width - left - right;
  double x_max = 1;
  for (const auto& r : rows) {
    if (r.size() >= 4) x_max = std::max(x_max, number(r[1]));
  }
  auto sx = [&](double x) { return left + plot_w * x / x_max; };
  auto sy = [&](double deme) { return top + 20 + 40.0 * deme; };
  std::ostringstream out;
  out << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\"" << height
      << "\" font-family=\"sans-serif\" font-size=\"12\">\n"
      << "<defs><marker id=\"arrow\" viewBox=\"0 0 10 10\" refX=\"9\" refY=\"5\" markerWidth=\"6\" "
         "markerHeight=\"6\" orient=\"auto\"><path d=\"M0,0 L10,5 L0,10 z\" fill=\"#555\"/></marker></defs>\n";
  for (int d = 0; d < demes; ++d) {
    out << "<line x1=\"" << left << "\" x2=\"" << left + plot_w << "\" y1=\"" << sy(d) << "\" y2=\""
        << sy(d) << "\" stroke=\"" << svg::colour(d) << "\" stroke-width=\"2\"/>\n"
        << "<text x=\"" << left - 8 << "\" y=\"" << sy(d) + 4 << "\" text-anchor=\"end\">deme " << d
        << "</text>\n";
  }
  for (const auto& r : rows) {
    if (r.size() < 4) continue;
    const double x = sx(number(r[1]));
    out << "<line class=\"migration\" x1=\"" << x << "\" x2=\"" << x + 6 << "\" y1=\"" << sy(number(r[2]))
        << "\" y2=\"" << sy(number(r[3])) << "\" stroke=\"#555\" marker-end=\"url(#arrow)\"/>\n";
  }
  out << "<text x=\"" << left + plot_w / 2 << "\" y=\"" << height - 10
      << "\" text-anchor=\"middle\">evaluations (0 to " << std::llround(x_max) << ")</text>\n</svg>\n";
  return out.str();
}

struct WorkerSeries {
  std::string host;
  double load_sum{0};
  int rows{0};
  double tasks_done{0}, tasks_failed{0}, applied{0};
};

// Utilisation over time: number of workers reporting (bars) and their mean load (line).
std::string utilisation_svg(const std::map<double, std::pair<int, double>>& by_time) {
  const double width = 900, height = 300, left = 80, right = 80, top = 30, bottom = 50;
  const double plot_w = width - left - right, plot_h = height - top - bottom;
  double t_max = 1, n_max = 1;
  for (const auto& [t, v] : by_time) {
    t_max = std::max(t_max, t);
    n_max = std::max(n_max, static_cast<double>(v.first));
  }
  auto sx = [&](double t) { return left + plot_w * t / t_max; };
  std::ostringstream out;
  out << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\"" << height
      << "\" font-family=\"sans-serif\" font-size=\"12\">\n<rect x=\"" << left << "\" y=\"" << top
      << "\" width=\"" << plot_w << "\" height=\"" << plot_h << "\" fill=\"none\" stroke=\"#444\"/>\n";
  const double bar = std::max(1.0, plot_w / std::max<std::size_t>(1, by_time.size()) - 1);
  for (const auto& [t, v] : by_time) {
    const double h = plot_h * v.first / n_max;
    out << "<rect class=\"workers-present\" x=\"" << sx(t) - bar / 2 << "\" y=\"" << top + plot_h - h
        << "\" width=\"" << bar << "\" height=\"" << h << "\" fill=\"#c6dbef\"/>\n";
  }
  out << "<polyline fill=\"none\" stroke=\"#d62728\" stroke-width=\"2\" points=\"";
  for (const auto& [t, v] : by_time) out << sx(t) << "," << top + plot_h * (1.0 - v.second) << " ";
  out << "\"/>\n"
      << "<text x=\"" << left - 6 << "\" y=\"" << top + 4 << "\" text-anchor=\"end\">" << label(n_max)
      << "</text><text x=\"" << left - 6 << "\" y=\"" << top + plot_h << "\" text-anchor=\"end\">0</text>\n"
      << "<text x=\"" << left + plot_w + 6 << "\" y=\"" << top + 4 << "\" fill=\"#d62728\">100%</text>"
      << "<text x=\"" << left + plot_w + 6 << "\" y=\"" << top + plot_h << "\" fill=\"#d62728\">0%</text>\n"
      << "<text x=\"" << left + plot_w / 2 << "\" y=\"" << height - 14
      << "\" text-anchor=\"middle\">wall time (0 to " << label(t_max)
      << " s): workers reporting (bars, left axis), their mean load (line, right axis)</text>\n</svg>\n";
  return out.str();
}

}  // namespace

std::vector<std::pair<std::string, std::string>> summary_fields(const std::string& json) {
  std::vector<std::pair<std::string, std::string>> fields;
  std::istringstream lines(json);
  std::string line;
  int depth = 0;  // of the line's start: 1 inside the top-level object
  while (std::getline(lines, line)) {
    const int line_depth = depth;
    bool quoted = false;
    for (std::size_t i = 0; i < line.size(); ++i) {
      const char c = line[i];
      if (quoted) {
        if (c == '\\') ++i;
        else if (c == '"') quoted = false;
      } else if (c == '"') {
        quoted = true;
      } else if (c == '{' || c == '[') {
        ++depth;
      } else if (c == '}' || c == ']') {
        --depth;
      }
    }
    if (line_depth != 1) continue;
    const auto q1 = line.find('"');
    const auto q2 = q1 == std::string::npos ? q1 : line.find('"', q1 + 1);
    const auto colon = q2 == std::string::npos ? q2 : line.find(':', q2);
    if (colon == std::string::npos) continue;
    std::string value = line.substr(colon + 1);
    while (!value.empty() && (value.back() == ',' || value.back() == ' ')) value.pop_back();
    while (!value.empty() && value.front() == ' ') value.erase(0, 1);
    if (value.empty() || value.front() == '[' || value.front() == '{') continue;
    if (value.front() == '"' && value.size() >= 2) value = value.substr(1, value.size() - 2);
    fields.emplace_back(line.substr(q1 + 1, q2 - q1 - 1), value);
  }
  return fields;
}

std::string html_report(const fs::path& run_dir, const std::string& title) {
  const std::string fitness = fitness_plot_svg(run_dir, title);
  if (fitness.empty()) return "";
  std::ostringstream html;
  html << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>evo report: "
       << escape(title) << "</title>\n<style>body{font-family:sans-serif;margin:24px;max-width:960px}"
          "table{border-collapse:collapse;margin:8px 0}td,th{border:1px solid #ccc;padding:3px 8px;"
          "text-align:right}th{background:#f4f4f4}pre{background:#f8f8f8;padding:8px;overflow:auto;"
          "max-height:320px}h2{margin-top:32px}</style></head><body>\n<h1>"
       << escape(title) << "</h1>\n";

  html << "<section id=\"summary\"><h2>Summary</h2><table>\n";
  for (const auto& [key, value] : summary_fields(read_text(run_dir / "summary.json", 1 << 20))) {
    html << "<tr><th>" << escape(key) << "</th><td>" << escape(value) << "</td></tr>\n";
  }
  html << "</table></section>\n";

  html << "<section id=\"fitness\"><h2>Fitness per deme</h2>\n" << fitness << "</section>\n";

  const auto migrations = csv_rows(run_dir / "migrations.csv");
  int demes = 0;
  for (const auto& r : csv_rows(run_dir / "stats.csv")) {
    if (r.size() > 1) demes = std::max(demes, static_cast<int>(number(r[1])) + 1);
  }
  std::map<std::pair<int, int>, int> counts;
  for (const auto& r : migrations) {
    if (r.size() >= 4) ++counts[{static_cast<int>(number(r[2])), static_cast<int>(number(r[3]))}];
  }
  html << "<section id=\"migrations\"><h2>Migrations (" << migrations.size() << ")</h2>\n"
       << migrations_svg(migrations, demes) << "<table><tr><th>from \\ to</th>";
  for (int d = 0; d < demes; ++d) html << "<th>" << d << "</th>";
  html << "</tr>\n";
  for (int from = 0; from < demes; ++from) {
    html << "<tr><th>" << from << "</th>";
    for (int to = 0; to < demes; ++to) {
      const auto it = counts.find({from, to});
      html << "<td>" << (it == counts.end() ? 0 : it->second) << "</td>";
    }
    html << "</tr>\n";
  }
  html << "</table></section>\n";

  std::map<std::string, WorkerSeries> workers;
  std::map<double, std::pair<int, double>> by_time;  // seconds -> (workers, summed load)
  for (const auto& r : csv_rows(run_dir / "workers.csv")) {
    if (r.size() < 8) continue;
    WorkerSeries& w = workers[r[1]];
    w.host = r[2];
    const double load = std::clamp(number(r[3]), 0.0, 1.0);
    w.load_sum += std::isfinite(load) ? load : 0.0;
    ++w.rows;
    w.tasks_done = number(r[5]);
    w.tasks_failed = number(r[6]);
    w.applied = number(r[7]);
    auto& slot = by_time[std::round(number(r[0]))];
    ++slot.first;
    slot.second += std::isfinite(load) ? load : 0.0;
  }
  for (auto& [t, v] : by_time) v.second /= std::max(1, v.first);
  html << "<section id=\"workers\"><h2>Workers (" << workers.size() << ")</h2>\n";
  if (by_time.empty()) {
    html << "<p>No worker reported a heartbeat (workers.csv is empty).</p>\n";
  } else {
    html << utilisation_svg(by_time)
         << "<table><tr><th>worker</th><th>host</th><th>tasks done</th><th>failed</th>"
            "<th>applied</th><th>mean load</th></tr>\n";
    for (const auto& [name, w] : workers) {
      char load[16];
      std::snprintf(load, sizeof load, "%.0f%%", 100.0 * w.load_sum / std::max(1, w.rows));
      html << "<tr class=\"worker\"><td>" << escape(name) << "</td><td>" << escape(w.host) << "</td><td>"
           << std::llround(w.tasks_done) << "</td><td>" << std::llround(w.tasks_failed) << "</td><td>"
           << std::llround(w.applied) << "</td><td>" << load << "</td></tr>\n";
    }
    html << "</table>\n";
  }
  html << "</section>\n";

  if (fs::exists(run_dir / "best_path.svg")) {
    html << "<section id=\"replay\"><h2>Best individual, replayed</h2><img src=\"best_path.svg\" "
            "alt=\"replay of the best individual\" style=\"max-width:100%\"></section>\n";
  }
  html << "<section id=\"best\"><h2>Best individual</h2><pre>"
       << escape(read_text(run_dir / "best.textproto", 8000)) << "</pre></section>\n";
  html << "</body></html>\n";
  return html.str();
}

bool write_html_report(const fs::path& run_dir, const std::string& title) {
  const std::string html = html_report(run_dir, title);
  return !html.empty() && svg::replace_file(run_dir / "report.html", html);
}

}  // namespace evo::coordinator
