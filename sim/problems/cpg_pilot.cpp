// The CPG pilot study of Paper VI (thesis §5.4; docs/papers/cpg.md) as two problems over the network
// genome of algorithms/cpg/network_genome.hpp (a REAL_VECTOR of max_units chromosomes):
//   cpg.oscillation: does a network oscillate? Fitness = the output's peak-to-peak amplitude
//     after a settling time; measure "oscillating" = amplitude > 0.1 (thesis §5.4.1). The
//     fraction over random genomes is bench/cpg/oscillation_fraction.
//   cpg.signal: evolve a network towards one cycle of a target signal (examples/cpg/signals/);
//     fitness = 1 / least-squares error (thesis §5.4.2).
// Parameters: CpgOscillationParams and CpgSignalParams (sim/problems/params/cpg.proto; the
// network's CPG model, units and RK4 step, the settling time, and the duration or the target
// signal and cycles compared). A network that diverges
// (NaN, inf or a state beyond 1e6) ends the evaluation with fitness 0 and measure diverged 1.

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "algorithms/contracts.hpp"
#include "algorithms/cpg/analysis.hpp"
#include "algorithms/cpg/network_genome.hpp"
#include "algorithms/problem.hpp"
#include "sim/problems/builtin.hpp"
#include "sim/problems/detail/real_genome.hpp"
#include "sim/problems/detail/replay_files.hpp"
#include "sim/problems/detail/target_signal.hpp"
#include "sim/problems/params/cpg.pb.h"
#include "sim/time_plot.hpp"

namespace evo::sim {
namespace {

namespace cpg = algorithms::cpg;

/// Thesis §5.4.1: "If the output signal amplitude ... exceeded a value of 0.1, defined as
/// peak-to-peak value, it was considered as oscillating."
constexpr double kThesisOscillationThreshold = 0.1;
// Ours (the thesis gives no integration details; the defaults are cpg.proto's): RK4 step
// 2 ms, stable for the fastest time constant the genome allows (Matsuoka τ_u / 4 = 6.25 ms);
// cpg.oscillation simulates 10 s and measures the amplitude over the last 5 s, after
// transients; cpg.signal compares 2 cycles after 3 s of settling, sampled every 10 ms, at the
// best cyclic phase shift of the target (the thesis does not say how phase was handled; a
// network's phase depends only on its initial state, which is not what the study measured).
constexpr double kSignalSampleEvery = 0.01;
// Guard: 1/error of an exact fit.
constexpr double kMinError = 1e-12;

struct PilotConfig {
  cpg::Model model{cpg::Model::kMatsuoka};
  int max_units{cpg::kPilotMaxUnits};
  double step{0.002};
  double settle{0.0};
};

PilotConfig read_config(const proto::CpgPilotNetwork& network, double settle) {
  PilotConfig c;
  switch (network.model()) {
    case proto::CpgPilotNetwork::EKEBERG: c.model = cpg::Model::kEkeberg; break;
    case proto::CpgPilotNetwork::CTRNN: c.model = cpg::Model::kCtrnn; break;
    case proto::CpgPilotNetwork::OSCILLATOR: c.model = cpg::Model::kOscillator; break;
    default: c.model = cpg::Model::kMatsuoka; break;
  }
  c.max_units = network.max_units();
  c.step = network.time_step();
  c.settle = settle;
  return c;
}

proto::GenomeSchema layout_schema(const cpg::NetworkLayout& layout) {
  proto::GenomeSchema schema;
  schema.set_kind(proto::GenomeSchema::REAL_VECTOR);
  for (const double v : layout.lower()) schema.add_lower(v);
  for (const double v : layout.upper()) schema.add_upper(v);
  return schema;
}

/// Checks a network genome from the network against the layout's bounds.
std::vector<double> checked_genes(const proto::Genome& genome, const cpg::NetworkLayout& layout,
                                  const std::string& problem) {
  const auto& values = detail::real_genes(genome, layout.size(), problem);
  const auto lo = layout.lower();
  const auto hi = layout.upper();
  std::vector<double> genes(values.begin(), values.end());
  for (std::size_t i = 0; i < genes.size(); ++i) {
    if (genes[i] < lo[i] || genes[i] > hi[i]) {
      throw InvalidInput("genome.real.values[" + std::to_string(i) + "]: " +
                         std::to_string(genes[i]) + " outside [" + std::to_string(lo[i]) + ", " +
                         std::to_string(hi[i]) + "] (problem " + problem + ")");
    }
  }
  return genes;
}

void add_structure_measures(const cpg::CpgNetwork& net, algorithms::Evaluation& e) {
  int outputs = 0;
  for (int i = 0; i < net.units(); ++i) outputs += net.unit(i).output ? 1 : 0;
  e.measures["units"] = net.units();
  e.measures["output_units"] = outputs;
  // Whether the network has an output at all (no active output unit: the output is 0).
  e.measures["has_output"] = outputs > 0 ? 1.0 : 0.0;
}

class CpgOscillation final : public algorithms::Problem {
 public:
  CpgOscillation(PilotConfig config, double duration)
      : config_(config), layout_(config.model, config.max_units), duration_(duration) {}

