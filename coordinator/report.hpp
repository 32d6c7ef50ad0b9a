#pragma once
// The run folder's HTML report (report.html): one self-contained page, no network, drawn
// from the run folder's own files so a resumed run reports as one run.
//
// Sections (element ids, for scripts and tests): #summary (the job's figures from
// summary.json), #fitness (best and mean fitness per deme against evaluations, the
// fitness.svg plot), #migrations (every migration as an arrow between deme lanes over
// evaluations, and a from/to count table), #workers (utilisation over time from workers.csv:
// workers present and their mean load; a table per worker: host, tasks done, failed, results
// applied, mean load), #best (best.textproto) and, if the run has a replay picture, #replay.

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace evo::coordinator {

/// The report of `run_dir` as an HTML document ("" if the folder has no stats yet).
std::string html_report(const std::filesystem::path& run_dir, const std::string& title);

/// The "key": value pairs of a summary.json text's top-level object, in file order, strings
/// unquoted; keys whose values are objects or arrays (and the lines those span) are skipped.
std::vector<std::pair<std::string, std::string>> summary_fields(const std::string& json);

/// Writes `run_dir`/report.html. Returns false (and writes nothing) without stats.
bool write_html_report(const std::filesystem::path& run_dir, const std::string& title);

}  // namespace evo::coordinator
