#pragma once
// Operators of Paper VII's state-sequence gaits (docs/papers/gaits.md): a gait is N states, each a set
// value per servo plus a ramp R (the transition time into the state), executed cyclically.
//
// Parametric mutation (§II-D.2): every free gene (a set value of a servo that is not frozen,
// or a state's ramp) mutates independently with probability p_p: a set value by creep
// phi <- clamp(phi + Delta, angle_min, angle_max), Delta uniform in [-step, step] (integers;
// Paper VII: step 5, bounds [0, 225]); a ramp by R <- R +- 1 with equal probability, only up
// at 0 and only down at ramp_max (Paper VII: 7). Frozen servos (Paper VII: 8, 12, 13 and 17)
// never change by mutation.
// Structural mutation: for each gap i = 1..N-1 of the gait as it was before the mutation,
// with probability p_s a state whose set values and ramp are the means of states i and i+1
// (rounded down, as Table II's inserted states show) is inserted between them; never beyond
// max_states (Paper VII: 10); states are never removed.
// Paper VII's rates: p_p = 2/K with K = 13 N, p_s = 1/(3 (N - 1)) for the gait's N before the
// mutation. Deterministic given the Rng state.

#include <cstdint>
#include <vector>

#include "algorithms/rng.hpp"
#include "proto/evo.pb.h"

namespace evo::algorithms::gait {

/// Paper VII: creep step Delta_max.
inline constexpr int kPaper7AngleStep = 5;
/// Paper VII: set values in [0, 225].
inline constexpr int kPaper7AngleMin = 0;
inline constexpr int kPaper7AngleMax = 225;
/// Paper VII: R in [0, 7].
inline constexpr int kPaper7RampMax = 7;
/// Paper VII: at most 10 states (RCB-1 hardware limit).
inline constexpr int kPaper7MaxStates = 10;
/// Paper VII: p_p = 2 / K.
inline constexpr double kPaper7ParametricScale = 2.0;
/// Paper VII: K = 13 N.
inline constexpr int kPaper7FreePerState = 13;
/// Paper VII: p_s = 1 / (3 (N - 1)).
inline constexpr double kPaper7StructuralScale = 1.0 / 3.0;
/// Paper VII: servos 8, 12, 13 and 17 (1-based) keep the standard gait's values.
inline constexpr int kPaper7FrozenServos[] = {8, 12, 13, 17};

/// The bounds and rates of a gait's operators, resolved from GaitSchema and
/// GaitVariationSpec (see GaitRepresentation).
struct GaitBounds {
  int servos{0};
  int angle_min{kPaper7AngleMin};
  int angle_max{kPaper7AngleMax};
  int ramp_max{kPaper7RampMax};
  int max_states{kPaper7MaxStates};
  std::vector<bool> frozen;  // (servos)
};

/// Operator settings.
struct GaitRates {
  int angle_step{kPaper7AngleStep};
  double parametric_scale{kPaper7ParametricScale};
  int free_per_state{kPaper7FreePerState};
  double structural_scale{kPaper7StructuralScale};  // <= 0: no structural mutation
};

/// p_p for a gait of `states` states: parametric_scale / (free_per_state * states), at most 1.
double parametric_probability(const GaitRates& rates, int states);
/// p_s for a gait of `states` states: structural_scale / (states - 1), at most 1 (0 for one
/// state or structural_scale <= 0).
double structural_probability(const GaitRates& rates, int states);

/// Creep-mutates every free gene with p_p (file comment). Returns the genes changed.
/// @pre `genome` fits `bounds` (GaitRepresentation::validate).
int mutate_parameters(proto::GaitGenome& genome, const GaitBounds& bounds,
                      const GaitRates& rates, Rng& rng);

/// The state between `a` and `b`: per servo floor((a + b) / 2), ramp likewise.
/// @pre same number of set values.
proto::GaitState mean_state(const proto::GaitState& a, const proto::GaitState& b);

/// Inserts mean states into gaps with p_s (file comment). Returns the states inserted.
int insert_states(proto::GaitGenome& genome, const GaitBounds& bounds, const GaitRates& rates,
                  Rng& rng);

}  // namespace evo::algorithms::gait
