// vrm_bench: the cost of the LGP virtual register machine (Papers II and III), measured in
// one run.
//
// Random Paper III programs (67 registers: 26 io, 26 calculation, constants 0.001, 0.01,
// 0.1, 12 sensors; ops 1..7; initial length Gaussian mean 128 in [32, 512]) are decoded
// once; each is run many times from the same loaded register state (a control step loads
// the joint angles and sensors before every run, as Paper III does), first in full, then
// with introns removed for the outputs of Paper III (the 26 calculation registers) and for
// a single output (to show how the intron share grows with fewer outputs). Prints a table of
// programs run/s and interpreted instructions/s (nominal: program length per run; a false
// branch skips some) and the speed-up of intron removal as a ratio of the two timings of
// this run. Ratios only, no assertions; exit 0.
//
//   vrm_bench [--quick]   (--quick: fewer runs, < 1 s)

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "algorithms/lgp/operators.hpp"
#include "algorithms/lgp/paper_defaults.hpp"
#include "algorithms/lgp/vrm.hpp"
#include "algorithms/rng.hpp"

namespace {

using evo::algorithms::Rng;
namespace lgp = evo::algorithms::lgp;

struct Timing {
  double seconds{0.0};
  double instructions{0.0};  // nominal instructions interpreted
  double runs{0.0};
  double checksum{0.0};  // keeps the work observable
};

Timing time_runs(const std::vector<lgp::Program>& programs,
                 const std::vector<std::vector<double>>& inputs, int repeats) {
  Timing timing;
  std::vector<double> registers(inputs.front().size());
  const auto start = std::chrono::steady_clock::now();
  for (std::size_t p = 0; p < programs.size(); ++p) {
    const std::vector<double>& input = inputs[p];
    for (int k = 0; k < repeats; ++k) {
      std::memcpy(registers.data(), input.data(), input.size() * sizeof(double));
      lgp::run(programs[p], registers.data());
      timing.checksum += registers[26 + static_cast<std::size_t>(k) % 26];
    }
    timing.instructions += static_cast<double>(programs[p].size()) * repeats;
    timing.runs += repeats;
  }
  timing.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return timing;
}

void print_row(const char* label, double mean_length, const Timing& timing) {
  std::printf("| %-38s | %11.1f | %12.3g | %14.3g | %9.1f |\n", label, mean_length,
              timing.runs / timing.seconds, timing.instructions / timing.seconds,
              1e9 * timing.seconds / timing.runs);
}

double mean_length(const std::vector<lgp::Program>& programs) {
  double total = 0.0;
  for (const auto& program : programs) total += static_cast<double>(program.size());
  return total / static_cast<double>(programs.size());
}

}  // namespace

int main(int argc, char** argv) {
  const bool quick = argc > 1 && std::string(argv[1]) == "--quick";
  constexpr int kPrograms = 200;
  const int repeats = quick ? 200 : 20000;
  constexpr std::uint64_t kSeed = 1;

  const evo::proto::LgpSchema schema = lgp::paper3_schema();
  const lgp::Vrm vrm = lgp::Vrm::from_schema(schema);
  const lgp::InitialLength length = lgp::InitialLength::from_schema(schema, vrm.max_length());
  const lgp::RegisterFile& file = vrm.registers();
  const std::vector<std::uint32_t> outputs = file.calculation_registers();
  const std::vector<std::uint32_t> single = {file.calculation_begin()};

  Rng rng(kSeed);
  std::vector<lgp::Program> full;
  std::vector<lgp::Program> effective;
  std::vector<lgp::Program> effective_single;
  std::vector<std::vector<double>> inputs;
  for (int p = 0; p < kPrograms; ++p) {
    full.push_back(vrm.decode(lgp::random_program(vrm, length, rng), "program"));
    effective.push_back(lgp::remove_introns(full.back(), outputs));
    effective_single.push_back(lgp::remove_introns(full.back(), single));
    // Joint angles in radians and sensor readings of a plausible scale.
    std::vector<double> input = file.make_registers();
    for (std::uint32_t r = 0; r < file.size(); ++r) {
      if (!file.is_constant(r)) input[r] = rng.uniform(-1.5, 1.5);
    }
    inputs.push_back(std::move(input));
  }

  // Warm-up (caches, branch predictors), then the measured passes.
  time_runs(full, inputs, repeats / 10 + 1);
  const Timing t_full = time_runs(full, inputs, repeats);
  const Timing t_effective = time_runs(effective, inputs, repeats);
  const Timing t_single = time_runs(effective_single, inputs, repeats);

  std::printf(
      "vrm_bench: %d random Paper III programs (67 registers, ops 1..7, initial length "
      "Gaussian mean %.0f sd %.0f in [%u, %u]), %d runs each, seed %llu\n\n",
      kPrograms, length.mean, length.sd, length.min, length.max, repeats,
      static_cast<unsigned long long>(kSeed));
  std::printf("| %-38s | %11s | %12s | %14s | %9s |\n", "program", "mean length", "runs/s",
              "instructions/s", "ns/run");
  std::printf("|%s|%s|%s|%s|%s|\n", std::string(40, '-').c_str(), std::string(13, '-').c_str(),
              std::string(14, '-').c_str(), std::string(16, '-').c_str(),
              std::string(11, '-').c_str());
  print_row("full", mean_length(full), t_full);
  print_row("effective, outputs r26-r51 (Paper III)", mean_length(effective), t_effective);
  print_row("effective, output r26 only", mean_length(effective_single), t_single);
  std::printf("\nintron share: %.1f%% (26 outputs), %.1f%% (1 output)\n",
              100.0 * (1.0 - mean_length(effective) / mean_length(full)),
              100.0 * (1.0 - mean_length(effective_single) / mean_length(full)));
  std::printf(
      "speed-up from intron removal (full time / effective time, same runs): %.2fx "
      "(26 outputs), %.2fx (1 output)\n",
      t_full.seconds / t_effective.seconds, t_full.seconds / t_single.seconds);
  // Referenced so the interpreter's work cannot be optimised away.
  if (t_full.checksum == 0.123456789 && t_effective.checksum == t_single.checksum) {
    std::printf("(checksum coincidence)\n");
  }
  return 0;
}
