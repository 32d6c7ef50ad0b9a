#include "cli/environment.hpp"

#include <spdlog/spdlog.h>

#include <charconv>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <string_view>

#include "algorithms/contracts.hpp"

namespace evo::cli {
namespace {

// Values are echoed in messages up to this length.
constexpr std::size_t kShown = 160;

std::string shown(std::string_view value) {
  return std::string(value.substr(0, kShown)) + (value.size() > kShown ? "..." : "");
}

// The variable's value, or empty when it is unset.
std::string_view env(const char* name) {
  const char* value = std::getenv(name);
  return value == nullptr ? std::string_view() : std::string_view(value);
}

void require_folder(const char* name, const std::string& what) {
  const std::string_view value = env(name);
  if (value.empty()) return;
  std::error_code error;
  if (!std::filesystem::is_directory(std::string(value), error)) {
    throw InvalidInput(std::string(name) + ": '" + shown(value) + "' is not a folder (" + what +
                       ")");
  }
}

bool valid_identity(std::string_view name) {
  if (name.empty() || name.size() > 64) return false;
  for (const char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '-' || c == '_';
    if (!ok) return false;
  }
  return true;
}

}  // namespace

void check_environment(bool uses_dds) {
  if (const std::string_view level = env("EVO_LOG_LEVEL"); !level.empty()) {
    const auto parsed = spdlog::level::from_str(std::string(level));
    if (parsed == spdlog::level::off && level != "off") {  // from_str answers off when unknown
      throw InvalidInput("EVO_LOG_LEVEL: '" + shown(level) +
                         "' is not a log level (trace, debug, info, warn, error, critical, off)");
    }
  }
  for (std::string_view rest = env("EVO_PLUGIN_PATH"); !rest.empty();) {
    const std::size_t colon = rest.find(':');
    const std::string entry(rest.substr(0, colon));
    rest = colon == std::string_view::npos ? std::string_view() : rest.substr(colon + 1);
    std::error_code error;
    if (!entry.empty() && !std::filesystem::exists(entry, error)) {
      throw InvalidInput("EVO_PLUGIN_PATH: '" + shown(entry) +
                         "' does not exist (colon-separated plugin files or folders of *.so)");
    }
  }
  require_folder("EVO_DATA_DIR", "the folder of arenas and models, e.g. examples/");
  require_folder("EVO_PYTHON_DIR", "the folder holding evo_evaluator.py");
  if (!uses_dds) return;
  if (const std::string_view domain = env("EVO_DDS_DOMAIN"); !domain.empty()) {
    int value = -1;
    const auto [end, error] = std::from_chars(domain.data(), domain.data() + domain.size(), value);
    if (error != std::errc() || end != domain.data() + domain.size() || value < 0 || value > 230) {
      throw InvalidInput("EVO_DDS_DOMAIN: '" + shown(domain) +
                         "' is not a DDS domain id (an integer from 0 to 230; unset: 0)");
    }
  }
  // CYCLONEDDS_URI is a comma-separated list of file://PATH and inline <CycloneDDS> XML;
  // Cyclone DDS checks the XML, evo that every named file is there.
  for (std::string_view rest = env("CYCLONEDDS_URI"); !rest.empty();) {
    if (rest.front() == '<') break;  // inline XML (it may hold commas)
    const std::size_t comma = rest.find(',');
    std::string_view part = rest.substr(0, comma);
    rest = comma == std::string_view::npos ? std::string_view() : rest.substr(comma + 1);
    while (!part.empty() && part.front() == ' ') part.remove_prefix(1);
    if (part.rfind("file://", 0) != 0) continue;
    const std::string path(part.substr(7));
    std::error_code error;
    if (!std::filesystem::is_regular_file(path, error)) {
      throw InvalidInput("CYCLONEDDS_URI: '" + shown(path) +
                         "' is not a file (file://PATH of a Cyclone DDS configuration, or inline "
                         "<CycloneDDS> XML; unset: loopback, this host only)");
    }
  }
  require_folder("EVO_DDS_SECURITY", "the secure-mode folder made by deploy/security/make-identities.sh");
  if (const std::string_view identity = env("EVO_DDS_IDENTITY");
      !identity.empty() && !valid_identity(identity)) {
    throw InvalidInput("EVO_DDS_IDENTITY: '" + shown(identity) +
                       "' is not an identity name (1 to 64 letters, digits, - and _, e.g. worker1)");
  }
  require_folder("EVO_DDS_SECURITY_PLUGINS", "the folder of Cyclone DDS's security plugins");
}

}  // namespace evo::cli
