#pragma once
// Paper VI's CPG network for the 14-DOF biped (docs/papers/cpg.md): one Matsuoka half-centre (flexor
// and extensor neuron) per joint with the paper's fixed parameters (knees and the sagittal
// waist at double frequency: τ_u, τ_v halved), 32 evolvable connections mirrored left/right,
// and the 20-parameter feedback network of Paper VI eqs. 5-18 gated by foot contact.
//
// Joint CPGs J (neurons 2J flexor, 2J+1 extensor): per side hip1 (sagittal), hip2 (frontal),
// hip3 (vertical axis), knee, ankle (sagittal), foot (frontal), left 0-5, right 6-11, then
// waist1 (sagittal) 12 and waist2 (frontal) 13. A joint's output is ψ_J = y_flexor − y_extensor.
//
// Connections (Paper VI §III-B, Fig. 3): the hip1 CPG of a side may connect to the other five
// ipsilateral joint CPGs, the contralateral hip1 CPG and both waist CPGs: 8 target CPGs,
// each "full connection" of 4 neuron pairs (flexor/extensor to flexor/extensor): 32
// connections, index c = 4 g + 2 a + b with target group g (0 hip2, 1 hip3, 2 knee, 3 ankle,
// 4 foot, 5 contralateral hip1, 6 waist1, 7 waist2), source neuron a and target neuron b
// (0 flexor, 1 extensor). The right side uses the same 32 genes (mirror symmetry); since a
// mirrored movement of a frontal-plane or vertical-axis joint is a rotation the other way,
// the right hip's connections to waist2 swap the target's flexor and extensor, and the
// problem negates the right hip2, hip3 and foot outputs (mirrored DOFs).
//
// Genome: 84 real genes: 32 presence genes in [0, 1] (present when ≥ 0.5: Paper VI's binary
// chromosome as thresholded reals), 32 weights, then the 20 feedback parameters
// w1f, w1e, ..., w8f, w8e, c1, c2, c3, c4.
//
// Feedback (eqs. 5-18; f added to the τ_u u̇ equation, eq. 4): with G_J the bracketed
// expression of joint J for unit weight, the flexor gets w_i^f G_J and the extensor w_i^e G_J:
//   waist1: G = c1 θw + p_r (c2 θr,u + θr,l) + p_l (c2 θl,u + θl,l)        (w1; eq. 5's
//           "θl,r" read as θl,l, the left lower leg, by symmetry with the right term)
//   waist2: θl,u − θr,u (w2);  hip1,l: θl,u − θr,u + c3 e_r (w3);  hip2,l: e_l θl,u (w4);
//   hip3,l: θhip3,l (w5);  knee_l: e_r θr,l (w6);  ankle_l: e_l θl,u (w7);
//   foot_l: e_l θl,l + e_r c4 θr,l (w8); the right side mirrored (eqs. 13-18).
// e = foot on the ground, p = 1 − e. Angles: θw torso, θ·,u thigh and θ·,l lower leg to the
// vertical in the sagittal plane; θhip3 the hip3 joint angle (the right one mirrored).

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "algorithms/cpg/models.hpp"

namespace evo::algorithms::cpg {

/// The 14 joint CPGs of Paper VI's network.
enum Paper6Joint : int {
  kLeftHip1, kLeftHip2, kLeftHip3, kLeftKnee, kLeftAnkle, kLeftFoot,
  kRightHip1, kRightHip2, kRightHip3, kRightKnee, kRightAnkle, kRightFoot,
  kWaist1, kWaist2, kPaper6Joints
};

/// Sensor readings the feedback network uses (index 0 left, 1 right).
struct Paper6Sensors {
  double torso{0.0};                  // θw, rad
  std::array<double, 2> thigh{};      // θ·,u
  std::array<double, 2> shank{};      // θ·,l
  std::array<double, 2> hip3{};       // θhip3 (right mirrored by the caller)
  std::array<bool, 2> contact{};      // e (foot on the ground)
};

/// Paper VI: "the total number of connections ... sums up to 32"; 20 feedback parameters.
inline constexpr int kPaper6Connections = 32;
inline constexpr int kPaper6FeedbackParams = 20;
inline constexpr int kPaper6Genes = 2 * kPaper6Connections + kPaper6FeedbackParams;
// Gene ranges (ours; Paper VI gives none): connection weights within the half-centre's own
// mutual inhibition (|w| ≤ 2), feedback weights and constants in [-2, 2].
inline constexpr double kPaper6WeightBound = 2.0;
inline constexpr double kPaper6FeedbackBound = 2.0;

/// Paper VI's network decoded from its 84 genes (see the file comment).
class Paper6Network {
 public:
  /// @pre genes.size() == kPaper6Genes, all finite (callers check network data first).
  /// `feedback` false: the feedback network is off (Paper VI Table I "no"). `time_scale`
  /// multiplies every unit's τ_u and τ_v (thesis §5.5.2 speed control: > 1 slower).
  Paper6Network(const std::vector<double>& genes, bool feedback, double time_scale = 1.0);

  const CpgNetwork& network() const { return network_; }
  /// Per-gene bounds of the 84 genes: presence genes [0, 1], connection weights
  /// [-weight_bound, weight_bound], feedback parameters [-feedback_bound, feedback_bound].
  static std::vector<double> lower(double weight_bound = kPaper6WeightBound,
                                   double feedback_bound = kPaper6FeedbackBound);
  static std::vector<double> upper(double weight_bound = kPaper6WeightBound,
                                   double feedback_bound = kPaper6FeedbackBound);

  /// The weight from neuron `from` to neuron `to` (0 = absent).
  double weight(int to, int from) const { return network_.weight(to, from); }
  /// Writes the feedback f of all 28 neurons into `external` (28 values); zeros if off.
  void feedback(const Paper6Sensors& sensors, double* external) const;
  /// ψ_J of joint `joint` from an integrator of network().
  static double joint_output(const Rk4Integrator& rk4, int joint) {
    return rk4.unit_output(2 * joint) - rk4.unit_output(2 * joint + 1);
  }
  bool feedback_on() const { return feedback_on_; }
  /// Gait modulation (thesis §5.5.2): adds (scale − 1) u0 to the drive of every neuron but
  /// the hip2 CPGs' ("the bias of the hip2 joints must stay 1.0"), which scales their tonic
  /// input to scale · u0: the amplitude follows (∝ u0) and scale 0 stops the rhythm
  /// (stop-and-go); ramping it back restarts the gait. Adds to `external` (28 values).
  static void add_bias_scale(double scale, double* external);
  /// The genes of each joint's CPG, by name: its incoming connections (presence and weight
  /// genes) and its feedback weights and constants. "hip1" (the contralateral hip1
  /// connections, w3, c3), "hip2", "hip3", "knee", "ankle" (sagittal), "foot" (frontal
  /// ankle, w8, c4), "waist1" (w1, c1, c2), "waist2"; and "ankles" (ankle and foot), "waist"
  /// (both waist CPGs), "connections" (genes 0-63) and "feedback" (64-83).
  static std::map<std::string, std::vector<std::uint32_t>> gene_groups();

 private:
  CpgNetwork network_;
  std::array<double, 16> w_{};  // w1f, w1e, ..., w8f, w8e
  std::array<double, 4> c_{};
  bool feedback_on_;
};

}  // namespace evo::algorithms::cpg
