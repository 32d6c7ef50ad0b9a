// evo experiment: runs each method's job `runs` times (seeds 1..runs) as `evo run` does and
// tabulates the bests (table.md, table.csv) and the mean best against evaluations
// (best_vs_evaluations.svg). The set file format is in cli/main.cpp's usage and docs/commands.md.
//
// Stages: `stage` lines form one chain, run in the order written. The first stage runs as a
// method does; every later stage's job says in its initial_population how it is seeded
// (clones of a best with `randomise`, or `whole_population`) and names a from_run, which the
// set replaces, run by run, with the previous stage's run folder of the same seed
// (OUT/PREVIOUS/seedN). So a multi-stage reproduction is one command, and a dry run
// validates every stage without the earlier stages' folders existing.
#include <google/protobuf/util/message_differencer.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "algorithms/contracts.hpp"
#include "algorithms/input_limits.hpp"
#include "cli/args.hpp"
#include "cli/commands.hpp"
#include "cli/local_run.hpp"
#include "coordinator/job_file.hpp"
#include "coordinator/job_override.hpp"
#include "coordinator/checkpoint_file.hpp"
#include "coordinator/run_folder.hpp"
#include "sim/plugins.hpp"
#include "sim/text_tokens.hpp"

namespace evo::cli {
namespace {

namespace fs = std::filesystem;

struct Method {
  std::string label;
  std::string job_path;
  int line{0};
  std::vector<std::pair<std::string, std::string>> overrides;  // path, value; in order
  std::vector<std::pair<std::string, std::string>> factors;    // grid axis, value label
  // A stage after the first: the index (in ExperimentSet::methods) of the stage it is seeded
  // from (its runs' folders replace the job's from_run, run by run); -1 for the others.
  int seeded_by{-1};
};

struct Axis {
  std::string name;
  std::vector<std::string> paths;
  std::vector<std::vector<std::string>> values;  // one tuple (a value per path) per level
  int line{0};
};

struct Grid {
  std::string prefix;
  std::string job_path;
  int line{0};
  std::vector<std::pair<std::string, std::string>> overrides;
  std::vector<Axis> axes;
};

struct ExperimentSet {
  std::vector<Method> methods;
  long runs{1};
  std::uint64_t budget{0};  // 0: the job's own
  std::vector<std::pair<std::string, std::string>> common;  // "set" lines, for every method
  std::vector<std::string> axis_names;                      // grid axes, in order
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

// Labels become folder and job names: keep [A-Za-z0-9_.-].
std::string label_safe(std::string text) {
  for (char& c : text) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '.' && c != '-') c = '_';
  }
  return text;
}

// "PATH=VALUE" words after a job file.
std::vector<std::pair<std::string, std::string>> parse_assignments(
    const std::vector<std::string>& words, std::size_t first, const std::string& where) {
  std::vector<std::pair<std::string, std::string>> out;
  for (std::size_t i = first; i < words.size(); ++i) {
    const auto eq = words[i].find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == words[i].size()) {
      throw InvalidInput(where + ": '" + words[i] + "' is not FIELD.PATH=VALUE");
    }
    out.emplace_back(words[i].substr(0, eq), words[i].substr(eq + 1));
  }
  return out;
}

std::string resolve_job(const fs::path& set_path, const std::string& name) {
  fs::path job = name;
  if (job.is_relative() && !fs::exists(job) && fs::exists(set_path.parent_path() / job)) {
    job = set_path.parent_path() / job;
  }
  return job.string();
}

