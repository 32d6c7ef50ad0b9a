#pragma once
// Data files (arenas, robot model files) named by relative paths in job files are looked
// up in one place, so every problem finds them the same way: a name that is absolute or
// exists as given is used as it is; otherwise it is searched, in order, in $EVO_DATA_DIR,
// <executable>/../share/evo, <executable>/../examples, <executable>/../../examples (a build
// tree) and the source tree's examples/ (compile definition EVO_SOURCE_DATA_DIR). The
// shipped data files sit with the paper that uses them, so their names start with its
// examples folder: "cpg/models/biped14.model", "uf/arenas/apartment.arena",
// "cpg/signals/hip.signal", "gaits/genomes/kondo17_best.textproto" (installed the same way
// under share/evo).

#include <string>

namespace evo::sim {

/// Finds the data file `name` (see the file comment); `kind` names it in the error, e.g.
/// "arena file" or "model file".
/// @throws InvalidInput "<kind> '<name>' not found (looked in: ...; set EVO_DATA_DIR or give
/// a full path)".
std::string find_data_file(const std::string& name, const std::string& kind = "data file");

}  // namespace evo::sim
