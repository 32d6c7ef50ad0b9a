#include "coordinator/progress.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "coordinator/run_folder.hpp"

namespace evo::coordinator {

void RateMeter::update(double now, std::uint64_t evaluations) {
  if (now - time_ >= 0.5 || time_ == 0.0) {
    if (time_ > 0.0) rate_ = static_cast<double>(evaluations - evaluations_) / (now - time_);
    evaluations_ = evaluations;
    time_ = now;
  }
}

double RateMeter::eta(std::uint64_t budget, std::uint64_t evaluations) const {
  return (budget > 0 && rate_ > 0)
             ? static_cast<double>(budget - std::min(budget, evaluations)) / rate_
             : -1.0;
}

std::string progress_json(const Progress& progress) {
  std::ostringstream line;
  line << "{\"wall_seconds\":" << format_double(progress.wall_seconds, true)
       << ",\"evaluations\":" << progress.evaluations
       << ",\"evals_per_second\":" << format_double(progress.evals_per_second, true)
       << ",\"eta_seconds\":" << format_double(progress.eta_seconds, true)
       << ",\"workers\":" << progress.workers << ",\"outstanding\":" << progress.outstanding
       << ",\"best\":" << format_double(progress.best, true) << "}";
  return line.str();
}

std::string checkpoint_progress_json(std::uint64_t evaluations) {
  return "{\"checkpoint\":true,\"evaluations\":" + std::to_string(evaluations) + "}";
}

std::string progress_text(const std::string& job, const Progress& progress, std::uint64_t budget,
                          const google::protobuf::RepeatedPtrField<proto::DemeStats>& demes) {
  std::ostringstream text;
  text << job << ": " << progress.evaluations;
  if (budget > 0) {
    text << "/" << budget << " ("
         << std::round(1000.0 * static_cast<double>(progress.evaluations) /
                       static_cast<double>(budget)) /
                10.0
         << "%)";
  }
  text << " " << std::lround(progress.evals_per_second) << " ev/s";
  if (progress.eta_seconds >= 0) text << " ETA " << std::lround(progress.eta_seconds) << " s";
  text << " | workers " << progress.workers << " |";
  for (const auto& deme : demes) {
    char buf[96];
    std::snprintf(buf, sizeof buf, " d%u %.4g/%.4g", deme.deme(), deme.best(), deme.mean());
    text << buf;
  }
  return text.str();
}

}  // namespace evo::coordinator
