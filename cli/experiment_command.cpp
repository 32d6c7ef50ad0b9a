// evo experiment: runs each method's job `runs` times (seeds 1..runs) as `evo run` does and
// tabulates the bests (table.md, table.csv) and the mean best against evaluations
// (best_vs_evaluations.svg). The set file format is in cli/main.cpp's usage and README.md.
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "algorithms/contracts.hpp"
#include "cli/args.hpp"
#include "cli/commands.hpp"
#include "cli/local_run.hpp"
#include "coordinator/job_file.hpp"
#include "coordinator/run_folder.hpp"
#include "sim/problems/builtin.hpp"

namespace evo::cli {
namespace {

namespace fs = std::filesystem;

struct Method {
  std::string label;
  std::string job_path;
  int line{0};
};

struct ExperimentSet {
  std::vector<Method> methods;
  long runs{1};
  std::uint64_t budget{0};  // 0: the job's own
};

long parse_count(const std::string& word, const std::string& where, long lo, long hi) {
  try {
    std::size_t used = 0;
    const long value = std::stol(word, &used);
    if (used == word.size() && value >= lo && value <= hi) return value;
  } catch (const std::exception&) {
  }
  throw InvalidInput(where + ": '" + word + "' is not an integer in [" + std::to_string(lo) + ", " +
                     std::to_string(hi) + "]");
}

// Lines "method LABEL JOB_FILE", "runs N", "budget EVALUATIONS"; '#' starts a comment.
ExperimentSet read_set(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw InvalidInput(path.string() + ": cannot read the experiment set");
  ExperimentSet set;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    std::istringstream words(line);
    std::vector<std::string> w;
    for (std::string word; words >> word;) w.push_back(word);
    if (w.empty()) continue;
    const std::string where = path.string() + ":" + std::to_string(number);
    if (w[0] == "method" && w.size() == 3) {
      for (const Method& m : set.methods) {
        if (m.label == w[1]) throw InvalidInput(where + ": method " + w[1] + " given twice");
      }
      fs::path job = w[2];
      if (job.is_relative() && !fs::exists(job) && fs::exists(path.parent_path() / job)) {
        job = path.parent_path() / job;
      }
      set.methods.push_back({w[1], job.string(), number});
    } else if (w[0] == "runs" && w.size() == 2) {
      set.runs = parse_count(w[1], where, 1, 1000);
    } else if (w[0] == "budget" && w.size() == 2) {
      set.budget = static_cast<std::uint64_t>(parse_count(w[1], where, 1, 2'000'000'000));
    } else {
      throw InvalidInput(where + ": expected 'method LABEL JOB_FILE', 'runs N' or 'budget N'");
    }
  }
  if (set.methods.empty()) throw InvalidInput(path.string() + ": no 'method' line");
  return set;
}

// t_{0.975, df} for df = 1..30; 1.96 beyond.
double t_975(long df) {
  static const double table[] = {12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306,
                                 2.262,  2.228, 2.201, 2.179, 2.160, 2.145, 2.131, 2.120,
                                 2.110,  2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064,
                                 2.060,  2.056, 2.052, 2.048, 2.045, 2.042};
  return df >= 1 && df <= 30 ? table[df - 1] : 1.96;
}

double summary_best(const fs::path& run_dir) {
  std::ifstream in(run_dir / "summary.json");
  std::ostringstream text;
  text << in.rdbuf();
  const std::string json = text.str();
  const auto at = json.find("\"best\":");
  if (at == std::string::npos) throw std::runtime_error((run_dir / "summary.json").string() + ": no best");
  return std::strtod(json.c_str() + at + 7, nullptr);
}

// evaluations -> best over demes, from stats.csv (columns by header name).
std::map<std::uint64_t, double> best_per_evaluations(const fs::path& run_dir) {
  std::ifstream in(run_dir / "stats.csv");
  std::string line;
  std::map<std::uint64_t, double> points;
  if (!std::getline(in, line)) return points;
  std::vector<std::string> header;
  for (std::istringstream cells(line); std::getline(cells, line, ',');) header.push_back(line);
  const auto column = [&](const char* name) {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  const std::size_t ev = column("evaluations");
  const std::size_t best = column("best");
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    for (std::istringstream row(line); std::getline(row, line, ',');) cells.push_back(line);
    if (ev >= cells.size() || best >= cells.size()) continue;
    const std::uint64_t e = std::stoull(cells[ev]);
    const double b = std::strtod(cells[best].c_str(), nullptr);
    const auto [it, inserted] = points.emplace(e, b);
    if (!inserted) it->second = std::max(it->second, b);
  }
  return points;
}

struct MethodResult {
  std::string label;
  std::vector<double> bests;
  std::map<std::uint64_t, double> mean_curve;  // evaluation points every run has
};

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  out.close();
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

std::string curves_svg(const std::vector<MethodResult>& results, const std::string& title) {
  static const char* const colours[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e",
                                        "#9467bd", "#8c564b", "#e377c2", "#17becf"};
  double x_max = 1, y_min = 1e300, y_max = -1e300;
  for (const auto& r : results) {
    for (const auto& [e, b] : r.mean_curve) {
      x_max = std::max(x_max, static_cast<double>(e));
      if (std::isfinite(b)) y_min = std::min(y_min, b), y_max = std::max(y_max, b);
    }
  }
  if (y_min > y_max) y_min = 0, y_max = 1;
  if (y_max - y_min < 1e-12) y_max = y_min + 1;
  const double w = 760, h = 460, left = 70, right = 150, top = 40, bottom = 50;
  const auto px = [&](double x) { return left + x / x_max * (w - left - right); };
  const auto py = [&](double y) { return h - bottom - (y - y_min) / (y_max - y_min) * (h - top - bottom); };
  std::ostringstream s;
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << w << "\" height=\"" << h
    << "\" font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
    << "<text x=\"" << left << "\" y=\"22\" font-size=\"14\">" << title << "</text>\n"
    << "<rect x=\"" << left << "\" y=\"" << top << "\" width=\"" << (w - left - right) << "\" height=\""
    << (h - top - bottom) << "\" fill=\"none\" stroke=\"#888\"/>\n";
  char buf[64];
  for (int i = 0; i <= 4; ++i) {
    const double y = y_min + (y_max - y_min) * i / 4, x = x_max * i / 4;
    std::snprintf(buf, sizeof buf, "%.4g", y);
    s << "<text x=\"" << left - 6 << "\" y=\"" << py(y) + 4 << "\" text-anchor=\"end\">" << buf << "</text>\n";
    std::snprintf(buf, sizeof buf, "%.0f", x);
    s << "<text x=\"" << px(x) << "\" y=\"" << h - bottom + 16 << "\" text-anchor=\"middle\">" << buf << "</text>\n";
  }
  s << "<text x=\"" << (left + w - right) / 2 << "\" y=\"" << h - 12
    << "\" text-anchor=\"middle\">evaluations</text>\n<text x=\"16\" y=\"" << (top + h - bottom) / 2
    << "\" transform=\"rotate(-90 16 " << (top + h - bottom) / 2
    << ")\" text-anchor=\"middle\">mean best fitness</text>\n";
  for (std::size_t m = 0; m < results.size(); ++m) {
    const char* colour = colours[m % 8];
    s << "<polyline fill=\"none\" stroke-width=\"2\" stroke=\"" << colour << "\" points=\"";
    for (const auto& [e, b] : results[m].mean_curve) {
      if (std::isfinite(b)) s << px(static_cast<double>(e)) << "," << py(b) << " ";
    }
    s << "\"/>\n<text x=\"" << w - right + 10 << "\" y=\"" << top + 16 * (m + 1) << "\" fill=\"" << colour
      << "\">" << results[m].label << "</text>\n";
  }
  s << "</svg>\n";
  return s.str();
}

}  // namespace

int experiment_command(int argc, char** argv) {
  SignalWatcher signals;
  const Args args(argc, argv, 2, {"workers", "out", "window"}, {"quiet"});
  if (args.positional().size() != 1) {
    throw InvalidInput("usage: evo experiment SET [--workers N] [--out DIR]");
  }
  const fs::path set_path = args.positional()[0];
  const ExperimentSet set = read_set(set_path);
  LocalRunOptions local;
  local.workers = args.integer_or("workers", 2, 0, 512);
  local.window = args.integer_or("window", 8, 1, 4096);
  local.quiet = args.flag("quiet");
  const fs::path out = args.value_or("out", "experiments/" + set_path.stem().string());
  // Load every job first: a bad file fails before any run starts.
  std::vector<coordinator::LoadedJob> jobs;
  for (const Method& m : set.methods) {
    if (!fs::exists(m.job_path)) {
      throw InvalidInput(set_path.string() + ":" + std::to_string(m.line) + ": job file " +
                         m.job_path + " not found");
    }
    jobs.push_back(coordinator::load_job(m.job_path, sim::builtin_problems()));
  }
  std::vector<MethodResult> results;
  for (std::size_t i = 0; i < set.methods.size(); ++i) {
    MethodResult result;
    result.label = set.methods[i].label;
    std::vector<std::map<std::uint64_t, double>> curves;
    for (long seed = 1; seed <= set.runs; ++seed) {
      coordinator::LoadedJob job = jobs[i];
      job.spec.set_seed(static_cast<std::uint64_t>(seed));
      if (set.budget > 0) job.spec.mutable_budget()->set_evaluations(set.budget);
      job.spec.set_name(job.spec.name() + "-" + result.label + "-s" + std::to_string(seed));
      const fs::path run_dir = out / result.label / ("seed" + std::to_string(seed));
      spdlog::info("evo experiment: {} run {}/{} -> {}", result.label, seed, set.runs, run_dir.string());
      const proto::JobStatus status = run_local(job, run_dir, local, signals);
      if (status.state() != proto::JobStatus::DONE) {
        spdlog::error("evo experiment: {} seed {} did not finish; stopping", result.label, seed);
        return kExitFailed;
      }
      result.bests.push_back(summary_best(run_dir));
      curves.push_back(best_per_evaluations(run_dir));
    }
    for (const auto& [e, b] : curves.front()) {
      double sum = 0;
      bool everywhere = true;
      for (const auto& curve : curves) {
        const auto it = curve.find(e);
        if (it == curve.end()) everywhere = false; else sum += it->second;
      }
      if (everywhere) result.mean_curve[e] = sum / static_cast<double>(curves.size());
    }
    results.push_back(std::move(result));
  }

  fs::create_directories(out);
  std::ostringstream csv, md;
  csv << "method,runs,mean_best,max_best,ci95_half_width\n";
  md << "| method | runs | mean best | max best | 95% CI half-width |\n|---|---:|---:|---:|---:|\n";
  for (const MethodResult& r : results) {
    const auto n = static_cast<long>(r.bests.size());
    double sum = 0;
    for (const double b : r.bests) sum += b;
    const double mean = sum / static_cast<double>(n);
    const double max = *std::max_element(r.bests.begin(), r.bests.end());
    double ci = std::nan("");
    if (n > 1) {
      double squares = 0;
      for (const double b : r.bests) squares += (b - mean) * (b - mean);
      ci = t_975(n - 1) * std::sqrt(squares / static_cast<double>(n - 1)) / std::sqrt(static_cast<double>(n));
    }
    using coordinator::format_double;
    csv << r.label << "," << n << "," << format_double(mean, false) << "," << format_double(max, false)
        << "," << format_double(ci, false) << "\n";
    char line[160];
    std::snprintf(line, sizeof line, "| %s | %ld | %.4g | %.4g | %.3g |\n", r.label.c_str(), n, mean, max, ci);
    md << line;
  }
  write_text(out / "table.csv", csv.str());
  write_text(out / "table.md", md.str());
  write_text(out / "best_vs_evaluations.svg", curves_svg(results, set_path.stem().string()));
  spdlog::info("evo experiment: wrote {}, {} and {}", (out / "table.md").string(),
               (out / "table.csv").string(), (out / "best_vs_evaluations.svg").string());
  std::fputs(md.str().c_str(), stdout);
  return kExitOk;
}

}  // namespace evo::cli
