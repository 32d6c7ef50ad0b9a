#pragma once
// Plots of a run, drawn from the run folder's own files (so a resumed run plots as one run):
// fitness.svg, best and mean fitness per deme against evaluations, with a tick under the
// axis at every migration. Plain SVG, no network, viewable in any browser.

#include <filesystem>
#include <string>

namespace evo::coordinator {

/// Renders stats.csv and migrations.csv of `run_dir` as an SVG document.
std::string fitness_plot_svg(const std::filesystem::path& run_dir, const std::string& title);

/// Writes `run_dir`/fitness.svg. Returns false (and writes nothing) without enough data.
bool write_fitness_plot(const std::filesystem::path& run_dir, const std::string& title);

}  // namespace evo::coordinator
