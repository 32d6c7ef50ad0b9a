// bench/sdk: what bringing your own problem costs. Measured in one run, as ratios:
//   1. the example plugin's problem (examples/plugins/rosenbrock) loaded with dlopen against
//      the same source compiled into this executable: evaluations/s through the Problem
//      interface, alternating rounds (target: the plugin at >= 0.98x);
//   2. the same function as an external evaluator in Python (the problem `external`, one
//      process, batches of max_in_flight) against the plugin: evaluations/s and the
//      per-evaluation overhead in microseconds;
//   3. a trivial Python evaluator through one worker over DDS (`evo run JOB --workers 1`, a
//      real coordinator and worker process): evaluations/s from summary.json (target:
//      >= 10 000/s), against the plugin's Rosenbrock through one worker in the same run.
// Prints a table and exits 0 whatever the numbers are.
//
//   sdk_bench [--quick]      --quick: fewer evaluations (a few seconds in all)
//
// Environment: EVO_BIN (default: the evo built with this benchmark), EVO_DDS_DOMAIN.

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "algorithms/problem.hpp"
#include "sim/plugins.hpp"
#include "sim/problems/builtin.hpp"
#include "sim/problems/detail/real_genome.hpp"

#include <google/protobuf/text_format.h>

extern char** environ;

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
constexpr int kDim = 10;

// The example plugin's problem (examples/plugins/rosenbrock/rosenbrock.cpp) compiled into this
// executable: the same evaluate(), without its parameter message (a process may hold one
// definition of example.RosenbrockParams, and the plugin brings it).
class CompiledInRosenbrock final : public evo::algorithms::Problem {
 public:
  explicit CompiledInRosenbrock(int dimension) : n_(dimension) {}
  std::string name() const override { return "compiled.rosenbrock"; }
  evo::proto::GenomeSchema schema() const override {
    return evo::sim::detail::real_schema(n_, -5.0, 10.0);
  }
  evo::algorithms::Evaluation evaluate(const evo::proto::Genome& genome,
                                       std::uint64_t /*seed*/) const override {
    const auto& x = evo::sim::detail::real_genes(genome, n_, name());
    double sum = 0.0;
    for (int i = 0; i + 1 < n_; ++i) {
      sum += 100.0 * (x[i + 1] - x[i] * x[i]) * (x[i + 1] - x[i] * x[i]) + (1 - x[i]) * (1 - x[i]);
    }
    return {.fitness = sum, .measures = {{"x0", x[0]}}};
  }

 private:
  int n_;  // a run-time value, as the plugin's: neither loop is unrolled for a known size
};

std::vector<evo::proto::Genome> random_genomes(std::size_t count) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> gene(-5.0, 10.0);
  std::vector<evo::proto::Genome> genomes(count);
  for (auto& g : genomes) {
    for (int i = 0; i < kDim; ++i) g.mutable_real()->add_values(gene(rng));
  }
  return genomes;
}

// Evaluations/s of `problem` over `genomes`, in batches of its preferred size.
double rate(const evo::algorithms::Problem& problem, const std::vector<evo::proto::Genome>& genomes,
            double* checksum) {
  const std::size_t batch = std::max<std::size_t>(1, problem.preferred_batch());
  std::vector<evo::algorithms::BatchItem> items;
  const auto start = Clock::now();
  double sum = 0.0;
  for (std::size_t i = 0; i < genomes.size(); i += batch) {
    items.clear();
    for (std::size_t j = i; j < std::min(genomes.size(), i + batch); ++j) {
      items.push_back({&genomes[j], j});
    }
    if (batch == 1) {
      sum += problem.evaluate(*items[0].genome, items[0].seed).fitness;
      continue;
    }
    for (const auto& outcome : problem.evaluate_batch(items)) {
      sum += outcome.evaluation ? outcome.evaluation->fitness : 0.0;
    }
  }
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  *checksum += sum;
  return static_cast<double>(genomes.size()) / seconds;
}

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  return values[values.size() / 2];
}

// The plugin's job spec: its parameter message comes from the plugin, so it is written as
// text and parsed once the plugin is loaded.
evo::proto::ProblemSpec rosenbrock_spec() {
  evo::proto::ProblemSpec spec;
  const bool parsed = google::protobuf::TextFormat::ParseFromString(
      "name: \"example.rosenbrock\" config { [type.googleapis.com/example.RosenbrockParams] "
      "{ dimension: " + std::to_string(kDim) + " } }", &spec);
  if (!parsed) std::abort();
  return spec;
}

