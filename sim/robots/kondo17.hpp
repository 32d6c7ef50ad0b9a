#pragma once
// kondo17: Paper VII's 17-servo Kondo humanoid (examples/gaits/models/kondo17.model) and its
// gaits: the servo set value -> joint angle mapping and the standard gait of Table I.
//
// Set value -> angle (ours; the paper gives neither the servos' zeros nor their directions):
// one degree per unit (the RCB-1's set values span the servo's range in roughly degree
// steps), angle = sign (s - zero) on the DOF named in kServoSpecs. The zeros are the set
// values of the model's start pose (legs straight, arms hanging). They were derived from
// Table I itself: (1) in every state of the standard gait the ankle pitch of each leg equals
// knee minus hip pitch up to 1-4 units, so the foot stays parallel to the torso; this fixes
// the ankle signs and zeros relative to hip and knee; (2) the roll servos switch between two
// values 24 units apart, symmetric about 85 (servo 8), 92 (12), 91 (13) and 90 (17): those
// are their zeros, and the signs make hip and ankle rolls a parallelogram that shifts the
// torso over the stance foot; (3) hip and knee zeros were fitted (least squares over a grid)
// so that in the double-support states 1 and 4 both feet are flat at the same height and
// in the single-support states the stance ankle is under the hip: hip zeros 117 / 63 and
// knee zeros 118 / 62 (left / right, mirrored about 90: the servos of the two legs are
// mounted mirrored). Leg 1 (servos 8-12) is the left leg. The arm assignment is a guess
// (servos 2 and 6 at 11 and 169 mirror each other; 4 swings the right arm +-30 degrees).

#include <array>

#include "proto/evo.pb.h"
#include "sim/robots/servo_gait.hpp"

namespace evo::sim::kondo17 {

/// Paper VII: 17 KRS-786 servos.
inline constexpr int kServos = 17;
/// Paper VII: 0.33 m tall.
inline constexpr double kPaper7Height = 0.33;
/// Ours: one degree per set-value unit.
inline constexpr double kDegreesPerUnit = 1.0;

/// The servo -> DOF map, in servo order 1..17 (file comment).
inline constexpr std::array<ServoSpec, kServos> kServoSpecs = {{
    {"left_elbow", 9, 1},
    {"left_shoulder_roll", 11, -1},
    {"left_shoulder_pitch", 90, 1},
    {"right_shoulder_pitch", 90, 1},
    {"right_elbow", 171, -1},
    {"right_shoulder_roll", 169, 1},
    {"head_yaw", 90, 1},
    {"left_hip_roll", 85, -1},
    {"left_hip_pitch", 117, 1},
    {"left_knee", 118, -1},
    {"left_ankle_pitch", 90, -1},
    {"left_ankle_roll", 92, -1},
    {"right_hip_roll", 91, -1},
    {"right_hip_pitch", 63, -1},
    {"right_knee", 62, 1},
    {"right_ankle_pitch", 89, 1},
    {"right_ankle_roll", 90, -1},
}};

/// Paper VII Table I: the standard gait (SG), 6 states of 17 set values and the ramp R.
inline constexpr int kStandardGait[6][kServos + 1] = {
    {9, 11, 90, 120, 150, 169, 90, 97, 85, 49, 127, 80, 103, 69, 114, 46, 78, 6},
    {9, 11, 90, 120, 175, 169, 90, 97, 85, 49, 127, 79, 103, 107, 172, 23, 78, 3},
    {30, 11, 90, 90, 175, 169, 90, 97, 85, 49, 127, 79, 102, 116, 128, 73, 76, 3},
    {30, 11, 90, 90, 175, 169, 90, 73, 119, 82, 124, 104, 79, 88, 111, 67, 102, 6},
    {9, 11, 90, 60, 175, 169, 90, 73, 72, 15, 150, 104, 79, 88, 111, 64, 102, 3},
    {9, 11, 90, 90, 150, 169, 90, 73, 65, 66, 93, 107, 75, 102, 124, 64, 102, 3},
};

/// Paper VII Table II: the best evolved gait (8 states, generation 15).
inline constexpr int kPaper7BestGait[8][kServos + 1] = {
    {10, 11, 90, 120, 150, 169, 90, 97, 85, 49, 127, 80, 103, 69, 114, 46, 78, 5},
    {9, 11, 90, 120, 175, 169, 90, 97, 85, 49, 127, 79, 103, 113, 172, 23, 78, 0},
    {31, 11, 90, 90, 175, 169, 90, 97, 82, 49, 127, 79, 102, 121, 128, 73, 76, 0},
    {30, 11, 90, 89, 175, 169, 90, 85, 99, 65, 125, 91, 90, 104, 122, 71, 89, 3},
    {30, 11, 90, 90, 175, 169, 90, 79, 108, 73, 124, 97, 84, 96, 119, 68, 95, 4},
    {30, 11, 90, 90, 175, 169, 90, 73, 117, 82, 124, 104, 79, 88, 116, 67, 102, 3},
    {9, 12, 90, 60, 178, 172, 87, 73, 72, 15, 154, 104, 79, 88, 111, 64, 102, 3},
    {9, 11, 95, 90, 147, 174, 90, 73, 65, 71, 94, 107, 75, 102, 124, 64, 102, 0},
};

/// The standard gait of Table I as a genome.
proto::GaitGenome standard_gait();
/// Table II's best evolved gait as a genome.
proto::GaitGenome paper7_best_gait();
/// The servo mapping of `model` (a kondo17 model). @throws InvalidInput if a DOF is missing.
ServoMapping servo_mapping(const ArticulatedModel& model);

}  // namespace evo::sim::kondo17
