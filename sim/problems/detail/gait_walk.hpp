#pragma once
// One walk of a servo gait (Papers I and VII): a GaitGenome played (sim/robots/servo_gait.hpp)
// on an articulated servo robot (BipedData in servo-target mode) in a fresh ODE world,
// timed over a straight course as Paper VII's photocell did.
//
// Course: the start line at the torso's start position (x = 0); the finish line at
// x = distance along the model's forward axis; the finish gate is the window
// |y| <= gate_half_width across it (ours: Paper VII's photocell passed "between the
// measurement points" on the finish line; the paper does not give their spacing). The
// torso's centre of mass crossing the finish line ends the walk (crossed; in_gate when within
// the window); so do a fall (BipedData's fall rule), a physics blow-up and the end of
// playback (the board's 100 executed states, plus settle_time for the last transition to
// finish). The clock starts with the start step (Paper VII: T = T1 - T0, T0 when the gait is
// started).
//
// Noise (thesis future work, ours): with slip > 0 the floor friction is drawn per walk
// uniformly in [mu (1 - slip), mu]; with backlash > 0 every servo gets a fixed offset drawn
// uniformly in [-backlash, backlash] degrees per walk (gear play and horn misalignment), both
// from the walk's seed; with deadband > 0 every servo has gear play of that many degrees (a
// play operator: the horn follows the set value only once it is more than the band away,
// and then lags it by the band); with jitter > 0 the board's clock runs fast or slow by a
// factor drawn uniformly in [1 - jitter, 1 + jitter] per walk (every transition and hold
// lasts that much longer or shorter). With all four 0 the walk is deterministic and the same
// for every seed.
//
// Checkpoints and the walk cache (ours): with checkpoint_steps > 0 the walk saves the robot
// every that many steps and puts it back from the copy (restore_biped), so from each
// checkpoint on it depends on the copy only. A GaitWalkCache keeps those copies, keyed by
// the set values commanded up to them: a later walk that commands the same values over its
// first steps (a child shares its parent's walk up to the first state it changed) resumes
// from the last checkpoint they share and walks bit for bit as it would have from the
// start. Only checkpoints within the first cycle are kept (two different gaits part there
// at the latest), and only for noiseless walks without an observer.

#include <cstdint>
#include <functional>
#include <list>
#include <mutex>
#include <unordered_map>
#include <vector>

#include "proto/evo.pb.h"
#include "sim/problems/params/robot.pb.h"
#include "sim/robots/articulated_model.hpp"
#include "sim/robots/biped.hpp"
#include "sim/robots/gait_measures.hpp"
#include "sim/robots/servo_gait.hpp"

namespace evo::sim::detail {

/// Paper VII: L = 0.53 m.
inline constexpr double kPaper7Distance = 0.53;

/// Everything fixed about the walks of one job.
struct GaitWalkSettings {
  WorldConfig world;
  BipedOptions options;
  GaitTiming timing;
  double distance{kPaper7Distance};  // m
  double gate_half_width{0.1};       // m, ours
  double settle_time{0.5};           // s after the last transition, ours
  double slip{0.0};                  // fraction of friction, noise
  double backlash{0.0};              // degrees, noise
  double deadband{0.0};              // degrees, noise
  double jitter{0.0};                // fraction of the board's clock rate, noise
  int trials{1};                     // walks per evaluation, their mean fitness (problems)
  int checkpoint_steps{0};           // steps between checkpoints (file comment); 0: none