// One method per point of the grid's cartesian product, the first axis varying slowest.
void expand(const Grid& grid, ExperimentSet& set) {
  if (grid.axes.empty()) {
    throw InvalidInput("grid " + grid.prefix + " (line " + std::to_string(grid.line) +
                       "): no 'axis' line follows it");
  }
  // The product is bounded before any method is made (a few axes of many values explode).
  std::size_t points = 1;
  for (const Axis& axis : grid.axes) {
    if (axis.values.empty()) return;  // parse_axis refuses an axis without values
    points = points > limits::kMaxExperimentMethods / axis.values.size() + 1
                 ? limits::kMaxExperimentMethods + 1
                 : points * axis.values.size();
  }
  if (set.methods.size() + points > limits::kMaxExperimentMethods) {
    throw InvalidInput("grid " + grid.prefix + " (line " + std::to_string(grid.line) +
                       "): more than " + std::to_string(limits::kMaxExperimentMethods) +
                       " methods in the set with its points (the product of its axes' values)");
  }
  std::vector<std::size_t> level(grid.axes.size(), 0);
  while (true) {
    Method m;
    m.label = grid.prefix;
    m.job_path = grid.job_path;
    m.line = grid.line;
    m.overrides = grid.overrides;
    for (std::size_t a = 0; a < grid.axes.size(); ++a) {
      const Axis& axis = grid.axes[a];
      const auto& tuple = axis.values[level[a]];
      for (std::size_t k = 0; k < axis.paths.size(); ++k) m.overrides.emplace_back(axis.paths[k], tuple[k]);
      m.label += "-" + axis.name + label_safe(tuple.front());
      m.factors.emplace_back(axis.name, tuple.front());
    }
    set.methods.push_back(std::move(m));
    std::size_t a = grid.axes.size();
    while (a > 0 && ++level[a - 1] == grid.axes[a - 1].values.size()) level[--a] = 0;
    if (a == 0) break;
  }
}

