#include "sim/problems/detail/replay_files.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>

namespace evo::sim::detail {
namespace {

void write_file(const std::filesystem::path& path, const std::function<void(std::ostream&)>& write) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path.string());
  write(out);
  out.close();
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

}  // namespace

std::string json_number(double value) {
  if (!std::isfinite(value)) return "null";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", value);
  return buf;
}

void write_replay_files(const std::filesystem::path& out_dir, const std::string& stem,
                        const std::string& problem, std::uint64_t seed,
                        const algorithms::Evaluation& evaluation,
                        const std::function<void(std::ostream&)>& write_csv,
                        const std::function<void(std::ostream&)>& write_svg) {
  std::error_code error;
  std::filesystem::create_directories(out_dir, error);
  if (error) throw std::runtime_error("cannot create " + out_dir.string() + ": " + error.message());
  write_file(out_dir / (stem + ".csv"), write_csv);
  write_file(out_dir / (stem + ".svg"), write_svg);
  write_file(out_dir / (stem + ".json"), [&](std::ostream& json) {
    json << "{\"problem\":\"" << problem << "\",\"seed\":" << seed
         << ",\"fitness\":" << json_number(evaluation.fitness) << ",\"measures\":{";
    bool first = true;
    for (const auto& [key, value] : evaluation.measures) {
      json << (first ? "" : ",") << '"' << key << "\":" << json_number(value);
      first = false;
    }
    json << "}}\n";
  });
}

}  // namespace evo::sim::detail
