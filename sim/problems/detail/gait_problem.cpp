#include "sim/problems/detail/gait_problem.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <utility>
#include <vector>

#include <spdlog/spdlog.h>

#include "algorithms/contracts.hpp"
#include "sim/gait_recording.hpp"
#include "sim/problems/detail/gait_replay.hpp"
#include "sim/problems/detail/replay_files.hpp"
#include "sim/robots/kondo17.hpp"

namespace evo::sim::detail {

GaitKondo17Problem::GaitKondo17Problem(ArticulatedModel model, GaitWalkSettings settings,
                                       std::size_t walk_cache)
    : model_(std::move(model)),
      mapping_(kondo17::servo_mapping(model_)),
      settings_(std::move(settings)),
      cache_(std::make_unique<GaitWalkCache>(walk_cache)) {
  schema_.set_kind(proto::GenomeSchema::GAIT);
  auto& gait = *schema_.mutable_gait();
  gait.set_servos(kondo17::kServos);
  for (const int servo : algorithms::gait::kPaper7FrozenServos) gait.add_frozen(servo - 1);
  *gait.mutable_seed() = kondo17::standard_gait();
  bounds_ = algorithms::gait_bounds(gait);
  GaitWalkSettings quiet = settings_;
  quiet.slip = 0.0;
  quiet.backlash = 0.0;
  quiet.deadband = 0.0;
  quiet.jitter = 0.0;
  // Through the cache: generation 0's children resume from the standard gait's checkpoints.
  const GaitWalkResult sg =
      walk_gait(model_, mapping_, kondo17::standard_gait(), quiet, 0, {}, cache_.get());
  if (!sg.crossed || !sg.in_gate) {
    char what[256];
    std::snprintf(what, sizeof what,
                  "gait.kondo17: the standard gait does not reach the finish gate with these "
                  "settings (fell %d, %.3f m forward, %.3f m sideways after %.1f s)",
                  sg.fell ? 1 : 0, sg.forward, sg.lateral, sg.time);
    throw InvalidInput(what);
  }
  t_sg_ = sg.time;
}

GaitKondo17Problem::~GaitKondo17Problem() {
  const GaitWalkCache::Counts counts = cache_->counts();
  if (counts.resumed == 0 || counts.steps == 0) return;  // e.g. a problem built to check a job
  spdlog::info("gait.kondo17 walk cache: {} of {} walks resumed from a checkpoint, {} of {} steps "
               "({:.1f} %) not taken",
               counts.resumed, counts.walks, counts.skipped_steps, counts.steps,
               100.0 * static_cast<double>(counts.skipped_steps) /
                   static_cast<double>(counts.steps));
}

algorithms::Evaluation GaitKondo17Problem::score(const proto::Genome& genome,
                                                 const GaitWalkResult& walk) const {
  algorithms::Evaluation evaluation;
  if (walk.blown_up || walk.fell) {
    evaluation.fitness = 0.0;
  } else if (walk.crossed && walk.in_gate) {
    evaluation.fitness = t_sg_ / walk.time;
  } else {
    evaluation.fitness = kPaper7MissedGateFitness;
  }
  auto& m = evaluation.measures;
  m["time"] = walk.time;
  m["distance"] = walk.forward;
  m["lateral"] = walk.lateral;
  m["max_lateral"] = walk.max_lateral;
  m["fell"] = walk.fell ? 1.0 : 0.0;
  m["crossed"] = walk.crossed ? 1.0 : 0.0;
  m["in_gate"] = walk.in_gate ? 1.0 : 0.0;
  m["blown_up"] = walk.blown_up ? 1.0 : 0.0;
  m["coast_travel"] = walk.coast_travel;
  m["states"] = genome.gait().states_size();
  m["executed_states"] = walk.executed_states;
  m["t_sg"] = t_sg_;
  return evaluation;
}

algorithms::Evaluation GaitKondo17Problem::evaluate(const proto::Genome& genome,
                                                    std::uint64_t seed) const {
  algorithms::validate_gait(genome, bounds_);
  const GaitWalkResult walk =
      walk_gait(model_, mapping_, genome.gait(), settings_, seed, {}, cache_.get());
  algorithms::Evaluation evaluation = score(genome, walk);
  if (settings_.trials > 1 && settings_.noisy()) {
    // Re-evaluation: the mean fitness of `trials` noisy walks; measures of the first.
    double sum = evaluation.fitness;
    for (int k = 1; k < settings_.trials; ++k) {
      sum += score(genome, walk_gait(model_, mapping_, genome.gait(), settings_,
                                     trial_seed(seed, k)))
                 .fitness;
    }
    evaluation.fitness = sum / settings_.trials;
    evaluation.measures["trials"] = settings_.trials;
  }
  return evaluation;
}

bool GaitKondo17Problem::write_replay(const proto::Genome& genome, std::uint64_t seed,
                                      const std::filesystem::path& out_dir,
                                      const std::string& stem) const {
  algorithms::validate_gait(genome, bounds_);
  GaitRecording recording(0.5);
  GaitJointTrace trace(model_, mapping_);
  const GaitWalkResult walk = walk_gait(
      model_, mapping_, genome.gait(), settings_, seed,
      [&](const BipedData& data, std::span<const double> set_values) {
        recording.add(model_, data, 0.0);
        trace.add(data, set_values);
      });
  const algorithms::Evaluation evaluation = score(genome, walk);
  char title[256];
  std::snprintf(title, sizeof title,
                "gait.kondo17: fitness %.4g, %d states, %.3f m in %.2f s, sideways %.3f m%s",
                evaluation.fitness, genome.gait().states_size(), walk.forward, walk.time,
                walk.lateral, walk.fell ? ", fell" : "");
  write_replay_files(
      out_dir, stem, name(), seed, evaluation,
      [&](std::ostream& out) { write_csv(recording, out); },
      [&](std::ostream& out) { write_gait_svg(recording, title, out); });
  write_gait_extras(out_dir, stem, genome.gait(), trace, title);
  return true;
}

}  // namespace evo::sim::detail