std::string env_or(const char* name, const std::string& fallback) {
  const char* value = std::getenv(name);
  return value != nullptr && *value != '\0' ? value : fallback;
}

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
}

// Rosenbrock in Python through evo_evaluator: the same function as the plugin's.
const char* const kRosenbrockPy =
    "from evo_evaluator import serve\n"
    "def rosenbrock(x, seed):\n"
    "    return sum(100.0 * (x[i + 1] - x[i] * x[i]) ** 2 + (1 - x[i]) ** 2\n"
    "               for i in range(len(x) - 1))\n"
    "serve(rosenbrock)\n";
// The least a Python evaluator can do: answer every genome with its first gene.
const char* const kTrivialPy =
    "from evo_evaluator import serve\n"
    "serve(lambda genome, seed: genome[0])\n";

evo::proto::ProblemSpec external_spec(const fs::path& script) {
  evo::proto::ProblemSpec spec;
  spec.set_name("external");
  auto* external = spec.mutable_external();
  external->add_command("/usr/bin/python3");
  external->add_command(script.string());
  external->set_working_directory(script.parent_path().string());
  external->mutable_genome()->set_dimension(kDim);
  external->mutable_genome()->add_lower(-5.0);
  external->mutable_genome()->add_upper(10.0);
  external->set_seed_independent(true);
  return spec;
}

// A job of 4 demes of 50 (64 tasks in flight) of `problem_block`, `budget` evaluations.
std::string job_text(const std::string& name, const std::string& problem_block,
                     std::uint64_t budget) {
  std::ostringstream t;
  t << "name: \"" << name << "\"\n" << problem_block
    << "demes { count: 4 size: 50 engine { steady_state { variant: FOUR_TOURNAMENT in_flight: 8"
       " crossover_probability: 0.9 mutation_probability: 1.0 } }\n"
       "  variation { vector { crossover: UNIFORM mutation: GAUSSIAN gaussian_sigma: 0.05 } } }\n"
       "migration { topology: RING interval: 500 count: 5 }\n"
    << "budget { evaluations: " << budget << " }\nseed: 1\n";
  return t.str();
}

// Evaluations/s of `evo run JOB --workers 1 --window 64` (worker start-up and discovery left
// out when the run is long enough); -1 if the run failed.
double through_one_worker(const fs::path& dir, const std::string& label, const std::string& job,
                          const std::vector<std::string>& extra) {
  const fs::path job_file = dir / (label + ".textproto"), run_dir = dir / label;
  write_text(job_file, job);
  std::vector<std::string> args = {env_or("EVO_BIN", EVO_BIN_DEFAULT), "run", job_file.string(),
                                   "--workers", "1", "--window", "64", "--quiet",
                                   "--run-dir", run_dir.string()};
  args.insert(args.end(), extra.begin(), extra.end());
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 2, (dir / (label + ".log")).c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  int status = 0;
  if (rc != 0 || waitpid(pid, &status, 0) != pid || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    return -1.0;
  }
  // Steady: progress.jsonl's ticks (one a second) between 10 % and 90 % of the budget; a run
  // too short for three ticks falls back to the summary's evaluations over its wall time.
  std::ifstream progress(run_dir / "progress.jsonl");
  std::vector<std::pair<double, double>> ticks;  // wall seconds, evaluations
  for (std::string line; std::getline(progress, line);) {
    const auto wall = line.find("\"wall_seconds\":"), evals = line.find("\"evaluations\":");
    if (wall == std::string::npos || evals == std::string::npos) continue;
    if (line.find("\"checkpoint\"") != std::string::npos) continue;
    ticks.emplace_back(std::strtod(line.c_str() + wall + 15, nullptr),
                       std::strtod(line.c_str() + evals + 14, nullptr));
  }
  if (ticks.size() >= 3) {
    const double total = ticks.back().second;
    const auto first = std::find_if(ticks.begin(), ticks.end(),
                                    [&](const auto& t) { return t.second >= 0.1 * total; });
    const auto last = std::find_if(ticks.begin(), ticks.end(),
                                   [&](const auto& t) { return t.second >= 0.9 * total; });
    if (first != ticks.end() && last != ticks.end() && last->first > first->first) {
      return (last->second - first->second) / (last->first - first->first);
    }
  }
  std::ifstream in(run_dir / "summary.json");
  std::ostringstream text;
  text << in.rdbuf();
  const std::string summary = text.str();
  const auto evals = summary.find("\"evaluations\": "), wall = summary.find("\"wall_seconds\": ");
  if (evals == std::string::npos || wall == std::string::npos) return -1.0;
  return std::strtod(summary.c_str() + evals + 15, nullptr) /
         std::strtod(summary.c_str() + wall + 16, nullptr);
}

}  // namespace