  bool noisy() const { return slip > 0.0 || backlash > 0.0 || deadband > 0.0 || jitter > 0.0; }
};

/// Sets the noise fields and trials of `settings` from a job's WalkNoise group.
void apply_walk_noise(const proto::WalkNoise& noise, GaitWalkSettings& settings);

/// Seed of trial `k` (0-based) of an evaluation with seed `seed` that takes several noisy
/// trials (the problems' `trials` parameter); trial 0 uses the evaluation's own seed.
std::uint64_t trial_seed(std::uint64_t seed, int k);

/// How one walk ended and what was measured.
struct GaitWalkResult {
  bool crossed{false};  // the torso reached the finish line
  bool in_gate{false};  // ... within the gate
  bool fell{false};
  bool blown_up{false};
  double time{0.0};         // s: at the crossing, else when the walk ended
  double forward{0.0};      // m, torso displacement along the forward axis at the end
  double lateral{0.0};      // m, torso sideways position at the end (+ left)
  double max_lateral{0.0};  // m, largest |sideways position| during the walk
  double heading{0.0};  // rad, the torso's forward axis against the course's at the end (+ left)
  double coast_travel{0.0};  // m, the feet's path while the robot was rigid (CoastMeter)
  int executed_states{0};
  std::uint64_t steps{0};
  std::uint64_t retaken_steps{0};  // BipedOptions::lazy_motor_bounds: steps taken twice
};

/// Called after every step with the robot and the set values in force (for recording).
using GaitWalkObserver = std::function<void(const BipedData&, std::span<const double>)>;

/// The robot states at earlier walks' checkpoints (file comment), for the walks of one
/// problem: same model and settings. Keeps at most `capacity` checkpoints, the least
/// recently used dropped first (about 8 kB each for kondo17). Thread-safe.
class GaitWalkCache {
 public:
  explicit GaitWalkCache(std::size_t capacity) : capacity_(capacity) {}

  /// What the cache saved so far.
  struct Counts {
    std::uint64_t walks{0};           // walks that looked
    std::uint64_t resumed{0};         // ... and resumed from a checkpoint
    std::uint64_t steps{0};           // steps of those walks, in all
    std::uint64_t skipped_steps{0};   // ... not taken because a checkpoint had them
  };
  Counts counts() const;
  std::size_t size() const;

  /// Two independent 64-bit hashes of the set values commanded so far.
  struct Key {
    std::uint64_t a{0};
    std::uint64_t b{0};
  };
  /// A walk's state at a checkpoint.
  struct Checkpoint {
    BipedSnapshot robot;
    double forward{0.0};  // GaitWalkResult's fields so far
    double lateral{0.0};
    double max_lateral{0.0};
    std::vector<double> held;  // the gear play's horn positions (walk_playback)
    CoastMeter coast;
  };
  /// Copies the checkpoint for `key` into `out` (and marks it used); false if there is none.
  bool find(const Key& key, Checkpoint& out);
  /// Keeps a copy of `checkpoint` under `key` unless one is kept already.
  void insert(const Key& key, const Checkpoint& checkpoint);
  /// Adds one walk to the counts.
  void count(bool resumed, std::uint64_t steps, std::uint64_t skipped_steps);

 private:
  using Entries = std::list<std::pair<Key, Checkpoint>>;
  mutable std::mutex mutex_;
  std::size_t capacity_;
  Entries entries_;  // most recently used first
  std::unordered_map<std::uint64_t, Entries::iterator> index_;  // by Key::a
  Counts counts_;
};

/// Walks `gait` once (see the file comment), resuming from and adding to `cache` if given.
/// @pre the gait fits `mapping` (validated); `cache` serves only walks with these
/// model, mapping and settings.
GaitWalkResult walk_gait(const ArticulatedModel& model, const ServoMapping& mapping,
                         const proto::GaitGenome& gait, const GaitWalkSettings& settings,
                         std::uint64_t seed, const GaitWalkObserver& observer = {},
                         GaitWalkCache* cache = nullptr);

/// Walks once with a playback built by the caller (Paper I's per-state timing); the
/// settings' timing is not used. @pre `playback` was built for `mapping`; `cache` as above.
GaitWalkResult walk_playback(const ArticulatedModel& model, const ServoMapping& mapping,
                             GaitPlayback playback, const GaitWalkSettings& settings,
                             std::uint64_t seed, const GaitWalkObserver& observer = {},
                             GaitWalkCache* cache = nullptr);

}  // namespace evo::sim::detail
