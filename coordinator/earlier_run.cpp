#include "coordinator/earlier_run.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string_view>

#include "coordinator/checkpoint_file.hpp"

#include "coordinator/job_file.hpp"
#include "coordinator/run_folder.hpp"

namespace evo::coordinator {

namespace fs = std::filesystem;

namespace {

// The files of run_folder.hpp's layout, plus the fitness plot.
constexpr std::array<std::string_view, 13> kRunFiles = {
    "job.textproto", "stats.csv",   "stats.jsonl",    "migrations.csv", "progress.jsonl",
    "workers.csv",   "report.html", "fitness.svg",    "best.textproto", "summary.json",
    kCheckpointFile, kPreviousCheckpointFile, kRefusedCheckpointFile};
// The replay of the best genome writes best_path.svg, best_path.csv, best_path_joints.svg...
constexpr std::string_view kReplayPrefix = "best_path";

// A run file, or the temporary "<run file>.tmp" of an atomic write a kill interrupted.
bool is_run_file(std::string name) {
  constexpr std::string_view kTemporary = ".tmp";
  if (name.size() > kTemporary.size() && name.compare(name.size() - kTemporary.size(), kTemporary.size(), kTemporary) == 0) {
    name.resize(name.size() - kTemporary.size());
  }
  return std::find(kRunFiles.begin(), kRunFiles.end(), name) != kRunFiles.end() ||
         name.rfind(kReplayPrefix, 0) == 0;
}

bool is_shard_name(const std::string& name) {
  return name.size() > 1 && name[0] == 's' &&
         std::all_of(name.begin() + 1, name.end(), [](unsigned char c) { return std::isdigit(c) != 0; });
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The run files directly in `folder`, in name order.
std::vector<fs::path> run_files_in(const fs::path& folder) {
  std::vector<fs::path> found;
  std::error_code ec;
  for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
    if (it->is_regular_file(ec) && is_run_file(it->path().filename().string())) found.push_back(it->path());
  }
  std::sort(found.begin(), found.end());
  return found;
}

// The string value of a top-level `"key": "value"` of summary.json, or "".
std::string summary_string(const std::string& summary, const std::string& key) {
  const std::string start = "\"" + key + "\": \"";
  const auto at = summary.find(start);
  if (at == std::string::npos) return "";
  const auto end = summary.find('"', at + start.size());
  return end == std::string::npos ? "" : summary.substr(at + start.size(), end - at - start.size());
}

}  // namespace

EarlierRun find_earlier_run(const fs::path& folder) {
  EarlierRun earlier;
  earlier.folder = folder;
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) return earlier;
  earlier.entries = run_files_in(folder);
  for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
    if (it->is_directory(ec) && is_shard_name(it->path().filename().string()) &&
        !run_files_in(it->path()).empty()) {
      earlier.entries.push_back(it->path());
    }
  }
  std::sort(earlier.entries.begin(), earlier.entries.end());
  if (earlier.empty()) return earlier;

  try {
    if (fs::exists(folder / "job.textproto")) {
      earlier.spec = parse_job_text(read_text(folder / "job.textproto"), (folder / "job.textproto").string());
    }
  } catch (const std::exception&) {
    // A job file this build cannot read (another version's, a missing plugin's): no spec.
  }
  try {
    if (const auto checkpoint = RunFolder::read_checkpoint(folder)) {
      earlier.checkpoint_evaluations = checkpoint->evaluations();
      if (!earlier.spec) earlier.spec = checkpoint->spec();
    }
  } catch (const std::exception&) {
    earlier.checkpoint_damaged = true;  // the run is still there; it cannot be resumed
  }
  const std::string summary = read_text(folder / "summary.json");
  earlier.state = summary_string(summary, "state");
  earlier.job = earlier.spec ? earlier.spec->name() : summary_string(summary, "job");
  return earlier;
}

std::string EarlierRun::describe() const {
  std::string text = "a run";
  if (!job.empty()) text += " of job " + job;
  std::vector<std::string> facts;
  if (!state.empty()) facts.push_back(state);
  if (checkpoint_evaluations) {
    facts.push_back("checkpoint at " + std::to_string(*checkpoint_evaluations) + " evaluations");
  } else if (checkpoint_damaged) {
    facts.push_back("checkpoint damaged");
  } else if (state.empty()) {
    facts.push_back("no checkpoint");
  }
  if (!facts.empty()) {
    text += " (";
    for (std::size_t i = 0; i < facts.size(); ++i) text += (i ? ", " : "") + facts[i];
    text += ")";
  }
  return text;
}

std::string earlier_run_refusal(const EarlierRun& earlier) {
  return "run folder " + earlier.folder.string() + " holds " + earlier.describe() +
         ": --resume continues it, --overwrite replaces it (removing its " +
         std::to_string(earlier.entries.size()) +
         " files and folders, nothing else), or --run-dir names another folder";
}

void remove_earlier_run(const EarlierRun& earlier) {
  for (const fs::path& entry : earlier.entries) {
    std::error_code ec;
    fs::remove_all(entry, ec);
    if (ec) throw std::runtime_error("--overwrite: cannot remove " + entry.string() + ": " + ec.message());
  }
}

}  // namespace evo::coordinator
