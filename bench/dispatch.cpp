// bench/dispatch: what the DDS path costs. Runs bench.sinc (a trivial fitness) through the
// full path (a Coordinator in this process, `evo worker` child processes on loopback DDS)
// with 1 and 4 workers and a few windows, and the same engine calling the problem
// in-process; then bench.cost (5 ms of CPU per evaluation) with 1 and 2 workers; then a
// generational job of 40-200 ms evaluations on 2 workers with and without the holding cap;
// then uf.apartment (Paper V's robot) through one worker against the direct call; then the
// dispatcher's memory per in-flight task. Prints one table of measured values, ratios taken
// in this run and the targets, and exits 0 whatever the numbers are.
//
//   dispatch_bench [--quick] [--only N:W]
//     --quick     small budgets, < 10 s in all (default: ~90 s)
//     --only N:W  just the bench.sinc DDS run with N workers and window W (for a profiler)
//
// Environment: EVO_BIN (the evo binary; default: the one built with this benchmark),
// EVO_SOURCE_DIR (for deploy/cyclonedds-loopback.xml), EVO_DDS_DOMAIN (default: a private
// even id above the ones the tests use).
//
// Rates: "whole" divides the budget by Coordinator::run()'s duration (worker discovery and
// the final 200 ms linger included); "steady" takes the coordinator's progress.jsonl ticks
// between 10% and 90% of the budget. CPU: this process's user+system time (getrusage),
// DDS receive and timer threads included, sampled every 10 ms and read at the same ticks.

#include <fcntl.h>
#include <malloc.h>
#include <signal.h>
#include <spawn.h>
#include <spdlog/spdlog.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "bench/support/bench_process.hpp"
#include "algorithms/island_model.hpp"
#include "coordinator/coordinator.hpp"
#include "coordinator/dispatcher.hpp"
#include "coordinator/job_file.hpp"
#include "sim/problems/builtin.hpp"

extern char** environ;

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using evo::bench::env_or;
using evo::bench::json_number;
using evo::bench::reap;
using evo::bench::spawn;

// ---- helpers -------------------------------------------------------------------------------

double seconds_between(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

// user + system CPU seconds of this process (all threads) or of its reaped children
double cpu_seconds(int who) {
  rusage usage{};
  getrusage(who, &usage);
  const auto tv = [](const timeval& t) {
    return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec);
  };
  return tv(usage.ru_utime) + tv(usage.ru_stime);
}

double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// busy CPU seconds of the whole machine, all processes (from /proc/stat)
double machine_busy_seconds() {
  std::ifstream stat("/proc/stat");
  std::string cpu;
  double user = 0, nice = 0, system = 0, idle = 0, iowait = 0, irq = 0, softirq = 0, steal = 0;
  stat >> cpu >> user >> nice >> system >> idle >> iowait >> irq >> softirq >> steal;
  const double ticks = static_cast<double>(sysconf(_SC_CLK_TCK));
  return (user + nice + system + irq + softirq + steal) / ticks;
}

// ---- jobs ----------------------------------------------------------------------------------

/// The shape of one benchmark job.
struct JobShape {
  std::string name;
  std::string problem;            // problem block body
  std::uint32_t demes{8};
  std::uint32_t size{100};
  std::uint32_t in_flight{16};    // tournaments per deme; 2 tasks each
  std::uint64_t budget{200000};
  std::string variation{"vector { crossover: UNIFORM mutation: GAUSSIAN gaussian_sigma: 0.02 }"};
  std::string engine{};    // an engine block body; empty: steady state with `in_flight`
  std::string dispatch{};  // extra dispatch fields
};

std::string job_text(const JobShape& shape) {
  std::ostringstream out;
  out << "name: \"" << shape.name << "\"\n"
      << "problem { " << shape.problem << " }\n"
      << "demes {\n  count: " << shape.demes << "\n  size: " << shape.size << "\n"
      << "  engine { ";
  if (shape.engine.empty()) {
    out << "steady_state { variant: FOUR_TOURNAMENT in_flight: " << shape.in_flight
        << " crossover_probability: 0.9 mutation_probability: 1.0 }";
  } else {
    out << shape.engine;
  }
  out << " }\n"
      << "  variation { " << shape.variation << " }\n"
      << "}\n"
      << (shape.demes > 1 ? "migration { topology: RING interval: 1000 count: 5 selection: "
                            "SELECT_BEST replacement: REPLACE_WORST }\n"
                          : "migration { topology: NO_TOPOLOGY }\n")
      << "budget { evaluations: " << shape.budget << " }\n"
      << "seed: 11\n"
      << "dispatch { lease_seconds: 30 " << shape.dispatch << " }\n";
  return out.str();
}