// Lines (see docs/commands.md); '#' starts a comment:
//   runs N | budget EVALUATIONS | set FIELD.PATH VALUE
//   method LABEL JOB_FILE [FIELD.PATH=VALUE ...]
//   grid PREFIX JOB_FILE [FIELD.PATH=VALUE ...]
//   axis NAME FIELD.PATH[,FIELD.PATH...] VALUE[,VALUE...] ...   (belongs to the last grid)
//   stage LABEL JOB_FILE [FIELD.PATH=VALUE ...]   (each after the first seeded by the one before)
ExperimentSet read_set(const fs::path& path) {
  std::error_code size_error;
  if (fs::is_regular_file(path, size_error) &&
      fs::file_size(path, size_error) > limits::kMaxJobFileBytes && !size_error) {
    throw InvalidInput(path.string() + ": the experiment set has " +
                       std::to_string(fs::file_size(path)) + " bytes, above the limit of " +
                       std::to_string(limits::kMaxJobFileBytes) + " (4 MiB, as a job file)");
  }
  std::ifstream in(path);
  if (!in) throw InvalidInput(path.string() + ": cannot read the experiment set");
  ExperimentSet set;
  std::vector<Grid> grids;
  int last_stage = -1;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    std::istringstream words(line);
    std::vector<std::string> w;
    for (std::string word; words >> word;) w.push_back(word);
    if (w.empty()) continue;
    const std::string where = path.string() + ":" + std::to_string(number);
    if ((w[0] == "method" || w[0] == "stage") && set.methods.size() >= limits::kMaxExperimentMethods) {
      throw InvalidInput(where + ": more than " + std::to_string(limits::kMaxExperimentMethods) +
                         " methods in one experiment set");
    }
    if (w[0] == "method" && w.size() >= 3) {
      Method m{label_safe(w[1]), resolve_job(path, w[2]), number, parse_assignments(w, 3, where), {}};
      if (m.label != w[1]) throw InvalidInput(where + ": label '" + w[1] + "' may hold only A-Z a-z 0-9 _ . -");
      set.methods.push_back(std::move(m));
    } else if (w[0] == "stage" && w.size() >= 3) {
      Method m{label_safe(w[1]), resolve_job(path, w[2]), number, parse_assignments(w, 3, where), {}};
      if (m.label != w[1]) throw InvalidInput(where + ": label '" + w[1] + "' may hold only A-Z a-z 0-9 _ . -");
      m.seeded_by = last_stage;
      if (m.seeded_by >= 0) {
        for (const auto& [field, value] : m.overrides) {
          if (field.rfind("initial_population", 0) == 0) {
            throw InvalidInput(where + ": stage " + m.label + ": " + field +
                               " is set by the stage chain (from the previous stage's run "
                               "folder); change the seeding in the job file");
          }
        }
      }
      last_stage = static_cast<int>(set.methods.size());
      set.methods.push_back(std::move(m));
    } else if (w[0] == "grid" && w.size() >= 3) {
      if (label_safe(w[1]) != w[1]) throw InvalidInput(where + ": prefix '" + w[1] + "' may hold only A-Z a-z 0-9 _ . -");
      grids.push_back({w[1], resolve_job(path, w[2]), number, parse_assignments(w, 3, where), {}});
    } else if (w[0] == "axis") {
      if (grids.empty()) throw InvalidInput(where + ": 'axis' before any 'grid' line");
      if (w.size() < 4) throw InvalidInput(where + ": expected 'axis NAME FIELD.PATH VALUE VALUE ...'");
      if (label_safe(w[1]) != w[1]) throw InvalidInput(where + ": axis name '" + w[1] + "' may hold only A-Z a-z 0-9 _ . -");
      Axis axis{w[1], sim::split_on(w[2], ','), {}, number};
      for (std::size_t i = 3; i < w.size(); ++i) {
        auto tuple = sim::split_on(w[i], ',');
        if (tuple.size() != axis.paths.size()) {
          throw InvalidInput(where + ": value '" + w[i] + "' has " + std::to_string(tuple.size()) +
                             " parts for " + std::to_string(axis.paths.size()) + " field paths");
        }
        axis.values.push_back(std::move(tuple));
      }
      for (const Axis& other : grids.back().axes) {
        if (other.name == axis.name) throw InvalidInput(where + ": axis " + axis.name + " given twice");
      }
      if (std::find(set.axis_names.begin(), set.axis_names.end(), axis.name) == set.axis_names.end()) {
        set.axis_names.push_back(axis.name);
      }
      grids.back().axes.push_back(std::move(axis));
    } else if (w[0] == "set" && w.size() == 3) {
      set.common.emplace_back(w[1], w[2]);
    } else if (w[0] == "runs" && w.size() == 2) {
      set.runs = parse_count(w[1], where, 1, 1000);
    } else if (w[0] == "budget" && w.size() == 2) {
      set.budget = static_cast<std::uint64_t>(parse_count(w[1], where, 1, 2'000'000'000));
    } else {
      throw InvalidInput(where +
                         ": expected 'method LABEL JOB_FILE [PATH=VALUE ...]', 'stage LABEL "
                         "JOB_FILE [PATH=VALUE ...]', 'grid PREFIX JOB_FILE [PATH=VALUE ...]', "
                         "'axis NAME PATH VALUE ...', 'set PATH VALUE', 'runs N' or 'budget N'");
    }
  }
  for (const Grid& grid : grids) expand(grid, set);
  if (set.methods.empty()) throw InvalidInput(path.string() + ": no 'method', 'stage' or 'grid' line");
  for (std::size_t i = 0; i < set.methods.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (set.methods[i].label == set.methods[j].label) {
        throw InvalidInput(path.string() + ":" + std::to_string(set.methods[i].line) + ": method " +
                           set.methods[i].label + " given twice");
      }
    }
  }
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

// evaluations -> best over demes (the least when `minimize`), from stats.csv (columns by
// header name).
std::map<std::uint64_t, double> best_per_evaluations(const fs::path& run_dir, bool minimize) {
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
    if (!inserted) it->second = minimize ? std::min(it->second, b) : std::max(it->second, b);
  }
  return points;
}

