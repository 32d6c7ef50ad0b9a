#pragma once
// The behaviours of the wheeled robot (Papers IV and V), the hormones the utilities read,
// and behaviour selection by utility functions (the UF method): at every time step the
// behaviour whose utility is highest is active (arbitration; ties go to the lower index).
//
// Behaviours (leaf behaviours are what the motors obey):
//   B1 straight-line navigation: both motor signals equal and positive.
//   B2 obstacle avoidance: turn on the spot (equal and opposite signals) away from the side
//      that reads more (chosen when B2 becomes active, kept while it stays active), until the
//      front sector (sensors at -30, 0, 30 degrees) reads below kFrontSectorFree; then stop.
//   B3 battery charging (Paper V) / B3.2 (Paper IV): motors 0; the battery charges (Paper V:
//      anywhere; Paper IV: only on a station).
//   B3.1 corner seeking (Paper IV): rotate until a charger's beacon is seen, turn towards it,
//      then approach it; stop on the station.
// Paper IV's hierarchy: U1, U2, U3 compete; if U3 wins, U3.1 and U3.2 decide.
//
// Hormones (the papers name x1 "fear" and x2 "inverse satiation" but give no dynamics; ours):
//   fear x1 in [0, 1] follows the strongest IR reading m up at once and decays with time
//     constant tau_fear = 2 s once the obstacle is gone:  x1 <- max(m, x1 exp(-dt / tau_fear)).
//     (A frightened robot stays cautious for a while after a near miss.)
//   inverse satiation x2 in [0, 1] ("hunger"): rises towards 1 with tau_hunger = 20 s while
//     not charging and falls towards 0 with tau_satiation = 2 s while charging:
//       x2 <- 1 - (1 - x2) exp(-dt / tau_hunger)   or   x2 <- x2 exp(-dt / tau_satiation).
//     (It lets U3 end a charge before the battery is full and start one by time, not energy.)
//   Both start at 0 and are updated exactly (exponentials), so dt does not bias them.
//
// Utility variables (all in [0, 1]):
//   Paper V:  U1(s1..s5, p1), U2(s1..s5, p1, x1), U3(p1, x2)  -> 6, 7, 2 variables.
//   Paper IV: U1(sL, sF, sR, p1), U2(sL, sF, sR), U3(sF, p1, b), U3.1(p1, b), U3.2(c)
//     -> 4, 3, 3, 2, 1 variables as the paper counts them; which ones is our choice:
//     sL = max(s4, s5) (left), sF = s3, sR = max(s1, s2) (right), p1 the battery,
//     b the beacon intensity, c = 1 on a charging station, else 0.

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "sim/robots/wheeled.hpp"

namespace evo::algorithms::uf {
class UtilitySet;
}

namespace evo::sim {

/// Leaf behaviours, also the index of their time measures.
enum class Behaviour : int {
  kStraightLine = 0,       // B1
  kObstacleAvoidance = 1,  // B2
  kBatteryCharging = 2,    // B3 (Paper V) = B3.2 (Paper IV)
  kCornerSeeking = 3,      // B3.1 (Paper IV)
};
inline constexpr int kNumBehaviours = 4;

/// Which paper's robot brain.
enum class UfTask { kApartment, kGuard };

/// Motor signals of the behaviours and B2's stopping rule.
struct BehaviourParameters {
  double forward_signal{1.0};        // B1: both motors
  double turn_signal{0.5};           // B2, B3.1: +-
  double approach_signal{0.5};       // B3.1: both motors while approaching a beacon
  double front_sector_free{0.02};    // B2 stops when s2, s3, s4 all read below this
  double beacon_aligned{0.15};       // rad: B3.1 approaches once the bearing is within this
};

/// Hormone time constants (see the file comment).
struct HormoneParameters {
  double fear_decay_time{2.0};      // s
  double hunger_rise_time{20.0};    // s
  double satiation_time{2.0};       // s
};

/// The hormone levels of one evaluation.
struct Hormones {
  double fear{0.0};               // x1
  double inverse_satiation{0.0};  // x2
};

/// One step of the hormone dynamics: strongest IR reading, charging => x1, x2.
void update_hormones(const HormoneParameters& parameters, double strongest_ir, bool charging,
                     double time_step, Hormones& hormones);

/// What a behaviour remembers between steps.
struct BehaviourMemory {
  Behaviour previous{Behaviour::kStraightLine};
  bool has_previous{false};
  int turn_direction{1};  // +1 counter-clockwise (left), -1 clockwise
};

/// Left and right motor signals in [-1, 1].
struct MotorSignals {
  double left{0.0};
  double right{0.0};
};

/// The motor signals of `behaviour` given what the robot senses now.
MotorSignals behaviour_signals(const BehaviourParameters& parameters, Behaviour behaviour,
                               const WheeledRobotData& robot, BehaviourMemory& memory);

/// Number of utility polynomials and the variables of each, per task.
const std::vector<std::uint32_t>& utility_variable_counts(UfTask task);

/// Fills `values` with the utility variables of polynomial `polynomial` of `task`; returns
/// how many were written (= utility_variable_counts(task)[polynomial]).
std::size_t utility_variables(UfTask task, std::size_t polynomial, const WheeledRobotData& robot,
                              const Hormones& hormones, double* values);

/// Chooses the active behaviour each step. Per evaluation; may keep state.
class BehaviourSelector {
 public:
  BehaviourSelector() = default;
  BehaviourSelector(const BehaviourSelector&) = delete;
  BehaviourSelector& operator=(const BehaviourSelector&) = delete;
  virtual ~BehaviourSelector() = default;
  /// The behaviour active for the coming step.
  virtual Behaviour select(const WheeledRobotData& robot, const Hormones& hormones) = 0;
};

/// UF arbitration over utility polynomials (Paper V: 3; Paper IV: 5, hierarchical).
class UtilitySelector final : public BehaviourSelector {
 public:
  /// @pre `utilities` has utility_variable_counts(task).size() polynomials with those
  /// variable counts, and outlives the selector.
  UtilitySelector(UfTask task, const algorithms::uf::UtilitySet& utilities);
  Behaviour select(const WheeledRobotData& robot, const Hormones& hormones) override;
  /// The utilities computed by the last select() (NaN counts as -infinity).
  const std::array<double, 5>& last_utilities() const { return utility_; }

 private:
  double utility(std::size_t polynomial, const WheeledRobotData& robot,
                 const Hormones& hormones);

  UfTask task_;
  const algorithms::uf::UtilitySet* utilities_;
  std::array<double, 8> scratch_{};  // the variables of one polynomial
  std::array<double, 5> utility_{};  // (num_polynomials)
};

/// Index of the largest of `values[0..count)`; the first on ties; NaN never wins unless all
/// are NaN (then 0).
std::size_t arbitrate(const double* values, std::size_t count);

}  // namespace evo::sim