const char* const kSinc = "name: \"bench.sinc\" bench_sinc { half_width: 20 }";
const char* const kApartment =
    "name: \"uf.apartment\" uf_apartment { arena: \"uf/arenas/apartment.arena\" }";
const char* const kCost =
    "name: \"bench.cost\" bench_cost { millis: 5 dimension: 4 }";
// 40 to 200 ms per evaluation, the same for the same genome: walks that fall early or last.
const char* const kSpreadCost =
    "name: \"bench.cost\" bench_cost { millis: 40 millis_spread: 4 dimension: 4 }";

// ---- in-process baseline -------------------------------------------------------------------

/// What the in-process loop measured.
struct InProcess {
  double seconds{0.0};
  std::uint64_t evaluations{0};
  double cpu_seconds{0.0};   // this thread
  double rate() const { return static_cast<double>(evaluations) / seconds; }
};

// The coordinator's order without DDS: hand out every task the model gives, then apply the
// oldest result and ask again (one tell, one refill).
InProcess run_in_process(const JobShape& shape) {
  const auto& registry = evo::sim::builtin_problems();
  const auto job = evo::coordinator::load_job_from_text(job_text(shape), "<bench>", registry);
  const auto problem = registry.make(job.spec.problem());
  evo::algorithms::IslandModel model(job.spec, job.schema);
  std::deque<evo::algorithms::Task> pending;
  InProcess out;
  const double cpu0 = thread_cpu_seconds();
  const auto t0 = Clock::now();
  while (!model.finished()) {
    while (auto task = model.ask_one()) pending.push_back(std::move(*task));
    if (pending.empty()) break;
    const evo::algorithms::Task task = std::move(pending.front());
    pending.pop_front();
    const auto evaluation = problem->evaluate(task.genome, task.id * 0x9E3779B97F4A7C15ull);
    model.tell(task.id, evaluation.fitness);
    (void)model.take_migrations();
  }
  out.seconds = seconds_between(t0, Clock::now());
  out.cpu_seconds = thread_cpu_seconds() - cpu0;
  out.evaluations = model.evaluations();
  return out;
}

// ---- full DDS path -------------------------------------------------------------------------

/// What one DDS run measured.
struct DdsRun {
  bool ok{false};
  std::string error;
  std::uint64_t evaluations{0};
  double whole_seconds{0.0};
  double whole_cpu{0.0};        // this process during run()
  double steady_rate{0.0};      // 0: too few ticks
  double steady_cpu_per_eval{0.0};
  double workers_cpu{0.0};      // all worker processes, whole life
  double other_cores{0.0};      // CPU used by processes not of this benchmark, in cores
  double whole_rate() const {
    return whole_seconds > 0 ? static_cast<double>(evaluations) / whole_seconds : 0.0;
  }
};

// (seconds since run() was called, process CPU seconds), every 10 ms
class CpuSampler {
 public:
  explicit CpuSampler(Clock::time_point t0) : t0_(t0), thread_([this] { loop(); }) {}
  ~CpuSampler() { stop(); }
  CpuSampler(const CpuSampler&) = delete;
  CpuSampler& operator=(const CpuSampler&) = delete;
  void stop() {
    done_.store(true);
    if (thread_.joinable()) thread_.join();
  }
  /// Process CPU at `t` seconds after t0, interpolated between samples.
  double at(double t) const {
    if (samples_.empty()) return 0.0;
    if (t <= samples_.front().first) return samples_.front().second;
    for (std::size_t i = 1; i < samples_.size(); ++i) {
      const auto& [t1, c1] = samples_[i];
      if (t1 >= t) {
        const auto& [t_prev, c_prev] = samples_[i - 1];
        const double f = t1 > t_prev ? (t - t_prev) / (t1 - t_prev) : 1.0;
        return c_prev + f * (c1 - c_prev);
      }
    }
    return samples_.back().second;
  }

