#pragma once
// gait.kondo17's Problem (Paper VII, docs/papers/gaits.md): a GAIT genome is walked once by the kondo17
// servo humanoid (sim/problems/detail/gait_walk.hpp) over L = 0.53 m.
//
// Fitness (eq. 4): f = T_SG / T when the torso crosses the finish line inside the gate,
// T the time taken; 0 for a fall (or a physics blow-up, flagged by the measure blown_up);
// 0.1 for missing the gate or not reaching the finish line within the 100 executed states
// (Paper VII gave 0.1 to gaits on "a strongly curved path"; the board's state limit stopped
// the others). T_SG is measured once when the problem is built, by walking Table I's
// standard gait with the job's settings and no noise (Paper VII measured it on the robot:
// 36.4 s); building fails if the standard gait does not reach the gate then. With noise
// (slip, backlash) each evaluation draws its own conditions from the seed.
// Walk cache (gait_walk.hpp): the problem keeps its walks' checkpoints (every
// checkpoint_steps steps, settings) in a GaitWalkCache of `walk_cache` entries; a child
// resumes its parent's walk where it first commands something else. The fitness and
// measures are the same with or without it (tests/sim/problems/gait_walk_cache_test.cpp).
// Measures: time (s), distance (m, torso forward), lateral (m, at the end), max_lateral,
// fell, crossed, in_gate, blown_up, states (N), executed_states, t_sg (s).

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

#include "algorithms/problem.hpp"
#include "algorithms/representations/gait.hpp"
#include "sim/problems/detail/gait_walk.hpp"
#include "sim/robots/articulated_model.hpp"
#include "sim/robots/servo_gait.hpp"

namespace evo::sim::detail {

/// Paper VII: fitness of a gait that missed the finish gate.
inline constexpr double kPaper7MissedGateFitness = 0.1;

/// The gait.kondo17 problem; see the file comment.
class GaitKondo17Problem final : public algorithms::Problem {
 public:
  /// Loads the model, builds the mapping and measures T_SG.
  /// @throws InvalidInput if the model lacks a servo's DOF or the standard gait does not
  /// reach the finish gate with these settings.
  GaitKondo17Problem(ArticulatedModel model, GaitWalkSettings settings,
                     std::size_t walk_cache = 0);
  /// Logs what the walk cache saved.
  ~GaitKondo17Problem() override;

  std::string name() const override { return "gait.kondo17"; }
  /// Without evaluation noise every walk is the same.
  bool seed_independent() const override { return !settings_.noisy(); }
  proto::GenomeSchema schema() const override { return schema_; }
  algorithms::Evaluation evaluate(const proto::Genome& genome, std::uint64_t seed) const override;
  bool write_replay(const proto::Genome& genome, std::uint64_t seed,
                    const std::filesystem::path& out_dir, const std::string& stem) const override;

  /// The standard gait's time over the course in this simulator, s.
  double t_sg() const { return t_sg_; }
  const GaitWalkSettings& settings() const { return settings_; }
  const ArticulatedModel& model() const { return model_; }
  /// What the walk cache saved so far.
  GaitWalkCache::Counts walk_cache_counts() const { return cache_->counts(); }

 private:
  algorithms::Evaluation score(const proto::Genome& genome, const GaitWalkResult& walk) const;

  ArticulatedModel model_;
  ServoMapping mapping_;
  GaitWalkSettings settings_;
  proto::GenomeSchema schema_;
  algorithms::gait::GaitBounds bounds_;
  double t_sg_{0.0};
  std::unique_ptr<GaitWalkCache> cache_;  // evaluations are const; the cache locks itself
};

}  // namespace evo::sim::detail
