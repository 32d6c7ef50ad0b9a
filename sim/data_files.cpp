#include "sim/data_files.hpp"

#include <cstdlib>
#include <filesystem>
#include <system_error>
#include <vector>

#include "algorithms/contracts.hpp"

namespace evo::sim {
namespace {

std::filesystem::path executable_dir() {
  std::error_code error;
  const auto path = std::filesystem::read_symlink("/proc/self/exe", error);
  return error ? std::filesystem::path() : path.parent_path();
}

}  // namespace

std::string find_data_file(const std::string& name, const std::string& kind) {
  namespace fs = std::filesystem;
  if (fs::path(name).is_absolute() || fs::exists(name)) return name;
  std::vector<fs::path> roots;
  if (const char* dir = std::getenv("EVO_DATA_DIR"); dir != nullptr && *dir != '\0') {
    roots.emplace_back(dir);
  }
  const fs::path exe = executable_dir();
  if (!exe.empty()) {
    roots.push_back(exe / ".." / "share" / "evo");
    roots.push_back(exe / ".." / "examples");
    roots.push_back(exe / ".." / ".." / "examples");
  }
#ifdef EVO_SOURCE_DATA_DIR
  roots.emplace_back(EVO_SOURCE_DATA_DIR);
#endif
  std::string tried;
  for (const fs::path& root : roots) {
    const fs::path candidate = root / name;
    std::error_code error;
    if (fs::is_regular_file(candidate, error)) return candidate.lexically_normal().string();
    tried += (tried.empty() ? "" : ", ") + candidate.string();
  }
  throw InvalidInput(kind + " '" + name + "' not found (looked in: " + tried +
                     "; set EVO_DATA_DIR or give a full path)");
}

}  // namespace evo::sim