int main(int argc, char** argv) {
  const bool quick = argc > 1 && std::strcmp(argv[1], "--quick") == 0;
  const auto genomes = random_genomes(quick ? 20000 : 200000);
  double checksum = 0.0;

  evo::algorithms::ProblemRegistry loaded;
  evo::sim::load_plugin(EVO_BENCH_ROSENBROCK, loaded);
  const auto plugin = loaded.make(rosenbrock_spec());
  const CompiledInRosenbrock compiled_in(plugin->schema().lower_size());
  const evo::algorithms::Problem* built_in = &compiled_in;
  std::vector<double> built_in_rates, plugin_rates;
  for (int round = 0; round < 7; ++round) {
    built_in_rates.push_back(rate(*built_in, genomes, &checksum));
    plugin_rates.push_back(rate(*plugin, genomes, &checksum));
  }
  const double built_in_rate = median(built_in_rates), plugin_rate = median(plugin_rates);
  // 2. The same function in Python, through the external problem's pipelined process.
  const fs::path dir = fs::temp_directory_path() / ("evo-sdk-bench-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  write_text(dir / "rosenbrock.py", kRosenbrockPy);
  write_text(dir / "trivial.py", kTrivialPy);
  const auto external = evo::sim::builtin_problems().make(external_spec(dir / "rosenbrock.py"));
  const std::vector<evo::proto::Genome> few(genomes.begin(),
                                            genomes.begin() + (quick ? 5000 : 50000));
  std::vector<double> external_rates;
  for (int round = 0; round < 3; ++round) external_rates.push_back(rate(*external, few, &checksum));
  const double external_rate = median(external_rates);

  // 3. Through one worker over DDS: a trivial Python evaluator, and the plugin's Rosenbrock.
  const std::uint64_t budget = quick ? 20000 : 200000;
  std::ostringstream trivial_block;
  trivial_block << "problem { name: \"external\" external { command: \"/usr/bin/python3\" "
                   "command: \"" << (dir / "trivial.py").string() << "\" genome { dimension: "
                << kDim << " lower: -5 upper: 10 } seed_independent: true } }\n";
  const double trivial_worker =
      through_one_worker(dir, "trivial", job_text("sdk-bench-trivial", trivial_block.str(), budget), {});
  const double plugin_worker = through_one_worker(
      dir, "plugin",
      job_text("sdk-bench-plugin",
               "problem { name: \"example.rosenbrock\" minimize: true config { "
               "[type.googleapis.com/example.RosenbrockParams] { dimension: 10 } } }\n", budget),
      {"--plugin", EVO_BENCH_ROSENBROCK});
  fs::remove_all(dir);

  std::printf("sdk_bench (Rosenbrock 10-D: %zu evaluations a round, 7 alternating rounds; "
              "external: %zu a round, 3 rounds; medians)\n", genomes.size(), few.size());
  std::printf("| case | evaluations/s | ratio | target |\n|---|---:|---:|---|\n");
  std::printf("| Rosenbrock compiled in | %.0f | 1 | |\n", built_in_rate);
  std::printf("| the same, as a plugin (dlopen) | %.0f | %.3f | >= 0.98 |\n", plugin_rate,
              plugin_rate / built_in_rate);
  std::printf("| the same in Python, external evaluator (pipelined, 64 in flight) | %.0f | %.4f "
              "| overhead %.2f us/evaluation |\n",
              external_rate, external_rate / plugin_rate, 1e6 / external_rate - 1e6 / plugin_rate);
  std::printf("| trivial Python evaluator through 1 DDS worker (window 64), %llu evaluations "
              "| %.0f | | >= 10 000 |\n", static_cast<unsigned long long>(budget), trivial_worker);
  std::printf("| the plugin's Rosenbrock through 1 DDS worker, same job shape | %.0f | %.3f "
              "(external / plugin) | |\n", plugin_worker,
              plugin_worker > 0 ? trivial_worker / plugin_worker : 0.0);
  std::printf("(checksum %.6g)\n", checksum);
  return 0;
}