struct MethodResult {
  std::string label;
  std::vector<std::pair<std::string, std::string>> factors;  // grid axis, value label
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


// The bests of every run whose method has `axis` at `level` (all axes when `axis` is empty).
std::vector<double> bests_at(const std::vector<MethodResult>& results,
                             const std::vector<std::pair<std::string, std::string>>& where) {
  std::vector<double> bests;
  for (const MethodResult& r : results) {
    bool match = true;
    for (const auto& condition : where) {
      if (std::find(r.factors.begin(), r.factors.end(), condition) == r.factors.end()) match = false;
    }
    if (match) bests.insert(bests.end(), r.bests.begin(), r.bests.end());
  }
  return bests;
}

double mean_of(const std::vector<double>& values) {
  double sum = 0;
  for (const double v : values) sum += v;
  return values.empty() ? std::nan("") : sum / static_cast<double>(values.size());
}

// Grid results by factor (e.g. Paper IV's mean best by p and by p_m): factors.md with the
// mean best over all runs at each level of each axis, and a two-way table of the first two
// axes; factors.csv with the one-way rows.
void write_factor_tables(const std::vector<MethodResult>& results,
                         const std::vector<std::string>& axes, const fs::path& out, bool minimize) {
  const auto levels_of = [&results](const std::string& wanted) {
    std::vector<std::string> known;
    for (const MethodResult& r : results) {
      for (const auto& [axis, level] : r.factors) {
        if (axis == wanted && std::find(known.begin(), known.end(), level) == known.end()) {
          known.push_back(level);
        }
      }
    }
    return known;
  };
  std::ostringstream md, csv;
  const char* const extreme = minimize ? "min" : "max";
  csv << "axis,level,runs,mean_best," << extreme << "_best\n";
  md << "Mean best fitness over all runs at each level of each grid axis.\n\n";
  for (const std::string& axis : axes) {
    md << "| " << axis << " | runs | mean best | " << extreme << " best |\n|---|---:|---:|---:|\n";
    for (const std::string& level : levels_of(axis)) {
      const auto bests = bests_at(results, {{axis, level}});
      const double max = bests.empty()  ? std::nan("")
                         : minimize ? *std::min_element(bests.begin(), bests.end())
                                    : *std::max_element(bests.begin(), bests.end());
      char line[200];
      std::snprintf(line, sizeof line, "| %s | %zu | %.4g | %.4g |\n", level.c_str(), bests.size(),
                    mean_of(bests), max);
      md << line;
      csv << axis << "," << level << "," << bests.size() << ","
          << coordinator::format_double(mean_of(bests), false) << ","
          << coordinator::format_double(max, false) << "\n";
    }
    md << "\n";
  }
  if (axes.size() >= 2) {
    const std::string& rows = axes[0];
    const std::string& columns = axes[1];
    const std::vector<std::string> row_levels = levels_of(rows);
    const std::vector<std::string> column_levels = levels_of(columns);
    md << "Mean best by " << rows << " (rows) and " << columns << " (columns):\n\n| " << rows << " \\ "
       << columns << " |";
    for (const std::string& c : column_levels) md << " " << c << " |";
    md << "\n|---|";
    for (std::size_t i = 0; i < column_levels.size(); ++i) md << "---:|";
    md << "\n";
    for (const std::string& r : row_levels) {
      md << "| " << r << " |";
      for (const std::string& c : column_levels) {
        char cell[48];
        std::snprintf(cell, sizeof cell, " %.4g |", mean_of(bests_at(results, {{rows, r}, {columns, c}})));
        md << cell;
      }
      md << "\n";
    }
  }
  write_text(out / "factors.md", md.str());
  write_text(out / "factors.csv", csv.str());
}

// The mean of the runs' best-so-far curves at the evaluation counts every run recorded.
std::map<std::uint64_t, double> mean_curve(const std::vector<std::map<std::uint64_t, double>>& curves) {
  std::map<std::uint64_t, double> mean;
  if (curves.empty()) return mean;
  for (const auto& [e, b] : curves.front()) {
    double sum = 0;
    bool everywhere = true;
    for (const auto& curve : curves) {
      const auto it = curve.find(e);
      if (it == curve.end()) everywhere = false; else sum += it->second;
    }
    if (everywhere) mean[e] = sum / static_cast<double>(curves.size());
  }
  return mean;
}

enum class RunState {
  kFresh,      // nothing there
  kDone,       // finished with exactly this job: reuse its results
  kResumable,  // interrupted with a checkpoint of exactly this job: resume it
  kStale,      // something else (another job, or no checkpoint): start again
};

// An experiment can be stopped and started again: finished runs are kept, interrupted ones
// resume from their checkpoint, anything that was run with a different job starts over.
RunState run_state(const fs::path& run_dir, const proto::JobSpec& spec) {
  if (!fs::exists(run_dir)) return RunState::kFresh;
  try {
    std::ifstream job_in(run_dir / "job.textproto");
    std::ostringstream text;
    text << job_in.rdbuf();
    const bool same_job =
        job_in && google::protobuf::util::MessageDifferencer::Equals(
                      coordinator::parse_job_text(text.str(), (run_dir / "job.textproto").string()), spec);
    std::ifstream summary_in(run_dir / "summary.json");
    std::ostringstream summary;
    summary << summary_in.rdbuf();
    if (same_job && summary.str().find("\"state\": \"DONE\"") != std::string::npos) return RunState::kDone;
    const auto checkpoint = coordinator::RunFolder::read_checkpoint(run_dir);
    if (checkpoint && google::protobuf::util::MessageDifferencer::Equals(checkpoint->spec(), spec)) {
      return RunState::kResumable;
    }
  } catch (const coordinator::CorruptCheckpoint& error) {
    // Its results are not thrown away on a damaged file: the user decides.
    throw InvalidInput("evo experiment: " + std::string(error.what()) + "; remove " +
                       run_dir.string() + " to run it again");
  } catch (const std::exception& error) {
    spdlog::warn("evo experiment: {}: {}; starting that run again", run_dir.string(), error.what());
  }
  return RunState::kStale;
}

}  // namespace