 private:
  void loop() {
    while (!done_.load()) {
      samples_.emplace_back(seconds_between(t0_, Clock::now()), cpu_seconds(RUSAGE_SELF));
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  Clock::time_point t0_;
  std::vector<std::pair<double, double>> samples_;
  std::atomic<bool> done_{false};
  std::thread thread_;
};

DdsRun run_dds(const JobShape& shape, int workers, std::uint32_t window, double stats_period) {
  DdsRun out;
  const auto& registry = evo::sim::builtin_problems();
  std::string pattern = (fs::temp_directory_path() / "evo-bench-dispatch-XXXXXX").string();
  if (::mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
  const fs::path dir = pattern;
  std::vector<pid_t> children;
  double busy0 = 0.0;
  double busy1 = 0.0;
  try {
    const auto job = evo::coordinator::load_job_from_text(job_text(shape), "<bench>", registry);
    evo::coordinator::CoordinatorOptions options;
    options.spec = job.spec;
    options.run_dir = dir / "run";
    options.registry = &registry;
    options.progress_log = false;
    options.stats_period_seconds = stats_period;
    evo::coordinator::Coordinator coordinator(std::move(options));

    const std::string binary = env_or("EVO_BIN", EVO_BIN_DEFAULT);
    for (int i = 0; i < workers; ++i) {
      const std::string name = shape.name + "-w" + std::to_string(i) + "-" +
                               std::to_string(::getpid());
      children.push_back(spawn({binary, "worker", "--jobs", shape.name, "--name", name,
                                "--window", std::to_string(window), "--exit-when-done",
                                "--idle-exit", "60"},
                               dir / (name + ".log")));
    }
    // Let the worker processes start and their participants be discovered, so that run()
    // measures the job, not process start-up.
    std::this_thread::sleep_for(std::chrono::milliseconds(400));

    const auto t0 = Clock::now();
    const double cpu0 = cpu_seconds(RUSAGE_SELF);
    busy0 = machine_busy_seconds();
    CpuSampler sampler(t0);
    const evo::proto::JobStatus status = coordinator.run();
    out.whole_seconds = seconds_between(t0, Clock::now());
    out.whole_cpu = cpu_seconds(RUSAGE_SELF) - cpu0;
    busy1 = machine_busy_seconds();
    sampler.stop();
    out.evaluations = status.evaluations();
    out.ok = status.state() == evo::proto::JobStatus::DONE;
    if (!out.ok) out.error = "state " + evo::proto::JobStatus::State_Name(status.state());

    // Steady state: the progress ticks between 10% and 90% of the budget.
    std::ifstream progress(dir / "run" / "progress.jsonl");
    std::vector<std::pair<double, double>> ticks;  // (wall seconds, evaluations)
    for (std::string line; std::getline(progress, line);) {
      if (line.find("\"checkpoint\"") != std::string::npos) continue;
      const auto wall = json_number(line, "wall_seconds");
      const auto evaluations = json_number(line, "evaluations");
      if (wall && evaluations) ticks.emplace_back(*wall, *evaluations);
    }
    const double lo = 0.1 * static_cast<double>(shape.budget);
    const double hi = 0.9 * static_cast<double>(shape.budget);
    std::optional<std::pair<double, double>> first;
    std::optional<std::pair<double, double>> last;
    for (const auto& tick : ticks) {
      if (tick.second >= lo && !first) first = tick;
      if (tick.second <= hi) last = tick;
    }
    if (first && last && last->first > first->first && last->second > first->second) {
      const double evaluations = last->second - first->second;
      out.steady_rate = evaluations / (last->first - first->first);
      out.steady_cpu_per_eval = (sampler.at(last->first) - sampler.at(first->first)) / evaluations;
    }
  } catch (const std::exception& error) {
    out.ok = false;
    out.error = error.what();
    for (pid_t pid : children) ::kill(pid, SIGTERM);
  }
  const double children_cpu0 = cpu_seconds(RUSAGE_CHILDREN);
  reap(children, std::chrono::milliseconds(10000));
  out.workers_cpu = cpu_seconds(RUSAGE_CHILDREN) - children_cpu0;
  if (out.whole_seconds > 0) {
    // the workers' CPU is counted over their whole life: a slight overestimate of ours
    out.other_cores =
        std::max(0.0, (busy1 - busy0 - out.whole_cpu - out.workers_cpu) / out.whole_seconds);
  }
  if (std::getenv("EVO_KEEP_BENCH_DIRS") == nullptr) {
    std::error_code ec;
    fs::remove_all(dir, ec);
  } else {
    std::fprintf(stderr, "kept %s\n", dir.c_str());
  }
  return out;
}

// ---- memory per in-flight task -------------------------------------------------------------

/// Heap bytes the dispatcher holds per leased task, the genome's own bytes excluded.
struct Memory {
  std::size_t tasks{0};
  double bytes_per_task{0.0};
  double genome_bytes{0.0};   // SpaceUsedLong of one genome
};

Memory measure_dispatcher(std::size_t count) {
  Memory out;
  out.tasks = count;
  const std::string worker = "bench-dispatch-w0-" + std::to_string(::getpid());
  std::size_t genome_bytes = 0;
  const std::size_t before = mallinfo2().uordblks;
  {
    evo::coordinator::Dispatcher dispatcher(60.0, 5);
    dispatcher.on_request(worker, 1, 4096, 0.0);
    for (std::size_t i = 0; i < count; ++i) {
      evo::algorithms::Task task;
      task.id = i + 1;
      task.deme = static_cast<std::uint32_t>(i % 8);
      auto* values = task.genome.mutable_real();
      values->add_values(0.25 * static_cast<double>(i));
      values->add_values(-1.5);
      genome_bytes += task.genome.SpaceUsedLong();
      dispatcher.add(std::move(task));
      dispatcher.lease(i + 1, worker, 1.0);
    }
    const std::size_t after = mallinfo2().uordblks;
    out.genome_bytes = static_cast<double>(genome_bytes) / static_cast<double>(count);
    out.bytes_per_task = (static_cast<double>(after) - static_cast<double>(before) -
                          static_cast<double>(genome_bytes)) /
                         static_cast<double>(count);
  }
  return out;
}

// ---- the table -----------------------------------------------------------------------------

class Table {
 public:
  void row(const std::string& what, const std::string& value, const std::string& target = "",
           std::optional<bool> met = std::nullopt) {
    rows_.push_back({what, value, target, met ? (*met ? "target met" : "target missed") : ""});
  }
  void print() const {
    std::size_t w0 = 0;
    std::size_t w1 = 0;
    std::size_t w2 = 0;
    for (const auto& r : rows_) {
      w0 = std::max(w0, r[0].size());
      w1 = std::max(w1, r[1].size());
      w2 = std::max(w2, r[2].size());
    }
    for (const auto& r : rows_) {
      std::printf("%-*s  %*s  %-*s  %s\n", static_cast<int>(w0), r[0].c_str(),
                  static_cast<int>(w1), r[1].c_str(), static_cast<int>(w2), r[2].c_str(),
                  r[3].c_str());
    }
  }

 private:
  std::vector<std::array<std::string, 4>> rows_;
};

std::string fixed(double value, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, value);
  return buf;
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = false;
  std::optional<std::pair<int, std::uint32_t>> only;
  for (int i = 1; i < argc; ++i) {
    int n = 0;
    unsigned w = 0;
    if (std::strcmp(argv[i], "--quick") == 0) {
      quick = true;
    } else if (std::strcmp(argv[i], "--only") == 0 && i + 1 < argc &&
               std::sscanf(argv[i + 1], "%d:%u", &n, &w) == 2 && n > 0 && w > 0) {
      only.emplace(n, w);
      ++i;
    } else {
      std::fprintf(stderr, "usage: dispatch_bench [--quick] [--only WORKERS:WINDOW]\n");
      return 2;
    }
  }
  spdlog::set_level(spdlog::level::warn);
  const fs::path config =
      fs::path(env_or("EVO_SOURCE_DIR", EVO_SOURCE_DIR_DEFAULT)) / "deploy" / "cyclonedds-loopback.xml";
  if (std::getenv("CYCLONEDDS_URI") == nullptr) {
    ::setenv("CYCLONEDDS_URI", ("file://" + fs::absolute(config).string()).c_str(), 1);
  }
  if (std::getenv("EVO_DDS_DOMAIN") == nullptr) {
    // Even ids above the tests' range (2..200): a domain's ports overrun into the next id.
    ::setenv("EVO_DDS_DOMAIN", std::to_string(204 + 2 * (::getpid() % 12)).c_str(), 1);
  }

  const std::uint64_t sinc_budget = quick ? 20000 : 200000;
  const std::uint64_t cost_budget = quick ? 200 : 600;
  const std::vector<std::uint32_t> windows = quick ? std::vector<std::uint32_t>{64}
                                                   : std::vector<std::uint32_t>{8, 64};
  // 8 demes x 16 tournaments x 2 children = 256 tasks in flight: 4 workers x window 64.
  JobShape sinc{"bench-sinc", kSinc, 8, 100, 16, sinc_budget};
  std::printf("dispatch benchmark%s: bench.sinc, %u demes x %u, steady state in_flight %u "
              "(up to %u tasks out), budget %llu; DDS domain %s; %u cores\n",
              quick ? " (--quick)" : "", sinc.demes, sinc.size, sinc.in_flight,
              2 * sinc.in_flight * sinc.demes, static_cast<unsigned long long>(sinc.budget),
              std::getenv("EVO_DDS_DOMAIN"), std::thread::hardware_concurrency());
  std::fflush(stdout);

  Table table;
  const InProcess local = run_in_process(sinc);
  table.row("in-process ask/evaluate/tell", fixed(local.rate(), 0) + " ev/s");
  table.row("  in-process CPU per evaluation",
            fixed(1e6 * local.cpu_seconds / static_cast<double>(local.evaluations), 2) + " us");

  std::vector<std::pair<int, std::uint32_t>> configs;
  if (only) {
    configs.push_back(*only);
  } else {
    for (const int workers : {1, 4}) {
      for (const std::uint32_t window : windows) configs.emplace_back(workers, window);
    }
  }
  for (const auto& [workers, window] : configs) {
    {
      JobShape shape = sinc;
      shape.name = "bench-sinc-n" + std::to_string(workers) + "-w" + std::to_string(window);
      const DdsRun run = run_dds(shape, workers, window, 0.25);
      const std::string label =
          "DDS " + std::to_string(workers) + " worker" + (workers > 1 ? "s" : "") + ", window " +
          std::to_string(window);
      if (!run.ok) {
        table.row(label, "failed: " + run.error);
        continue;
      }
      const double rate = run.steady_rate > 0 ? run.steady_rate : run.whole_rate();
      const double cpu_us = 1e6 * (run.steady_rate > 0 ? run.steady_cpu_per_eval
                                                        : run.whole_cpu /
                                                              static_cast<double>(run.evaluations));
      table.row(label + ": steady", fixed(rate, 0) + " ev/s", ">= 20000 ev/s", rate >= 20000);
      table.row("  whole run (incl. discovery)", fixed(run.whole_rate(), 0) + " ev/s");
      table.row("  ratio DDS / in-process", fixed(rate / local.rate(), 3));
      table.row("  coordinator process CPU per evaluation", fixed(cpu_us, 2) + " us",
                "<= 30 us", cpu_us <= 30.0);
      table.row("  whole run: coordinator CPU per evaluation",
                fixed(1e6 * run.whole_cpu / static_cast<double>(run.evaluations), 2) + " us");
      table.row("  workers' CPU per evaluation (all workers)",
                fixed(1e6 * run.workers_cpu / static_cast<double>(run.evaluations), 2) + " us");
      table.row("  other processes' CPU during the run", fixed(run.other_cores, 2) + " cores");
      std::fflush(stdout);
    }
  }

  if (only) {
    std::printf("\n");
    table.print();
    return 0;
  }

  // bench.cost: 5 ms of CPU per evaluation; 2 workers against 1.
  JobShape cost{"bench-cost", kCost, 4, 40, 8, cost_budget};
  double rates[3] = {0.0, 0.0, 0.0};
  for (const int workers : {1, 2}) {
    cost.name = "bench-cost-n" + std::to_string(workers);
    const DdsRun run = run_dds(cost, workers, 8, 0.05);
    const std::string label = "bench.cost 5 ms, " + std::to_string(workers) + " worker" +
                              (workers > 1 ? "s" : "") + " (budget " +
                              std::to_string(cost.budget) + ")";
    if (!run.ok) {
      table.row(label, "failed: " + run.error);
      continue;
    }
    rates[workers] = run.steady_rate > 0 ? run.steady_rate : run.whole_rate();
    table.row(label, fixed(rates[workers], 1) + " ev/s");
    table.row("  whole run (incl. discovery)", fixed(run.whole_rate(), 1) + " ev/s");
    table.row("  other processes' CPU during the run", fixed(run.other_cores, 2) + " cores");
  }
  if (rates[1] > 0 && rates[2] > 0) {
    const double speedup = rates[2] / rates[1];
    table.row("  speed-up 2 workers / 1", fixed(speedup, 2) + "x", ">= 1.9x", speedup >= 1.9);
  }

  // The end of a generation: a generational deme of 30 (Paper VII's shape) whose evaluations
  // cost 40-200 ms, 2 workers of window 8. With the whole window (hold_seconds -1) a worker
  // can sit on queued tasks of the generation while the other has nothing left; the holding
  // cap (the default) leaves them in the coordinator's queue for whichever frees first.
  JobShape tail{"bench-tail", kSpreadCost, 1, 30, 0, quick ? 90u : 300u};
  tail.engine = "generational { tournament_size: 5 p_best: 0.7 crossover_probability: 0 "
                "mutation_probability: 1 elitism: 1 }";
  double tail_rates[2] = {0.0, 0.0};
  for (const bool held : {false, true}) {
    tail.name = held ? "bench-tail-held" : "bench-tail-window";
    tail.dispatch = held ? "" : "hold_seconds: -1";
    const DdsRun run = run_dds(tail, 2, 8, 0.05);
    const std::string label = std::string("generational 40-200 ms, 2 workers, ") +
                              (held ? "holding cap (default)" : "whole window 8") + " (budget " +
                              std::to_string(tail.budget) + ")";
    if (!run.ok) {
      table.row(label, "failed: " + run.error);
      continue;
    }
    tail_rates[held ? 1 : 0] = run.whole_rate();
    table.row(label, fixed(run.whole_rate(), 2) + " ev/s");
    table.row("  other processes' CPU during the run", fixed(run.other_cores, 2) + " cores");
  }
  if (tail_rates[0] > 0 && tail_rates[1] > 0) {
    table.row("  ratio holding cap / whole window", fixed(tail_rates[1] / tail_rates[0], 3));
  }

  // uf.apartment (Paper V): a real robot evaluation through a worker against calling the
  // problem in this process, one core each.
  JobShape apartment{"bench-apartment", kApartment, 2, 20, 2, quick ? 100u : 600u};
  apartment.variation = "utility { method: SUF }";
  const InProcess apartment_local = run_in_process(apartment);
  table.row("uf.apartment in-process (budget " + std::to_string(apartment.budget) + ")",
            fixed(apartment_local.rate(), 1) + " ev/s");
  const DdsRun apartment_run = run_dds(apartment, 1, 8, 0.05);
  if (apartment_run.ok) {
    const double rate = apartment_run.steady_rate > 0 ? apartment_run.steady_rate
                                                      : apartment_run.whole_rate();
    table.row("  DDS 1 worker, window 8", fixed(rate, 1) + " ev/s");
    table.row("  ratio worker / direct call", fixed(rate / apartment_local.rate(), 3),
              ">= 0.95", rate / apartment_local.rate() >= 0.95);
  } else {
    table.row("  DDS 1 worker, window 8", "failed: " + apartment_run.error);
  }

  const Memory memory = measure_dispatcher(quick ? 20000 : 100000);
  table.row("dispatcher heap per leased task (" + std::to_string(memory.tasks) + ")",
            fixed(memory.bytes_per_task, 0) + " B", "<= 2048 B", memory.bytes_per_task <= 2048);
  table.row("  genome's own bytes (excluded)", fixed(memory.genome_bytes, 0) + " B");

  std::printf("\n");
  table.print();
  return 0;
}
