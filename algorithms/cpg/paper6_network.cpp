#include "algorithms/cpg/paper6_network.hpp"

#include <algorithm>

#include "algorithms/contracts.hpp"
#include "algorithms/cpg/network_genome.hpp"

namespace evo::algorithms::cpg {
namespace {

constexpr int kNeurons = 2 * kPaper6Joints;

// The target joint of connection group g from the hip1 CPG of `side` (0 left, 1 right).
int target_joint(int group, int side) {
  const int base = side == 0 ? kLeftHip1 : kRightHip1;
  switch (group) {
    case 0: return base + 1;  // hip2
    case 1: return base + 2;  // hip3
    case 2: return base + 3;  // knee
    case 3: return base + 4;  // ankle
    case 4: return base + 5;  // foot
    case 5: return side == 0 ? kRightHip1 : kLeftHip1;
    case 6: return kWaist1;
    case 7: return kWaist2;
  }
  EVO_DEMAND(false);
}

CpgNetwork build(const std::vector<double>& genes, double time_scale) {
  EVO_DEMAND(time_scale > 0.0);
  EVO_DEMAND(genes.size() == static_cast<std::size_t>(kPaper6Genes));
  std::vector<CpgUnit> units(kNeurons);
  for (int j = 0; j < kPaper6Joints; ++j) {
    const bool fast = j == kLeftKnee || j == kRightKnee || j == kWaist1;
    for (int k = 0; k < 2; ++k) {
      CpgUnit& u = units[static_cast<std::size_t>(2 * j + k)];
      u.bias = kPaper6U0;
      u.time_scale = (fast ? 0.5 : 1.0) * time_scale;  // Paper VI: τ_u, τ_v halved at knees and waist1
      u.sign = k == 0 ? 1.0 : -1.0;
      u.output = true;
    }
  }
  // Ours: start the flexor of every left joint and the extensor of every right joint (and of
  // the waist) slightly excited, so the two legs begin in antiphase.
  for (int j = 0; j < kPaper6Joints; ++j) {
    const bool left = j <= kLeftFoot;
    units[static_cast<std::size_t>(2 * j + (left ? 0 : 1))].initial = 0.1;
  }
  std::vector<double> w(static_cast<std::size_t>(kNeurons * kNeurons), 0.0);
  auto at = [&](int to, int from) -> double& { return w[static_cast<std::size_t>(to * kNeurons + from)]; };
  for (int j = 0; j < kPaper6Joints; ++j) {
    at(2 * j, 2 * j + 1) = kPaper6MutualInhibition;
    at(2 * j + 1, 2 * j) = kPaper6MutualInhibition;
  }
  for (int c = 0; c < kPaper6Connections; ++c) {
    if (!gene_bit(genes[static_cast<std::size_t>(c)])) continue;
    const double weight = genes[static_cast<std::size_t>(kPaper6Connections + c)];
    const int group = c / 4;
    const int a = (c / 2) % 2;  // source neuron
    const int b = c % 2;        // target neuron
    for (int side = 0; side < 2; ++side) {
      const int source = side == 0 ? kLeftHip1 : kRightHip1;
      const int target = target_joint(group, side);
      // The right hip's mirrored connection to the frontal waist swaps flexor and extensor.
      const int tb = (side == 1 && group == 7) ? 1 - b : b;
      at(2 * target + tb, 2 * source + a) = weight;
    }
  }
  return CpgNetwork(Model::kMatsuoka, ModelConstants{}, std::move(units), std::move(w));
}

}  // namespace

Paper6Network::Paper6Network(const std::vector<double>& genes, bool feedback, double time_scale)
    : network_(build(genes, time_scale)), feedback_on_(feedback) {
  const std::size_t f = 2 * kPaper6Connections;
  for (std::size_t i = 0; i < 16; ++i) w_[i] = genes[f + i];
  for (std::size_t i = 0; i < 4; ++i) c_[i] = genes[f + 16 + i];
}

std::vector<double> Paper6Network::lower(double weight_bound, double feedback_bound) {
  std::vector<double> lo(kPaper6Genes, 0.0);
  for (int c = 0; c < kPaper6Connections; ++c) lo[static_cast<std::size_t>(kPaper6Connections + c)] = -weight_bound;
  for (int i = 0; i < kPaper6FeedbackParams; ++i) lo[static_cast<std::size_t>(2 * kPaper6Connections + i)] = -feedback_bound;
  return lo;
}

std::vector<double> Paper6Network::upper(double weight_bound, double feedback_bound) {
  std::vector<double> hi(kPaper6Genes, 1.0);
  for (int c = 0; c < kPaper6Connections; ++c) hi[static_cast<std::size_t>(kPaper6Connections + c)] = weight_bound;
  for (int i = 0; i < kPaper6FeedbackParams; ++i) hi[static_cast<std::size_t>(2 * kPaper6Connections + i)] = feedback_bound;
  return hi;
}

void Paper6Network::add_bias_scale(double scale, double* external) {
  for (int j = 0; j < kPaper6Joints; ++j) {
    if (j == kLeftHip2 || j == kRightHip2) continue;
    external[2 * j] += (scale - 1.0) * kPaper6U0;
    external[2 * j + 1] += (scale - 1.0) * kPaper6U0;
  }
}

std::map<std::string, std::vector<std::uint32_t>> Paper6Network::gene_groups() {
  // Connection group g (see the header) holds connections 4g..4g+3; feedback pair i (1..8)
  // is genes 64 + 2(i-1) and 65 + 2(i-1); the constants c1..c4 are genes 80..83.
  constexpr std::uint32_t kFeedback = 2 * kPaper6Connections;
  auto joint = [](int group, int pair, std::vector<std::uint32_t> constants) {
    std::vector<std::uint32_t> genes;
    for (int k = 0; k < 4; ++k) {
      const auto c = static_cast<std::uint32_t>(4 * group + k);
      genes.push_back(c);
      genes.push_back(kPaper6Connections + c);
    }
    genes.push_back(kFeedback + 2 * static_cast<std::uint32_t>(pair - 1));
    genes.push_back(kFeedback + 2 * static_cast<std::uint32_t>(pair - 1) + 1);
    for (const std::uint32_t c : constants) genes.push_back(kFeedback + 16 + c);
    std::sort(genes.begin(), genes.end());
    return genes;
  };
  std::map<std::string, std::vector<std::uint32_t>> groups;
  groups["hip2"] = joint(0, 4, {});
  groups["hip3"] = joint(1, 5, {});
  groups["knee"] = joint(2, 6, {});
  groups["ankle"] = joint(3, 7, {});
  groups["foot"] = joint(4, 8, {3});
  groups["hip1"] = joint(5, 3, {2});
  groups["waist1"] = joint(6, 1, {0, 1});
  groups["waist2"] = joint(7, 2, {});
  auto join = [&](const char* a, const char* b) {
    std::vector<std::uint32_t> genes = groups[a];
    genes.insert(genes.end(), groups[b].begin(), groups[b].end());
    std::sort(genes.begin(), genes.end());
    return genes;
  };
  groups["ankles"] = join("ankle", "foot");
  groups["waist"] = join("waist1", "waist2");
  for (std::uint32_t g = 0; g < kFeedback; ++g) groups["connections"].push_back(g);
  for (std::uint32_t g = kFeedback; g < kPaper6Genes; ++g) groups["feedback"].push_back(g);
  return groups;
}

void Paper6Network::feedback(const Paper6Sensors& s, double* external) const {
  for (int i = 0; i < kNeurons; ++i) external[i] = 0.0;
  if (!feedback_on_) return;
  const double el = s.contact[0] ? 1.0 : 0.0, er = s.contact[1] ? 1.0 : 0.0;
  const double pl = 1.0 - el, pr = 1.0 - er;
  const double lu = s.thigh[0], ru = s.thigh[1], ll = s.shank[0], rl = s.shank[1];
  const double c1 = c_[0], c2 = c_[1], c3 = c_[2], c4 = c_[3];
  // G_J for unit weight and the index i (1..8) of its weight pair.
  std::array<double, kPaper6Joints> g{};
  std::array<int, kPaper6Joints> wi{};
  g[kWaist1] = c1 * s.torso + pr * (c2 * ru + rl) + pl * (c2 * lu + ll);  wi[kWaist1] = 1;
  g[kWaist2] = lu - ru;                                                    wi[kWaist2] = 2;
  g[kLeftHip1] = lu - ru + c3 * er;   wi[kLeftHip1] = 3;
  g[kRightHip1] = ru - lu + c3 * el;  wi[kRightHip1] = 3;
  g[kLeftHip2] = el * lu;             wi[kLeftHip2] = 4;
  g[kRightHip2] = er * ru;            wi[kRightHip2] = 4;
  g[kLeftHip3] = s.hip3[0];           wi[kLeftHip3] = 5;
  g[kRightHip3] = s.hip3[1];          wi[kRightHip3] = 5;
  g[kLeftKnee] = er * rl;             wi[kLeftKnee] = 6;
  g[kRightKnee] = el * ll;            wi[kRightKnee] = 6;
  g[kLeftAnkle] = el * lu;            wi[kLeftAnkle] = 7;
  g[kRightAnkle] = er * ru;           wi[kRightAnkle] = 7;
  g[kLeftFoot] = el * ll + er * c4 * rl;   wi[kLeftFoot] = 8;
  g[kRightFoot] = er * rl + el * c4 * ll;  wi[kRightFoot] = 8;
  for (int j = 0; j < kPaper6Joints; ++j) {
    const auto i = static_cast<std::size_t>(wi[static_cast<std::size_t>(j)] - 1);
    external[2 * j] = w_[2 * i] * g[static_cast<std::size_t>(j)];
    external[2 * j + 1] = w_[2 * i + 1] * g[static_cast<std::size_t>(j)];
  }
}

}  // namespace evo::algorithms::cpg