int experiment_command(int argc, char** argv) {
  SignalWatcher signals;
  const Args args = parse_command_line("experiment", argc, argv);
  if (args.positional().size() != 1) {
    throw InvalidInput("usage: evo experiment SET [--workers N] [--out DIR] [--window N] [--quiet] [--dry-run]");
  }
  const fs::path set_path = args.positional()[0];
  const ExperimentSet set = read_set(set_path);
  LocalRunOptions local;
  local.workers = args.integer("workers", 2);
  local.window = args.integer("window", 8);
  local.quiet = args.flag("quiet");
  const fs::path out = args.value_or("out", "experiments/" + set_path.stem().string());
  // Load every job first: a bad file or override fails before any run starts.
  std::vector<coordinator::LoadedJob> jobs;
  std::vector<proto::InitialPopulationSpec> seeds;  // a later stage's, as its job gives it
  for (const Method& m : set.methods) {
    const std::string where = set_path.string() + ":" + std::to_string(m.line);
    if (!fs::exists(m.job_path)) throw InvalidInput(where + ": job file " + m.job_path + " not found");
    // A later stage's seed comes from the previous stage's runs: validate the job without it
    // and keep its initial_population for the runs.
    proto::InitialPopulationSpec seed;
    const coordinator::JobEdit take_seed = [&](proto::JobSpec& spec) {
      if (!spec.initial_population().from_run().empty() && spec.initial_population().genome_file().empty()) {
        seed = spec.initial_population();
        spec.clear_initial_population();
      }
    };
    coordinator::LoadedJob job = coordinator::load_job(
        m.job_path, sim::process_problems(), m.seeded_by >= 0 ? take_seed : coordinator::JobEdit{});
    if (m.seeded_by >= 0 && seed.from_run().empty()) {
      throw InvalidInput(where + ": stage " + m.label + ": " + m.job_path +
                         " has no initial_population.from_run: a stage after the first says in "
                         "its job how the previous stage (" + set.methods[m.seeded_by].label +
                         ") seeds it (from_run with whole_population, or with randomise)");
    }
    seeds.push_back(seed);
    try {
      for (const auto& [field, value] : set.common) coordinator::set_job_field(job.spec, field, value);
      for (const auto& [field, value] : m.overrides) coordinator::set_job_field(job.spec, field, value);
      if (set.budget > 0) job.spec.mutable_budget()->set_evaluations(set.budget);
      coordinator::resolve_initial_population(job.spec, sim::process_problems());
      job.schema = coordinator::validate_job(job.spec, sim::process_problems());
    } catch (const InvalidInput& error) {
      throw InvalidInput(where + ": " + m.label + ": " + error.what());
    }
    if (!jobs.empty() && job.spec.problem().minimize() != jobs.front().spec.problem().minimize()) {
      throw InvalidInput(where + ": " + m.label + ": problem.minimize differs from " +
                         set.methods.front().label + "'s: one table ranks one way");
    }
    jobs.push_back(std::move(job));
  }
  // A set of minimised jobs tabulates the least bests ("min best"), else the greatest.
  const bool minimize = !jobs.empty() && jobs.front().spec.problem().minimize();
  const char* const extreme = minimize ? "min" : "max";
  if (args.flag("dry-run")) {
    // The set is valid: list what it would run.
    for (std::size_t i = 0; i < set.methods.size(); ++i) {
      const int from = set.methods[i].seeded_by;
      std::printf("%s %s x %ld runs, %llu evaluations each%s\n", set.methods[i].label.c_str(),
                  jobs[i].spec.problem().name().c_str(), set.runs,
                  static_cast<unsigned long long>(jobs[i].spec.budget().evaluations()),
                  from < 0 ? "" : (", seeded from " + set.methods[from].label + "'s runs").c_str());
    }
    return kExitOk;
  }
  spdlog::info("evo experiment: {} methods x {} runs", set.methods.size(), set.runs);
  std::vector<MethodResult> results;
  for (std::size_t i = 0; i < set.methods.size(); ++i) {
    MethodResult result;
    result.label = set.methods[i].label;
    result.factors = set.methods[i].factors;
    std::vector<std::map<std::uint64_t, double>> curves;
    for (long seed = 1; seed <= set.runs; ++seed) {
      coordinator::LoadedJob job = jobs[i];
      const std::string seed_dir = "seed" + std::to_string(seed);
      if (const int from = set.methods[i].seeded_by; from >= 0) {
        const fs::path previous = out / set.methods[from].label / seed_dir;
        proto::InitialPopulationSpec& initial = *job.spec.mutable_initial_population();
        initial = seeds[i];
        initial.set_from_run(previous.string());
        initial.clear_genome();
        initial.clear_population();
        try {
          coordinator::resolve_initial_population(job.spec, sim::process_problems());
          job.schema = coordinator::validate_job(job.spec, sim::process_problems());
        } catch (const InvalidInput& error) {
          throw InvalidInput(set_path.string() + ":" + std::to_string(set.methods[i].line) + ": stage " +
                             result.label + ": " + error.what());
        }
      }
      job.spec.set_seed(static_cast<std::uint64_t>(seed));
      job.spec.set_name(job.spec.name() + "-" + result.label + "-s" + std::to_string(seed));
      const fs::path run_dir = out / result.label / seed_dir;
      const RunState state = run_state(run_dir, job.spec);
      if (state == RunState::kDone) {
        spdlog::info("evo experiment: {} run {}/{} already done in {}", result.label, seed, set.runs,
                     run_dir.string());
      } else {
        LocalRunOptions this_run = local;
        this_run.resume = state == RunState::kResumable;
        if (state == RunState::kStale) fs::remove_all(run_dir);
        spdlog::info("evo experiment: {} run {}/{} -> {}{}", result.label, seed, set.runs,
                     run_dir.string(), this_run.resume ? " (resumed from its checkpoint)" : "");
        const proto::JobStatus status = run_local(job, run_dir, this_run, signals);
        if (status.state() != proto::JobStatus::DONE) {
          spdlog::error("evo experiment: {} seed {} did not finish; run the same command again to "
                        "continue from here", result.label, seed);
          return kExitFailed;
        }
      }
      result.bests.push_back(summary_best(run_dir));
      curves.push_back(best_per_evaluations(run_dir, minimize));
    }
    result.mean_curve = mean_curve(curves);
    results.push_back(std::move(result));
  }

  fs::create_directories(out);
  std::ostringstream csv, md;
  csv << "method,runs,mean_best," << extreme << "_best,ci95_half_width\n";
  md << "| method | runs | mean best | " << extreme
     << " best | 95% CI half-width |\n|---|---:|---:|---:|---:|\n";
  for (const MethodResult& r : results) {
    const auto n = static_cast<long>(r.bests.size());
    double sum = 0;
    for (const double b : r.bests) sum += b;
    const double mean = sum / static_cast<double>(n);
    const double max = minimize ? *std::min_element(r.bests.begin(), r.bests.end())
                                : *std::max_element(r.bests.begin(), r.bests.end());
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
  if (!set.axis_names.empty()) {
    write_factor_tables(results, set.axis_names, out, minimize);
  }
  spdlog::info("evo experiment: wrote {}, {} and {}", (out / "table.md").string(),
               (out / "table.csv").string(), (out / "best_vs_evaluations.svg").string());
  std::fputs(md.str().c_str(), stdout);
  return kExitOk;
}

}  // namespace evo::cli
