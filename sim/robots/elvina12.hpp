#pragma once
// elvina12: Paper I's ELVINA-like 12-servo humanoid (examples/gaits/models/elvina12.model), its
// servo mapping, Paper I's 126-gene gait layout and our hand-coded gait.
//
// Genome (Paper I §4.1: 126 integer genes): 9 states of 14 genes, state i at genes
// 14 i .. 14 i + 13: the 12 servo positions (servo order of the model file), then the speed
// and the delay of the state. Paper I: "the first time constant specifies how fast the limbs
// should move between consecutive positions and the other constant specifies time delay
// before the position of the limbs is updated". Ours: the board interpolates in ticks of
// 10 ms; the transition into state i lasts (256 - speed_i) ticks (speed 255: one tick, the
// fastest), then the set values stay at state i for delay_i ticks.
//
// Set value -> angle: RC servos, 256 set values over 180 degrees (0.706 degrees per unit);
// angle = sign (value - zero). Every zero is 128 (the servo's centre) except the knees,
// whose horns are mounted off-centre (left 240, right 15) so that the knee's 0-110 degree
// bend fits the [0, 255] range; the signs are kondo17's (mirrored legs).
//
// The hand-coded gait (ours): Table I's standard gait of Paper VII (sim/robots/kondo17.hpp)
// converted to these servos' units, its two long transitions (s1 -> s2 and s4 -> s5) and
// the return s6 -> s1 split at their midpoints into 9 states, each main state held for
// 50 ms. Like ELVINA's gait, it is a static walk: a weight shift over the stance foot by
// the hip and ankle rolls, a step with the other leg, then the same mirrored.

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "proto/evo.pb.h"
#include "sim/robots/servo_gait.hpp"

namespace evo::sim::elvina12 {

/// Paper I: 12 active servos (file comment).
inline constexpr int kServos = 12;
/// Paper I: 126 genes = 9 states x (12 servos + speed + delay).
inline constexpr int kStates = 9;
inline constexpr int kGenesPerState = kServos + 2;
inline constexpr int kGenes = kStates * kGenesPerState;
static_assert(kGenes == 126);
/// Paper I §2.3: ELVINA is 28 cm tall and weighs about 1490 g.
inline constexpr double kPaper1Height = 0.28;
inline constexpr double kPaper1Mass = 1.49;
/// Ours: RC servos, 256 set values over 180 degrees.
inline constexpr double kDegreesPerUnit = 180.0 / 255.0;
/// Ours: the board's interpolation tick, s.
inline constexpr double kTick = 0.01;
/// Paper I §1: servo target positions are integers in [0, 255]; so are speed and delay.
inline constexpr int kMaxValue = 255;

/// The servo -> DOF map, in servo order 1..12 (file comment).
inline constexpr std::array<ServoSpec, kServos> kServoSpecs = {{
    {"left_shoulder_pitch", 128, 1},
    {"right_shoulder_pitch", 128, 1},
    {"left_hip_roll", 128, -1},
    {"left_hip_pitch", 128, 1},
    {"left_knee", 240, -1},
    {"left_ankle_pitch", 128, -1},
    {"left_ankle_roll", 128, -1},
    {"right_hip_roll", 128, -1},
    {"right_hip_pitch", 128, -1},
    {"right_knee", 15, 1},
    {"right_ankle_pitch", 128, 1},
    {"right_ankle_roll", 128, -1},
}};

/// The hand-coded gait (file comment): 9 states of 12 servo positions, speed, delay.
inline constexpr int kHandCodedGait[kStates][kGenesPerState] = {
    {128, 170, 145, 83, 142, 180, 111, 145, 136, 89, 67, 111, 226, 5},    // s1
    {128, 170, 145, 83, 142, 180, 110, 145, 163, 130, 51, 111, 191, 0},   // s1 - s2
    {128, 170, 145, 83, 142, 180, 110, 145, 190, 171, 34, 111, 196, 5},   // s2
    {128, 128, 145, 83, 142, 180, 110, 144, 203, 108, 105, 108, 191, 5},  // s3
    {128, 128, 111, 131, 189, 176, 145, 111, 163, 84, 97, 145, 191, 5},   // s4
    {128, 107, 111, 98, 142, 195, 145, 111, 163, 84, 95, 145, 191, 0},    // s4 - s5
    {128, 86, 111, 64, 94, 213, 145, 111, 163, 84, 93, 145, 196, 5},      // s5
    {128, 128, 111, 54, 166, 132, 149, 105, 183, 103, 93, 145, 191, 5},   // s6
    {128, 149, 128, 68, 154, 156, 130, 125, 160, 96, 80, 128, 221, 0},    // s6 - s1
};

/// The hand-coded gait as 126 genes.
std::vector<std::int64_t> hand_coded_genes();
/// The states of a 126-gene genome as a GaitGenome (12 set values per state, ramps 0).
/// @pre genes.size() == kGenes.
proto::GaitGenome gait_states(std::span<const std::int64_t> genes);
/// The per-state timing of a 126-gene genome (file comment). @pre genes.size() == kGenes.
std::vector<GaitStateTiming> state_timing(std::span<const std::int64_t> genes);
/// The servo mapping of `model` (an elvina12 model). @throws InvalidInput if a DOF is missing.
ServoMapping servo_mapping(const ArticulatedModel& model);

}  // namespace evo::sim::elvina12
