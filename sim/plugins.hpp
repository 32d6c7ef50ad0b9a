#pragma once
// Problem plugins: shared libraries that add problems to a process's registry
// (include/evo/plugin.hpp is what a plugin sees; docs/plugins.md the user's guide).
//
// Which plugins a process loads: the entries of EVO_PLUGIN_PATH (colon-separated; a file is
// one plugin, a folder every *.so in it, in name order), and every `--plugin PATH` of the
// command line, which the evo command appends to EVO_PLUGIN_PATH so that the worker processes
// it starts load the same ones.
//
// Loading checks a plugin before running its code: it must export evo_plugin_info and
// evo_plugin_register (EVO_PROBLEM_PLUGIN), and its record must match this build's evo
// version, plugin ABI and protobuf version; then its problems are registered all or none, and
// a name already taken (by evo or another plugin) is an error naming both. Every failure is an
// InvalidInput naming the file; a loaded library stays loaded for the process's life.

#include <string>
#include <vector>

#include "algorithms/problem.hpp"

namespace evo::sim {

/// Loads the plugin at `path` and adds its problems to `registry`, each recorded with the
/// origin "FILE (NAME, evo VERSION)". Loading the same file twice adds nothing the second time.
/// @throws InvalidInput naming the file: not found, not a shared library, not an evo plugin,
/// built against another evo (both versions named), its registration threw, a name taken.
void load_plugin(const std::string& path, algorithms::ProblemRegistry& registry);

/// The plugin files that EVO_PLUGIN_PATH names (folders expanded), in order.
/// @throws InvalidInput for an entry that does not exist.
std::vector<std::string> plugin_path_entries(const std::string& plugin_path);

/// The process's registry: the built-in problems and every plugin of EVO_PLUGIN_PATH, built
/// at the first call. @throws InvalidInput (at every call) if a plugin cannot be loaded.
const algorithms::ProblemRegistry& process_problems();

}  // namespace evo::sim
