#include "algorithms/cpg/network_genome.hpp"

#include <cmath>

#include "algorithms/contracts.hpp"

namespace evo::algorithms::cpg {

GeneRanges default_ranges(Model model) {
  switch (model) {
    case Model::kEkeberg: return {0.0, 1.0, 0.0, 2.0};
    case Model::kCtrnn: return {-5.0, 5.0, -5.0, 5.0};
    case Model::kMatsuoka: return {0.0, 2.0, -3.0, 3.0};
    case Model::kOscillator: return {0.05, 1.0, -1.0, 1.0};
  }
  EVO_DEMAND(false);
}

NetworkLayout::NetworkLayout(Model model, int max_units)
    : NetworkLayout(model, max_units, default_ranges(model)) {}

NetworkLayout::NetworkLayout(Model model, int max_units, GeneRanges ranges)
    : model_(model), max_units_(max_units), ranges_(ranges) {
  EVO_DEMAND(max_units >= 1);
  EVO_DEMAND(ranges.bias_lower <= ranges.bias_upper && ranges.weight_lower <= ranges.weight_upper);
  if (model == Model::kOscillator) EVO_DEMAND(ranges.bias_lower > 0.0);
}

std::vector<double> NetworkLayout::lower() const {
  std::vector<double> lo(size(), 0.0);
  for (int u = 0; u < max_units_; ++u) {
    lo[gene(u, kBias)] = ranges_.bias_lower;
    lo[gene(u, kTimeScale)] = -kTimeScaleExponent;
    lo[gene(u, kInitial)] = -kInitialRange;
    for (int j = 0; j < max_units_; ++j) {
      for (int f = 1; f < genes_per_connection(); ++f) lo[connection(u, j, f)] = ranges_.weight_lower;
    }
  }
  return lo;
}

std::vector<double> NetworkLayout::upper() const {
  std::vector<double> hi(size(), 1.0);
  for (int u = 0; u < max_units_; ++u) {
    hi[gene(u, kBias)] = ranges_.bias_upper;
    hi[gene(u, kTimeScale)] = kTimeScaleExponent;
    hi[gene(u, kInitial)] = kInitialRange;
    for (int j = 0; j < max_units_; ++j) {
      for (int f = 1; f < genes_per_connection(); ++f) hi[connection(u, j, f)] = ranges_.weight_upper;
    }
  }
  return hi;
}

CpgNetwork NetworkLayout::decode(const std::vector<double>& genes,
                                 const ModelConstants& constants) const {
  EVO_DEMAND(genes.size() == size());
  std::vector<int> active;
  for (int u = 0; u < max_units_; ++u) {
    if (gene_bit(genes[gene(u, kActive)])) active.push_back(u);
  }
  const std::size_t n = active.size();
  std::vector<CpgUnit> units;
  units.reserve(n);
  for (const int u : active) {
    CpgUnit unit;
    unit.output = gene_bit(genes[gene(u, kOutput)]);
    unit.sign = gene_bit(genes[gene(u, kSign)]) ? 1.0 : -1.0;
    unit.bias = genes[gene(u, kBias)];
    unit.time_scale = std::exp2(genes[gene(u, kTimeScale)]);
    unit.initial = genes[gene(u, kInitial)];
    units.push_back(unit);
  }
  std::vector<double> weights(n * n, 0.0);
  std::vector<double> velocity;
  if (model_ == Model::kOscillator) velocity.assign(n * n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < n; ++j) {
      const int to = active[i];
      const int from = active[j];
      if (!gene_bit(genes[connection(to, from, 0)])) continue;
      weights[i * n + j] = genes[connection(to, from, 1)];
      if (model_ == Model::kOscillator) velocity[i * n + j] = genes[connection(to, from, 2)];
    }
  }
  return CpgNetwork(model_, constants, std::move(units), std::move(weights), std::move(velocity));
}

}  // namespace evo::algorithms::cpg
