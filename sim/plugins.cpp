#include "sim/plugins.hpp"

#include <dlfcn.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <optional>

#include "algorithms/contracts.hpp"
#include "evo/plugin.hpp"
#include "sim/problems/builtin.hpp"

namespace evo::sim {
namespace {

using InfoFunction = const PluginInfo* (*)();
using RegisterFunction = void (*)(algorithms::ProblemRegistry&);

std::string versions(std::uint32_t abi, const std::string& version, std::uint32_t protobuf) {
  return "evo " + version + " (plugin ABI " + std::to_string(abi) + ", protobuf " +
         std::to_string(protobuf) + ")";
}

// dlerror() is per thread and consumed by reading; never null after a failure we saw.
std::string last_dl_error() {
  const char* text = ::dlerror();
  return text != nullptr ? text : "unknown error";
}

}  // namespace

void load_plugin(const std::string& path, algorithms::ProblemRegistry& registry) {
  std::error_code error;
  const std::filesystem::path file = std::filesystem::canonical(path, error);
  if (error || !std::filesystem::is_regular_file(file)) {
    throw InvalidInput("plugin " + path + ": no such file");
  }
  const std::string where = "plugin " + file.string();
  // RTLD_NOW: a plugin that needs symbols this evo lacks (built against another one) fails
  // here with the symbol named, not later in the middle of a job.
  void* handle = ::dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) {
    throw InvalidInput(where + ": cannot load it: " + last_dl_error() +
                       " (a plugin built against another evo, or a library it needs is missing?)");
  }
  const auto info_function =
      reinterpret_cast<InfoFunction>(::dlsym(handle, "evo_plugin_info"));
  const auto register_function =
      reinterpret_cast<RegisterFunction>(::dlsym(handle, "evo_plugin_register"));
  if (info_function == nullptr || register_function == nullptr) {
    throw InvalidInput(where +
                       ": not an evo plugin (it exports no evo_plugin_info/evo_plugin_register; "
                       "write its entry point with EVO_PROBLEM_PLUGIN from <evo/plugin.hpp>)");
  }
  const PluginInfo* info = info_function();
  if (info == nullptr || info->evo_version == nullptr || info->name == nullptr) {
    throw InvalidInput(where + ": its evo_plugin_info record is empty");
  }
  const std::string theirs = versions(info->abi, info->evo_version, info->protobuf);
  const std::string ours = versions(EVO_PLUGIN_ABI, EVO_VERSION, GOOGLE_PROTOBUF_VERSION);
  if (theirs != ours) {
    throw InvalidInput(where + " (" + info->name + ") was built against " + theirs +
                       "; this is " + ours + ": rebuild the plugin against this evo");
  }
  const std::string origin =
      file.filename().string() + " (" + info->name + ", evo " + info->evo_version + ")";
  algorithms::ProblemRegistry added;
  try {
    register_function(added);
  } catch (const std::exception& thrown) {
    throw InvalidInput(where + ": its registration failed: " + thrown.what());
  } catch (...) {
    throw InvalidInput(where + ": its registration failed with an unknown exception");
  }
  const auto problems = added.list();
  if (problems.empty()) throw InvalidInput(where + ": it registers no problem");
  // The same file named twice (a --plugin also on EVO_PLUGIN_PATH) is loaded once.
  if (registry.origin(problems.front().first) == origin) return;
  registry.merge(added, origin);
}

std::vector<std::string> plugin_path_entries(const std::string& plugin_path) {
  std::vector<std::string> files;
  std::size_t start = 0;
  while (start <= plugin_path.size()) {
    const std::size_t end = std::min(plugin_path.find(':', start), plugin_path.size());
    const std::string entry = plugin_path.substr(start, end - start);
    start = end + 1;
    if (entry.empty()) continue;
    std::error_code error;
    if (std::filesystem::is_directory(entry, error)) {
      std::vector<std::string> in_folder;
      for (const auto& item : std::filesystem::directory_iterator(entry, error)) {
        if (item.is_regular_file() && item.path().extension() == ".so") {
          in_folder.push_back(item.path().string());
        }
      }
      std::sort(in_folder.begin(), in_folder.end());
      files.insert(files.end(), in_folder.begin(), in_folder.end());
    } else if (std::filesystem::exists(entry, error)) {
      files.push_back(entry);
    } else {
      throw InvalidInput("plugin " + entry + ": no such file or folder (EVO_PLUGIN_PATH or --plugin)");
    }
  }
  return files;
}

const algorithms::ProblemRegistry& process_problems() {
  static std::once_flag once;
  static algorithms::ProblemRegistry registry;
  static std::optional<std::string> failure;
  std::call_once(once, [] {
    register_builtin_problems(registry);
    try {
      const char* path = std::getenv("EVO_PLUGIN_PATH");
      for (const auto& file : plugin_path_entries(path != nullptr ? path : "")) {
        load_plugin(file, registry);
      }
    } catch (const InvalidInput& error) {
      failure = error.what();
    }
  });
  if (failure) throw InvalidInput(*failure);
  return registry;
}

}  // namespace evo::sim
