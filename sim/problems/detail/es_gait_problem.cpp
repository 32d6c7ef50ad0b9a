#include "sim/problems/detail/es_gait_problem.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <utility>
#include <vector>

#include "algorithms/contracts.hpp"
#include "sim/gait_recording.hpp"
#include "sim/problems/detail/gait_replay.hpp"
#include "sim/problems/detail/replay_files.hpp"
#include "sim/robots/elvina12.hpp"

namespace evo::sim::detail {
namespace {

constexpr double kDegrees = 180.0 / std::numbers::pi;

std::vector<std::int64_t> genes_of(const proto::Genome& genome) {
  return {genome.integer().values().begin(), genome.integer().values().end()};
}

}  // namespace

double paper1_score(double d0, double df, double t, double theta, double theta_max) {
  EVO_DEMAND(t > 0.0 && theta_max > 0.0);
  const double f = std::max(0.0, 1.0 - std::abs(theta) / theta_max);
  const double v = (d0 - df) / t;
  const double s =
      (df * (f - 1.0) + kPaper1RawFar - kPaper1RawNear * f) / (kPaper1RawFar - kPaper1RawNear);
  return v * s;
}

double paper1_raw_range(double distance, const EsGaitSensors& sensors) {
  const double w = (distance - sensors.range_min) / (sensors.range_max - sensors.range_min);
  return std::clamp(kPaper1RawNear + (kPaper1RawFar - kPaper1RawNear) * w, kPaper1RawNear,
                    kPaper1RawFar);
}

EsGaitProblem::EsGaitProblem(ArticulatedModel model, EsGaitSettings settings)
    : model_(std::move(model)),
      mapping_(elvina12::servo_mapping(model_)),
      settings_(std::move(settings)) {
  // Paper I: the search range of each gene type is centred on the hand-coded gene.
  schema_.set_kind(proto::GenomeSchema::INT_VECTOR);
  const std::vector<std::int64_t> hand = elvina12::hand_coded_genes();
  for (std::size_t i = 0; i < hand.size(); ++i) {
    const int slot = static_cast<int>(i) % elvina12::kGenesPerState;
    const int radius = slot < elvina12::kServos    ? settings_.servo_radius
                       : slot == elvina12::kServos ? settings_.speed_radius
                                                   : settings_.delay_radius;
    const auto gene = static_cast<int>(hand[i]);
    schema_.add_lower(std::max(0, gene - radius));
    schema_.add_upper(std::min(elvina12::kMaxValue, gene + radius));
  }
  representation_ = std::make_unique<const algorithms::VectorRepresentation>(
      schema_, proto::VectorVariationSpec{});
}

GaitWalkResult EsGaitProblem::trial(const proto::Genome& genome, std::uint64_t seed,
                                    const GaitWalkObserver& observer) const {
  representation_->validate(genome);
  const std::vector<std::int64_t> genes = genes_of(genome);
  GaitTiming board = settings_.walk.timing;
  board.max_states = settings_.cycles * elvina12::kStates;
  GaitWalkSettings walk = settings_.walk;
  walk.distance = std::numeric_limits<double>::infinity();  // the wall stops nothing
  const auto timing = elvina12::state_timing(genes);
  return walk_playback(model_, mapping_,
                       GaitPlayback(elvina12::gait_states(genes), mapping_, board, timing), walk,
                       seed, observer);
}

algorithms::Evaluation EsGaitProblem::score(const GaitWalkResult& walk) const {
  const EsGaitSensors& sensors = settings_.sensors;
  const double d0 = paper1_raw_range(sensors.wall_distance, sensors);
  const double ahead = sensors.wall_distance - walk.forward;
  const double along = std::cos(walk.heading) > 0.0 ? ahead / std::cos(walk.heading)
                                                    : std::numeric_limits<double>::infinity();
  const double df = paper1_raw_range(along, sensors);
  double theta = (std::atan2(-walk.lateral, ahead) - walk.heading) * kDegrees;
  theta = std::remainder(theta, 360.0);
  algorithms::Evaluation evaluation;
  evaluation.fitness = walk.fell || walk.blown_up || walk.time <= 0.0
                           ? 0.0
                           : paper1_score(d0, df, walk.time, theta, sensors.theta_max);
  auto& m = evaluation.measures;
  m["d0"] = d0;
  m["df"] = df;
  m["theta"] = theta;
  m["f_theta"] = std::max(0.0, 1.0 - std::abs(theta) / sensors.theta_max);
  m["v"] = walk.time > 0.0 ? (d0 - df) / walk.time : 0.0;
  m["s"] = (df * (m["f_theta"] - 1.0) + kPaper1RawFar - kPaper1RawNear * m["f_theta"]) /
           (kPaper1RawFar - kPaper1RawNear);
  m["time"] = walk.time;
  m["distance"] = walk.forward;
  m["lateral"] = walk.lateral;
  m["heading"] = walk.heading * kDegrees;
  m["fell"] = walk.fell ? 1.0 : 0.0;
  m["blown_up"] = walk.blown_up ? 1.0 : 0.0;
  m["coast_travel"] = walk.coast_travel;
  return evaluation;
}

algorithms::Evaluation EsGaitProblem::evaluate(const proto::Genome& genome,
                                               std::uint64_t seed) const {
  algorithms::Evaluation evaluation = score(trial(genome, seed));
  const GaitWalkSettings& walk = settings_.walk;
  if (walk.trials > 1 && walk.noisy()) {
    // Re-evaluation (Paper I's hand-coded gait: "averaged over three trials"): the mean
    // score of `trials` noisy trials; the measures are the first trial's.
    double sum = evaluation.fitness;
    for (int k = 1; k < walk.trials; ++k) sum += score(trial(genome, trial_seed(seed, k))).fitness;
    evaluation.fitness = sum / walk.trials;
    evaluation.measures["trials"] = walk.trials;
  }
  return evaluation;
}

double EsGaitProblem::lateral_after(const proto::Genome& genome, double distance,
                                    std::uint64_t seed) const {
  representation_->validate(genome);
  const std::vector<std::int64_t> genes = genes_of(genome);
  GaitTiming board = settings_.walk.timing;
  board.max_states = 1000 * elvina12::kStates;  // walk as long as it takes
  GaitWalkSettings walk = settings_.walk;
  walk.distance = distance;
  walk.gate_half_width = std::numeric_limits<double>::infinity();
  walk.settle_time = 0.0;
  const auto timing = elvina12::state_timing(genes);
  const GaitWalkResult result = walk_playback(
      model_, mapping_, GaitPlayback(elvina12::gait_states(genes), mapping_, board, timing), walk,
      seed);
  return result.crossed ? result.lateral : std::numeric_limits<double>::quiet_NaN();
}

bool EsGaitProblem::write_replay(const proto::Genome& genome, std::uint64_t seed,
                                 const std::filesystem::path& out_dir,
                                 const std::string& stem) const {
  GaitRecording recording(0.5);
  GaitJointTrace trace(model_, mapping_);
  const GaitWalkResult walk =
      trial(genome, seed, [&](const BipedData& data, std::span<const double> set_values) {
        recording.add(model_, data, 0.0);
        trace.add(data, set_values);
      });
  algorithms::Evaluation evaluation = score(walk);
  evaluation.measures["lateral_1m"] = lateral_after(genome, 1.0, seed);
  char title[256];
  std::snprintf(title, sizeof title,
                "es.gait: score %.4g, %.3f m in %.2f s, theta %.1f deg, sideways %.3f m after "
                "1 m%s",
                evaluation.fitness, walk.forward, walk.time, evaluation.measures["theta"],
                evaluation.measures["lateral_1m"], walk.fell ? ", fell" : "");
  write_replay_files(
      out_dir, stem, name(), seed, evaluation,
      [&](std::ostream& out) { write_csv(recording, out); },
      [&](std::ostream& out) { write_gait_svg(recording, title, out); });
  write_gait_extras(out_dir, stem, elvina12::gait_states(genes_of(genome)), trace, title);
  return true;
}

}  // namespace evo::sim::detail
