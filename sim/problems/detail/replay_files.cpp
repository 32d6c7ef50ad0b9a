#include "sim/problems/detail/replay_files.hpp"

#include <cmath>
#include <stdexcept>

#include "sim/time_plot.hpp"

namespace evo::sim::detail {

std::string json_number(double value) { return std::isfinite(value) ? exact_number(value) : "null"; }

void write_replay_files(const std::filesystem::path& out_dir, const std::string& stem,
                        const std::string& problem, std::uint64_t seed,
                        const algorithms::Evaluation& evaluation,
                        const std::function<void(std::ostream&)>& write_csv,
                        const std::function<void(std::ostream&)>& write_svg) {
  std::error_code error;
  std::filesystem::create_directories(out_dir, error);
  if (error) throw std::runtime_error("cannot create " + out_dir.string() + ": " + error.message());
  write_text_file(out_dir / (stem + ".csv"), write_csv);
  write_text_file(out_dir / (stem + ".svg"), write_svg);
  write_text_file(out_dir / (stem + ".json"), [&](std::ostream& json) {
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
