// evo_swarm: many light workers in one process, joining and leaving at random, for load tests.
//
// Each worker is a full evo worker (worker::Worker: its own DDS participant, readers, writers,
// heartbeats, credits) on its own thread; Cyclone lets the participants of one process share
// one network stack, so a few swarm processes stand for hundreds of worker hosts. Problems
// that use ODE must not be evaluated on several threads of one process (TOOLCHAIN.md): use
// bench.cost or bench.sinc.
//
//   evo_swarm --job J --workers N [--prefix P] [--churn R] [--seed S] [--window W]
//             [--heartbeat SECONDS]
//     N workers serve job J (exit when it is done). With --churn R, on average R times a
//     second one worker (chosen at random) leaves (SIGTERM-style: hands its tasks back) and a
//     fresh one with a new name joins. Prints one JSON line at the end:
//     {"started":..,"left":..,"tasks_done":..,"first_task_ms":[sorted latencies]}.
#include <spdlog/spdlog.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <memory>
#include <mutex>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "sim/problems/builtin.hpp"
#include "worker/worker.hpp"

namespace {

struct Options {
  std::string job;
  std::string prefix = "swarm";
  int workers = 50;
  double churn = 0.0;
  unsigned seed = 1;
  std::uint32_t window = 2;
  double heartbeat = 0.5;
};

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    const std::string value = argv[i + 1];
    if (flag == "--job") o.job = value;
    else if (flag == "--prefix") o.prefix = value;
    else if (flag == "--workers") o.workers = std::stoi(value);
    else if (flag == "--churn") o.churn = std::stod(value);
    else if (flag == "--seed") o.seed = static_cast<unsigned>(std::stoul(value));
    else if (flag == "--heartbeat") o.heartbeat = std::stod(value);
    else if (flag == "--window") o.window = static_cast<std::uint32_t>(std::stoul(value));
    else throw std::invalid_argument("unknown option " + flag);
  }
  if (o.job.empty() || o.workers < 1) throw std::invalid_argument("--job and --workers >= 1 are required");
  return o;
}

// One running worker and what it reported.
struct Slot {
  std::unique_ptr<evo::worker::Worker> worker;
  std::thread thread;
  evo::worker::WorkerReport report;
  std::atomic<bool> finished{false};
};

}  // namespace

int main(int argc, char** argv) {
  spdlog::set_level(spdlog::level::warn);
  Options options;
  try {
    options = parse(argc, argv);
  } catch (const std::exception& error) {
    spdlog::error("evo_swarm: {}", error.what());
    return 2;
  }
  std::mt19937 rng(options.seed);
  std::uint64_t serial = 0;
  std::vector<std::unique_ptr<Slot>> slots;
  std::vector<std::unique_ptr<Slot>> retired;
  auto start = [&]() {
    auto slot = std::make_unique<Slot>();
    evo::worker::WorkerOptions wo;
    wo.name = options.prefix + "-" + std::to_string(serial++);
    wo.jobs = {options.job};
    wo.window = options.window;
    wo.heartbeat_seconds = options.heartbeat;
    wo.exit_when_done = true;
    wo.registry = &evo::sim::builtin_problems();
    slot->worker = std::make_unique<evo::worker::Worker>(std::move(wo));
    Slot* raw = slot.get();
    slot->thread = std::thread([raw] {
      raw->report = raw->worker->run();
      raw->finished.store(true);
    });
    return slot;
  };
  for (int i = 0; i < options.workers; ++i) slots.push_back(start());

  std::uint64_t left = 0;
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double tick = 0.05;
  bool job_over = false;
  while (!job_over) {
    std::this_thread::sleep_for(std::chrono::duration<double>(tick));
    // The job is over for this swarm once a worker that served it has finished by itself.
    for (const auto& slot : slots) {
      if (slot->finished.load() && slot->report.jobs_served > 0) job_over = true;
    }
    if (job_over || options.churn <= 0 || unit(rng) >= options.churn * tick) continue;
    const std::size_t victim = std::uniform_int_distribution<std::size_t>(0, slots.size() - 1)(rng);
    slots[victim]->worker->stop();
    slots[victim]->thread.join();
    ++left;
    retired.push_back(std::move(slots[victim]));
    slots[victim] = start();
  }
  // Workers that joined too late to see the job never end by themselves; give the others a
  // moment to leave on their own first.
  const auto grace = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  for (auto& slot : slots) {
    while (!slot->finished.load() && std::chrono::steady_clock::now() < grace) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    if (!slot->finished.load()) slot->worker->stop();
    slot->thread.join();
    retired.push_back(std::move(slot));
  }
  std::uint64_t tasks = 0;
  std::vector<double> first_task_ms;
  for (const auto& slot : retired) {
    tasks += slot->report.tasks_done;
    if (slot->report.first_task_seconds >= 0) first_task_ms.push_back(1000.0 * slot->report.first_task_seconds);
  }
  std::sort(first_task_ms.begin(), first_task_ms.end());
  std::string line = "{\"started\":" + std::to_string(serial) + ",\"left\":" + std::to_string(left) +
                     ",\"tasks_done\":" + std::to_string(tasks) + ",\"first_task_ms\":[";
  for (std::size_t i = 0; i < first_task_ms.size(); ++i) {
    line += (i ? "," : "") + std::to_string(static_cast<long>(first_task_ms[i]));
  }
  line += "]}";
  std::puts(line.c_str());
  return 0;
}