  std::string name() const override { return "cpg.oscillation"; }
  bool seed_independent() const override { return true; }
  proto::GenomeSchema schema() const override { return layout_schema(layout_); }

  algorithms::Evaluation evaluate(const proto::Genome& genome, std::uint64_t /*seed*/) const override {
    const cpg::CpgNetwork net = layout_.decode(checked_genes(genome, layout_, name()));
    algorithms::Evaluation e;
    add_structure_measures(net, e);
    const auto trace = cpg::simulate_output(net, config_.step, duration_, config_.step);
    e.measures["diverged"] = trace.diverged ? 1.0 : 0.0;
    if (trace.diverged) {
      e.measures["oscillating"] = 0.0;
      e.measures["amplitude"] = 0.0;
      return e;  // fitness 0
    }
    const auto first = static_cast<std::size_t>(std::lround(config_.settle / trace.sample_every));
    const double amplitude = cpg::peak_to_peak(trace.samples, first);
    e.fitness = amplitude;
    e.measures["amplitude"] = amplitude;
    e.measures["oscillating"] = amplitude > kThesisOscillationThreshold ? 1.0 : 0.0;
    e.measures["period"] = cpg::mean_period(trace.samples, trace.sample_every, first);
    return e;
  }

 private:
  PilotConfig config_;
  cpg::NetworkLayout layout_;
  double duration_;
};

class CpgSignal final : public algorithms::Problem {
 public:
  CpgSignal(PilotConfig config, detail::TargetSignal target, int cycles)
      : config_(config), layout_(config.model, config.max_units), target_(std::move(target)), cycles_(cycles) {}

  std::string name() const override { return "cpg.signal"; }
  bool seed_independent() const override { return true; }
  proto::GenomeSchema schema() const override { return layout_schema(layout_); }

  algorithms::Evaluation evaluate(const proto::Genome& genome, std::uint64_t /*seed*/) const override {
    return run(genome, nullptr);
  }

  bool write_replay(const proto::Genome& genome, std::uint64_t seed, const std::filesystem::path& out_dir,
                    const std::string& stem) const override {
    Fit fit;
    const algorithms::Evaluation e = run(genome, &fit);
    detail::write_replay_files(
        out_dir, stem, name(), seed, e,
        [&](std::ostream& csv) {
          write_csv({{"t", fit.time}, {"output", fit.output}, {"target", fit.target}}, csv, CsvNumbers::kExact);
        },
        [&](std::ostream& svg) { write_plot(svg, fit); });
    return true;
  }

 private:
  struct Fit {
    std::vector<double> time, output, target;
  };

