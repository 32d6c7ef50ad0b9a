#include "algorithms/representations/gait.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "algorithms/contracts.hpp"
#include "algorithms/detail/checks.hpp"

namespace evo::algorithms {
namespace {

constexpr const char* kSchemaPath = "schema.gait.";
constexpr const char* kVariationPath = "demes.variation.gait.";
constexpr int kDefaultInitialStates = 6;  // ours: the standard gait's length
// The largest rate scales and genes per state a job may set (a probability scale / K above 1
// is clamped to 1).
constexpr double kMaxRateScale = 1e9;
constexpr double kMaxFreePerState = 100000;

std::string range_text(int lo, int hi) {
  return "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
}

}  // namespace

gait::GaitBounds gait_bounds(const proto::GaitSchema& schema) {
  gait::GaitBounds bounds;
  if (schema.servos() == 0 || schema.servos() > 1000) {
    throw InvalidInput(std::string(kSchemaPath) + "servos: " + std::to_string(schema.servos()) +
                       " must be in [1, 1000]");
  }
  bounds.servos = static_cast<int>(schema.servos());
  bounds.angle_min = schema.angle_min();
  bounds.angle_max = schema.has_angle_max() ? schema.angle_max() : gait::kPaper7AngleMax;
  if (bounds.angle_min >= bounds.angle_max) {
    throw InvalidInput(std::string(kSchemaPath) + "angle_max: " +
                       std::to_string(bounds.angle_max) + " must exceed angle_min " +
                       std::to_string(bounds.angle_min));
  }
  bounds.ramp_max = schema.has_ramp_max() ? schema.ramp_max() : gait::kPaper7RampMax;
  if (bounds.ramp_max < 0) {
    throw InvalidInput(std::string(kSchemaPath) + "ramp_max: " + std::to_string(bounds.ramp_max) +
                       " is negative");
  }
  bounds.max_states = static_cast<int>(detail::set_or(schema.has_max_states(), schema.max_states(),
                                                      static_cast<std::uint32_t>(gait::kPaper7MaxStates),
                                                      {1.0, 1000.0}, std::string(kSchemaPath) + "max_states",
                                                      "Paper VII's 10"));
  bounds.frozen.assign(static_cast<std::size_t>(bounds.servos), false);
  for (const std::uint32_t servo : schema.frozen()) {
    if (servo >= schema.servos()) {
      throw InvalidInput(std::string(kSchemaPath) + "frozen: servo " + std::to_string(servo) +
                         " outside [0, " + std::to_string(bounds.servos - 1) + "]");
    }
    bounds.frozen[servo] = true;
  }
  return bounds;
}

void validate_gait(const proto::Genome& genome, const gait::GaitBounds& bounds) {
  if (genome.kind_case() != proto::Genome::kGait) {
    throw InvalidInput("genome: not a gait genome (kind " +
                       std::to_string(static_cast<int>(genome.kind_case())) + ")");
  }
  const auto& states = genome.gait().states();
  if (states.empty() || states.size() > bounds.max_states) {
    throw InvalidInput("genome.gait.states: " + std::to_string(states.size()) +
                       " states outside [1, " + std::to_string(bounds.max_states) + "]");
  }
  for (int i = 0; i < states.size(); ++i) {
    const proto::GaitState& state = states[i];
    const std::string path = "genome.gait.states[" + std::to_string(i) + "]";
    if (state.angles_size() != bounds.servos) {
      throw InvalidInput(path + ".angles: " + std::to_string(state.angles_size()) +
                         " set values, expected " + std::to_string(bounds.servos));
    }
    for (int j = 0; j < bounds.servos; ++j) {
      const int value = state.angles(j);
      if (value < bounds.angle_min || value > bounds.angle_max) {
        throw InvalidInput(path + ".angles[" + std::to_string(j) + "]: " +
                           std::to_string(value) + " outside " +
                           range_text(bounds.angle_min, bounds.angle_max));
      }
    }
    if (state.ramp() < 0 || state.ramp() > bounds.ramp_max) {
      throw InvalidInput(path + ".ramp: " + std::to_string(state.ramp()) + " outside " +
                         range_text(0, bounds.ramp_max));
    }
  }
}

GaitRepresentation::GaitRepresentation(const proto::GenomeSchema& schema,
                                       const proto::GaitVariationSpec& variation) {
  if (schema.kind() != proto::GenomeSchema::GAIT) {
    throw InvalidInput("schema.kind: " + proto::GenomeSchema::Kind_Name(schema.kind()) +
                       " is not GAIT (a gait variation needs gait genomes)");
  }
  bounds_ = gait_bounds(schema.gait());
  const std::string path(kVariationPath);
  rates_.angle_step = detail::set_or(variation.has_angle_step(), variation.angle_step(), gait::kPaper7AngleStep,
                                     {1.0, static_cast<double>(bounds_.angle_max - bounds_.angle_min)},
                                     path + "angle_step", "Paper VII's 5");
  rates_.parametric_scale =
      detail::set_or(variation.has_parametric_scale(), variation.parametric_scale(), gait::kPaper7ParametricScale,
                     {0.0, kMaxRateScale, true}, path + "parametric_scale", "Paper VII's 2");
  rates_.free_per_state = static_cast<int>(
      detail::set_or(variation.has_free_per_state(), variation.free_per_state(),
                     static_cast<std::uint32_t>(gait::kPaper7FreePerState), {1.0, kMaxFreePerState},
                     path + "free_per_state", "Paper VII's 13"));
  rates_.structural_scale =
      detail::set_or(variation.has_structural_scale(), variation.structural_scale(), gait::kPaper7StructuralScale,
                     {0.0, kMaxRateScale}, path + "structural_scale", "Paper VII's 1/3");
  if (schema.gait().seed().states_size() > 0) {
    proto::Genome seed;
    *seed.mutable_gait() = schema.gait().seed();
    try {
      validate_gait(seed, bounds_);
    } catch (const InvalidInput& error) {
      throw InvalidInput(std::string(kSchemaPath) + "seed: " + error.what());
    }
    seed_ = schema.gait().seed();
  }
  initial_states_ = static_cast<int>(
      detail::set_or(schema.gait().has_initial_states(), schema.gait().initial_states(),
                     static_cast<std::uint32_t>(kDefaultInitialStates), {1.0, 1000.0},
                     std::string(kSchemaPath) + "initial_states", "6"));
  if (initial_states_ > bounds_.max_states) {
    throw InvalidInput(std::string(kSchemaPath) + "initial_states: " +
                       std::to_string(initial_states_) + " exceeds max_states " +
                       std::to_string(bounds_.max_states));
  }
}

proto::Genome GaitRepresentation::random_genome(Rng& rng) const {
  proto::Genome genome;
  if (seed_.states_size() > 0) {
    *genome.mutable_gait() = seed_;
    mutate(genome, rng);
    return genome;
  }
  auto& gait = *genome.mutable_gait();
  for (int i = 0; i < initial_states_; ++i) {
    proto::GaitState& state = *gait.add_states();
    for (int j = 0; j < bounds_.servos; ++j) {
      state.add_angles(static_cast<int>(rng.uniform_int(bounds_.angle_min, bounds_.angle_max)));
    }
    state.set_ramp(static_cast<int>(rng.uniform_int(0, bounds_.ramp_max)));
  }
  return genome;
}

std::pair<proto::Genome, proto::Genome> GaitRepresentation::crossover(const proto::Genome& first,
                                                                      const proto::Genome& second,
                                                                      Rng& /*rng*/) const {
  return {first, second};
}

void GaitRepresentation::mutate(proto::Genome& genome, Rng& rng) const {
  EVO_DEMAND(genome.kind_case() == proto::Genome::kGait);
  gait::mutate_parameters(*genome.mutable_gait(), bounds_, rates_, rng);
  gait::insert_states(*genome.mutable_gait(), bounds_, rates_, rng);
}

void GaitRepresentation::validate(const proto::Genome& genome) const {
  validate_gait(genome, bounds_);
}

double GaitRepresentation::diversity(const std::vector<const proto::Genome*>& genomes) const {
  if (genomes.size() < 2) return 0.0;
  const int per_state = bounds_.servos + 1;
  double sum = 0.0;
  std::size_t pairs = 0;
  for (std::size_t a = 0; a < genomes.size(); ++a) {
    for (std::size_t b = a + 1; b < genomes.size(); ++b) {
      const auto& x = genomes[a]->gait().states();
      const auto& y = genomes[b]->gait().states();
      const int common = std::min(x.size(), y.size());
      const int longest = std::max(x.size(), y.size());
      int differing = (longest - common) * per_state;
      for (int i = 0; i < common; ++i) {
        for (int j = 0; j < std::min(x[i].angles_size(), y[i].angles_size()); ++j) {
          differing += x[i].angles(j) != y[i].angles(j) ? 1 : 0;
        }
        differing += x[i].ramp() != y[i].ramp() ? 1 : 0;
      }
      sum += longest == 0 ? 0.0 : static_cast<double>(differing) / (longest * per_state);
      ++pairs;
    }
  }
  return sum / static_cast<double>(pairs);
}

}  // namespace evo::algorithms
