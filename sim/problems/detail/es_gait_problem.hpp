#pragma once
// es.gait's Problem (Paper I, docs/papers/gaits.md): a 126-gene INT_VECTOR genome (sim/robots/elvina12.hpp)
// is played on the elvina12 humanoid standing wall_distance in front of a wall, for a fixed
// number of gait cycles (Paper I: "after a fixed number of gait cycles it stops"); then the
// robot measures its distance to the wall with its chest range sensor and the bearing of the
// wall's centre stripe with its camera.
//
// Fitness (Paper I §4.2): score = v(d0, df, t) s(theta, df), v = (d0 - df) / t,
// s = (df (f(theta) - 1) + 150 - 10 f(theta)) / 140, with d0, df the range sensor's raw
// readings (10 at its minimum range, 150 at its maximum) before and after the trial and t the
// trial's time (s); a fall (or a physics blow-up) scores 0. Paper I says only that f
// "converts theta into a 0 - 1 measure"; s can reward straightness only if f is 1 on the
// straight path (then s = 1 whatever df; at f = 0, s = (150 - df) / 140 grows as the robot
// stops nearer the wall, as the paper says), so ours is f = max(0, 1 - |theta| / theta_max).
// A walk backwards gives v < 0, a negative score (the paper's formula, unclamped).
//
// Sensors (ours; Paper I gives neither the PSD's model nor its range): the raw reading is
// linear in the distance along the torso's forward axis (at the torso's height) to the wall
// plane, 10 at range_min and 150 at range_max, clamped to [10, 150] (also when the axis
// points away from the wall); the wall is not a collision object. theta is the camera's
// bearing of the stripe (the wall's point straight ahead of the start) from the torso's
// forward axis, in degrees.
// Measures: d0, df (raw), theta (deg), f_theta, v (raw/s), s, time (s), distance (m, torso
// forward), lateral (m, + left), heading (deg), fell, blown_up; replays add lateral_1m, the
// sideways position after 1.0 m forward (Paper I's straightness figure).

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

#include "algorithms/problem.hpp"
#include "algorithms/representations/vector.hpp"
#include "sim/problems/detail/gait_walk.hpp"
#include "sim/robots/articulated_model.hpp"
#include "sim/robots/servo_gait.hpp"

namespace evo::sim::detail {

/// Paper I: the range sensor's raw readings at its minimum and maximum distances.
inline constexpr double kPaper1RawNear = 10.0;
inline constexpr double kPaper1RawFar = 150.0;
/// Paper I: the robot starts about 40 cm from the wall.
inline constexpr double kPaper1WallDistance = 0.40;

/// Paper I's range sensor and camera, as configured by the job.
struct EsGaitSensors {
  double wall_distance{kPaper1WallDistance};  // m, from the torso's start position
  double range_min{0.04};                     // m, raw 10 (ours)
  double range_max{0.80};                     // m, raw 150 (ours)
  double theta_max{90.0};                     // degrees, f(theta) = 0 beyond (ours)
};

/// Paper I's score from the raw readings d0 and df, the trial time t (s) and the bearing
/// theta (degrees): v(d0, df, t) s(theta, df) with f(theta) = max(0, 1 - |theta| / theta_max).
double paper1_score(double d0, double df, double t, double theta, double theta_max);
/// The raw range reading at `distance` m from the wall (file comment).
double paper1_raw_range(double distance, const EsGaitSensors& sensors);

/// Everything fixed about one es.gait job.
struct EsGaitSettings {
  GaitWalkSettings walk;  // world, servo options, noise; walk.timing.start_step_time used
  EsGaitSensors sensors;
  int cycles{2};  // gait cycles per trial
  // Search radius around the hand-coded gene per gene type: the schema's bounds.
  int servo_radius{3};
  int speed_radius{10};
  int delay_radius{5};
};

/// The es.gait problem; see the file comment.
class EsGaitProblem final : public algorithms::Problem {
 public:
  /// @throws InvalidInput if the model lacks a servo's DOF.
  EsGaitProblem(ArticulatedModel model, EsGaitSettings settings);

  std::string name() const override { return "es.gait"; }
  /// Without evaluation noise every walk is the same.
  bool seed_independent() const override { return !settings_.walk.noisy(); }
  proto::GenomeSchema schema() const override { return schema_; }
  algorithms::Evaluation evaluate(const proto::Genome& genome, std::uint64_t seed) const override;
  bool write_replay(const proto::Genome& genome, std::uint64_t seed,
                    const std::filesystem::path& out_dir, const std::string& stem) const override;

  /// Sideways position (m, + left) when the torso has walked `distance` m forward, playing the
  /// gait as long as it takes; NaN if it falls or stops first.
  double lateral_after(const proto::Genome& genome, double distance, std::uint64_t seed) const;
  const EsGaitSettings& settings() const { return settings_; }

 private:
  GaitWalkResult trial(const proto::Genome& genome, std::uint64_t seed,
                       const GaitWalkObserver& observer = {}) const;
  algorithms::Evaluation score(const GaitWalkResult& walk) const;

  ArticulatedModel model_;
  ServoMapping mapping_;
  EsGaitSettings settings_;
  proto::GenomeSchema schema_;
  std::unique_ptr<const algorithms::VectorRepresentation> representation_;
};

}  // namespace evo::sim::detail