  algorithms::Evaluation run(const proto::Genome& genome, Fit* fit) const {
    const cpg::CpgNetwork net = layout_.decode(checked_genes(genome, layout_, name()));
    algorithms::Evaluation e;
    add_structure_measures(net, e);
    const double cycle = target_.cycle_seconds();
    const auto trace = cpg::simulate_output(net, config_.step, config_.settle + cycles_ * cycle, kSignalSampleEvery);
    e.measures["diverged"] = trace.diverged ? 1.0 : 0.0;
    if (trace.diverged) {
      e.measures["error"] = std::numeric_limits<double>::infinity();
      return e;  // fitness 0
    }
    const double dt = trace.sample_every;
    const auto first = static_cast<std::size_t>(std::lround(config_.settle / dt));
    const std::size_t m = trace.samples.size() - std::min(first, trace.samples.size());
    const auto shifts = static_cast<std::size_t>(std::max(1L, std::lround(cycle / dt)));
    // target at the compared sample k with shift s: table[k + s].
    std::vector<double> table(m + shifts);
    for (std::size_t k = 0; k < table.size(); ++k) table[k] = target_.at(static_cast<double>(k) * dt);
    double best = std::numeric_limits<double>::infinity();
    std::size_t best_shift = 0;
    for (std::size_t s = 0; s < shifts; ++s) {
      double sum = 0.0;
      for (std::size_t k = 0; k < m; ++k) {
        const double d = trace.samples[first + k] - table[k + s];
        sum += d * d;
      }
      if (sum < best) {
        best = sum;
        best_shift = s;
      }
    }
    const double error = m > 0 ? best / static_cast<double>(m) : std::numeric_limits<double>::infinity();
    e.fitness = m > 0 ? 1.0 / std::max(error, kMinError) : 0.0;
    e.measures["error"] = error;  // mean squared error against the normalised target
    e.measures["rms_error"] = std::sqrt(error);
    e.measures["phase_shift"] = static_cast<double>(best_shift) * dt;
    e.measures["amplitude"] = cpg::peak_to_peak(trace.samples, first);
    if (fit != nullptr) {
      for (std::size_t k = 0; k < m; ++k) {
        fit->time.push_back(static_cast<double>(first + k + 1) * dt);
        fit->output.push_back(trace.samples[first + k]);
        fit->target.push_back(table[k + best_shift]);
      }
    }
    return e;
  }

  // The output and the target against time, both in [-1, 1] widened to the output's range.
  static void write_plot(std::ostream& svg, const Fit& fit) {
    ValueRange range{-1.0, 1.0};
    for (const double v : fit.output) {
      range.lo = std::min(range.lo, v);
      range.hi = std::max(range.hi, v);
    }
    TimeChart chart;
    chart.title = "cpg.signal: output and target, normalised to [-1, 1]";
    chart.time = fit.time;
    chart.series = {{"target", "black", fit.target, range}, {"output", "blue", fit.output, range}};
    chart.plot_width = 780;
    write_svg(chart, svg);
  }

  PilotConfig config_;
  cpg::NetworkLayout layout_;
  detail::TargetSignal target_;
  int cycles_;
};

}  // namespace

void register_cpg_pilot(algorithms::ProblemRegistry& registry) {
  registry.add<proto::CpgOscillationParams>(
      [](const proto::CpgOscillationParams& params,
         const proto::ProblemSpec&) -> std::unique_ptr<const algorithms::Problem> {
        if (params.settle_time() >= params.duration()) {
          throw InvalidInput("problem.cpg_oscillation.settle_time: must be below duration");
        }
        return std::make_unique<CpgOscillation>(read_config(params.network(), params.settle_time()),
                                                params.duration());
      });
  registry.add<proto::CpgSignalParams>(
      [](const proto::CpgSignalParams& params,
         const proto::ProblemSpec&) -> std::unique_ptr<const algorithms::Problem> {
        return std::make_unique<CpgSignal>(read_config(params.network(), params.settle_time()),
                                           detail::TargetSignal::load(params.signal()),
                                           params.cycles());
      });
}

}  // namespace evo::sim
