// The pilot-study problems cpg.oscillation and cpg.signal (thesis §5.4): genomes decoded into
// networks, the oscillation test, the least-squares fit to a target, divergence and bad input.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>

#include <unistd.h>

#include "algorithms/contracts.hpp"
#include "algorithms/cpg/network_genome.hpp"
#include "tests/sim/problems/typed_spec.hpp"
#include "sim/problems/builtin.hpp"
#include "sim/problems/detail/target_signal.hpp"

namespace evo::sim {
namespace {

namespace cpg = algorithms::cpg;
using L = cpg::NetworkLayout;

proto::ProblemSpec spec(const std::string& name, const std::string& model,
                        const std::string& more = "") {
  proto::ProblemSpec s = typed_spec(name, "network { model: " + model + " }");
  add_params(s, more);
  return s;
}

proto::Genome to_genome(const std::vector<double>& genes) {
  proto::Genome g;
  for (const double v : genes) g.mutable_real()->add_values(v);
  return g;
}

// Paper VI's half-centre as a 5-unit Matsuoka genome: units 0 (ψ +) and 1 (ψ −) with
// u0 = 1 inhibiting each other with w = −2; units 2..4 inactive.
std::vector<double> half_centre_genes(const L& layout) {
  std::vector<double> g = layout.lower();
  for (int u = 0; u < 2; ++u) {
    g[layout.gene(u, L::kActive)] = 1.0;
    g[layout.gene(u, L::kOutput)] = 1.0;
    g[layout.gene(u, L::kSign)] = u == 0 ? 1.0 : 0.0;
    g[layout.gene(u, L::kBias)] = 1.0;
    g[layout.gene(u, L::kTimeScale)] = 0.0;
    g[layout.gene(u, L::kInitial)] = u == 0 ? 0.1 : 0.0;
    g[layout.connection(u, 1 - u, 0)] = 1.0;
    g[layout.connection(u, 1 - u, 1)] = -2.0;
  }
  return g;
}

TEST(CpgOscillation, Paper6HalfCentreOscillatesAndASingleUnitDoesNot) {
  const auto problem = builtin_problems().make(spec("cpg.oscillation", "MATSUOKA"));
  const L layout(cpg::Model::kMatsuoka, 5);
  const auto e = problem->evaluate(to_genome(half_centre_genes(layout)), 1);
  EXPECT_EQ(e.measures.at("oscillating"), 1.0);
  EXPECT_NEAR(e.fitness, 1.1246, 1e-3);  // peak-to-peak of ψ = y1 − y2
  EXPECT_NEAR(e.measures.at("period"), 0.563, 0.01);
  EXPECT_EQ(e.measures.at("units"), 2.0);

  auto single = half_centre_genes(layout);
  single[layout.gene(1, L::kActive)] = 0.0;
  const auto lone = problem->evaluate(to_genome(single), 1);
  EXPECT_EQ(lone.measures.at("oscillating"), 0.0);
  EXPECT_LT(lone.fitness, 1e-6);
  EXPECT_EQ(lone.measures.at("units"), 1.0);
}

TEST(CpgOscillation, ADivergingNetworkEndsWithFitnessZeroAndIsFlagged) {
  const auto problem = builtin_problems().make(spec("cpg.oscillation", "MATSUOKA"));
  const L layout(cpg::Model::kMatsuoka, 5);
  // All five units excite each other and themselves with the largest weight: Σw = 15 > 1 + β.
  std::vector<double> g = layout.upper();
  const auto e = problem->evaluate(to_genome(g), 1);
  EXPECT_EQ(e.measures.at("diverged"), 1.0);
  EXPECT_EQ(e.fitness, 0.0);
  EXPECT_EQ(e.measures.at("oscillating"), 0.0);
}

TEST(CpgOscillation, MalformedGenomesAreInvalidInput) {
  const auto problem = builtin_problems().make(spec("cpg.oscillation", "OSCILLATOR"));
  const L layout(cpg::Model::kOscillator, 5);
  auto g = layout.lower();
  EXPECT_NO_THROW(problem->evaluate(to_genome(g), 1));
  g.pop_back();
  EXPECT_THROW(problem->evaluate(to_genome(g), 1), InvalidInput);
  g = layout.lower();
  g[layout.gene(0, L::kBias)] = 0.0;  // E = 0 is outside [0.05, 1] (and would divide by 0)
  EXPECT_THROW(problem->evaluate(to_genome(g), 1), InvalidInput);
  g = layout.lower();
  g[3] = std::nan("");
  EXPECT_THROW(problem->evaluate(to_genome(g), 1), InvalidInput);
}

TEST(CpgOscillation, OldFormAndOutOfRangeParametersAreRefusedByName) {
  proto::ProblemSpec old_form;
  old_form.set_name("cpg.oscillation");
  (*old_form.mutable_options())["model"] = "ctrnn";
  EXPECT_THAT([&] { builtin_problems().make(old_form); },
              ::testing::ThrowsMessage<InvalidInput>(
                  ::testing::HasSubstr("this one is now problem.cpg_oscillation.network.model")));
  EXPECT_THAT([] { builtin_problems().make(spec("cpg.oscillation", "CTRNN", "network { max_units: 21 }")); },
              ::testing::ThrowsMessage<InvalidInput>(::testing::HasSubstr(
                  "problem.cpg_oscillation.network.max_units: 21 is outside [1, 20]")));
  EXPECT_THAT([] { builtin_problems().make(spec("cpg.oscillation", "CTRNN", "network { time_step: 0.1 }")); },
              ::testing::ThrowsMessage<InvalidInput>(::testing::HasSubstr(
                  "problem.cpg_oscillation.network.time_step: 0.1 is outside [1e-05, 0.005]")));
  EXPECT_THAT([] { builtin_problems().make(spec("cpg.oscillation", "CTRNN", "settle_time: 10")); },
              ::testing::ThrowsMessage<InvalidInput>(::testing::HasSubstr(
                  "problem.cpg_oscillation.settle_time: must be below duration")));
}

std::filesystem::path write_sine(double cycle) {
  const auto path = std::filesystem::temp_directory_path() / ("cpg_sine_" + std::to_string(::getpid()) + ".signal");
  std::ofstream out(path);
  out << "# a sine wave\ncycle_seconds " << cycle << "\n";
  for (int p = 0; p < 100; p += 2) out << p << ' ' << std::sin(2 * std::numbers::pi * p / 100.0) << "\n";
  return path;
}

TEST(CpgSignal, AHalfCentreFitsASineOfItsOwnPeriodFarBetterThanSilence) {
  const auto file = write_sine(0.563);
  auto s = spec("cpg.signal", "MATSUOKA", "signal: \"" + file.string() + "\"");
  const auto problem = builtin_problems().make(s);
  const L layout(cpg::Model::kMatsuoka, 5);
  // u0 = 1.778 scales ψ's peak-to-peak from 1.1246 (u0 = 1) to 2, the sine's.
  auto genes = half_centre_genes(layout);
  genes[layout.gene(0, L::kBias)] = genes[layout.gene(1, L::kBias)] = 1.778;
  const auto fit = problem->evaluate(to_genome(genes), 1);
  const auto unscaled = problem->evaluate(to_genome(half_centre_genes(layout)), 1);
  const auto silent = problem->evaluate(to_genome(layout.lower()), 1);
  std::filesystem::remove(file);
  // No output: the error is the mean of sin² over whole cycles, 1/2.
  EXPECT_NEAR(silent.measures.at("error"), 0.5, 0.01);
  EXPECT_NEAR(silent.fitness, 2.0, 0.05);
  // ψ is not a pure sine (flat tops while one neuron is silent): about 0.05, a tenth of silence.
  EXPECT_LT(fit.measures.at("error"), 0.06);
  // At half the amplitude the error is about mean((0.56 - 1)² sin²) ≈ 0.1.
  EXPECT_NEAR(unscaled.measures.at("error"), 0.1, 0.03);
  EXPECT_NEAR(fit.fitness, 1.0 / fit.measures.at("error"), 1e-9);
  // Deterministic.
  EXPECT_EQ(problem->evaluate(to_genome(genes), 7).fitness, fit.fitness);
}

TEST(CpgSignal, TheShippedTargetsLoadNormalised) {
  for (const std::string name : {"hip", "knee", "ankle", "sawtooth", "spikes"}) {
    const auto signal = detail::TargetSignal::load("cpg/signals/" + name + ".signal");
    EXPECT_EQ(signal.cycle_seconds(), 1.0) << name;
    double lo = 1e9, hi = -1e9;
    for (int k = 0; k < 1000; ++k) {
      lo = std::min(lo, signal.at(k * 0.001));
      hi = std::max(hi, signal.at(k * 0.001));
    }
    EXPECT_NEAR(lo, -1.0, 1e-9) << name;
    EXPECT_NEAR(hi, 1.0, 1e-9) << name;
  }
  const auto knee = detail::TargetSignal::load("cpg/signals/knee.signal");
  EXPECT_EQ(knee.raw_max(), 62.0);  // peak swing flexion at 75 %
  EXPECT_NEAR(knee.at(0.75), 1.0, 1e-12);
  EXPECT_NEAR(knee.at(1.75), 1.0, 1e-12);  // periodic
  // Halfway between 70 % (57°) and 75 % (62°): 59.5°.
  EXPECT_NEAR(knee.at(0.725), 2.0 * (59.5 - 3.0) / 59.0 - 1.0, 1e-12);
}

TEST(CpgSignal, BadSignalFilesNameFileAndLine) {
  auto expect_error = [](const std::string& text, const std::string& part) {
    try {
      detail::TargetSignal::parse(text, "x.signal");
      FAIL() << text;
    } catch (const InvalidInput& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  };
  expect_error("cycle_seconds 1\n0 1\n50 2\n40 3\n", "x.signal:4");
  expect_error("cycle_seconds 1\n0 1\n50 abc\n", "x.signal:3");
  expect_error("0 1\n50 2\n70 0\n", "no cycle_seconds");
  expect_error("cycle_seconds 1\n0 1\n50 1\n70 1\n", "constant");
  expect_error("cycle_seconds 1\n0 1\n120 2\n", "x.signal:3");
  auto s = spec("cpg.signal", "MATSUOKA", "signal: \"signals/none.signal\"");
  EXPECT_THROW(builtin_problems().make(s), InvalidInput);
}

}  // namespace
}  // namespace evo::sim
