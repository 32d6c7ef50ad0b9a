// load_bench: the coordinator under hundreds of churning workers.
//
// Starts `evo coordinator` on a bench.cost job and P evo_swarm processes of N/P workers each
// (every worker a full DDS participant), with workers leaving and joining at random
// throughout; at 40% of the budget one whole swarm process is killed with SIGKILL (N/P
// workers vanish at once) and a fresh one starts. Samples the coordinator's CPU time and
// resident memory from /proc while it runs, then prints: workers started / left / killed,
// tasks/s, the coordinator's CPU per task and share of one core, its peak RSS, the
// discovery time (worker start -> first task: median, 90th percentile, max), re-issues.
// With --check it exits 1 unless the job finished DONE with exactly its budget and every
// result applied once (CTest runs `load_bench --quick --check`).
//
//   load_bench [--workers N] [--procs P] [--budget E] [--millis M] [--churn R] [--quick]
//              [--shards S] [--heartbeat SECONDS] [--check]
//   --shards S: the job split over S coordinator shards (sharding.shards), CPU per shard.
//   defaults: 200 workers in 4 processes, 40000 evaluations of 2 ms, churn 2/s per process;
//   --quick: 200 workers, 8000 evaluations of 1 ms.
//
// Environment: EVO_BIN, EVO_SWARM (the binaries; default: built with this benchmark),
// EVO_DDS_DOMAIN (default 222). Its Cyclone configurations are written into the run folder.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "bench/support/bench_process.hpp"

namespace fs = std::filesystem;

namespace {

using evo::bench::env_or;
using evo::bench::json_number;
using evo::bench::spawn;

std::string read_file(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// utime + stime of a live process in seconds, and its peak resident set in MiB.
struct ProcSample {
  double cpu_seconds{0};
  double peak_rss_mib{0};
};
std::optional<ProcSample> sample(pid_t pid) {
  const std::string stat = read_file("/proc/" + std::to_string(pid) + "/stat");
  if (stat.empty()) return std::nullopt;
  std::istringstream fields(stat.substr(stat.rfind(')') + 2));
  std::string f;
  std::vector<std::string> v;
  while (fields >> f) v.push_back(f);
  if (v.size() < 13) return std::nullopt;
  const double ticks = static_cast<double>(sysconf(_SC_CLK_TCK));
  ProcSample s;
  s.cpu_seconds = (std::stod(v[11]) + std::stod(v[12])) / ticks;  // fields 14, 15
  std::istringstream status(read_file("/proc/" + std::to_string(pid) + "/status"));
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmHWM:", 0) == 0) s.peak_rss_mib = std::stod(line.substr(6)) / 1024.0;
  }
  return s;
}

std::uint64_t progress(const fs::path& run_dir) {
  const std::string text = read_file(run_dir / "progress.jsonl");
  const auto last = text.rfind("\"evaluations\":");
  return last == std::string::npos ? 0 : std::stoull(text.substr(last + 14));
}

bool exited(pid_t pid, int* code) {
  int status = 0;
  if (waitpid(pid, &status, WNOHANG) != pid) return false;
  *code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return true;
}

double percentile(const std::vector<double>& sorted, double p) {
  if (sorted.empty()) return -1;
  return sorted[std::min(sorted.size() - 1, static_cast<std::size_t>(p * static_cast<double>(sorted.size())))];
}

}  // namespace

int main(int argc, char** argv) {
  int workers = 200, procs = 4;
  std::uint64_t budget = 40000;
  double millis = 2.0, churn = 2.0;
  bool check = false;
  int shards = 1;
  std::string heartbeat = "0.5";  // the workers' heartbeat period
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&] { return std::string(i + 1 < argc ? argv[++i] : "0"); };
    if (a == "--workers") workers = std::stoi(next());
    else if (a == "--procs") procs = std::stoi(next());
    else if (a == "--budget") budget = std::stoull(next());
    else if (a == "--millis") millis = std::stod(next());
    else if (a == "--churn") churn = std::stod(next());
    else if (a == "--quick") { budget = 8000; millis = 1.0; }
    else if (a == "--check") check = true;
    else if (a == "--heartbeat") heartbeat = next();
    else if (a == "--shards") shards = std::max(1, std::stoi(next()));
    else { std::cerr << "load_bench: unknown option " << a << "\n"; return 2; }
  }
  const std::string evo = env_or("EVO_BIN", EVO_BIN_DEFAULT);
  const std::string swarm = env_or("EVO_SWARM", EVO_SWARM_DEFAULT);
  const int domain = std::stoi(env_or("EVO_DDS_DOMAIN", "222"));
  ::setenv("EVO_DDS_DOMAIN", std::to_string(domain).c_str(), 1);
  char tmpl[] = "/tmp/evo-load-XXXXXX";
  const fs::path dir = ::mkdtemp(tmpl);
  const fs::path run_dir = dir / "run";
  // Discovery as on a cluster with deploy/cyclonedds-cluster.xml (a star): the coordinator
  // has participant index 0 and every worker announces itself to that one port only; the
  // coordinator answers each. Workers never discover one another, as on separate hosts. (With
  // the loopback file's "all 121 indices of 127.0.0.1" every participant discovers every
  // other: quadratic, measured 10-18 s for a worker's first task with 200 participants.)
  // Shard k's coordinator has participant index k; workers announce to those ports only.
  auto coordinator_port = [&](int k) { return 7400 + 250 * domain + 10 + 2 * k; };  // PB + DG*d + d1 + PI*k
  auto write_config = [&](const std::string& name, const std::string& index,
                          const std::vector<std::string>& peers) {
    std::ofstream out(dir / name);
    out << "<CycloneDDS xmlns=\"https://cdds.io/config\"><Domain Id=\"any\">"
        << "<General><Interfaces><NetworkInterface name=\"lo\"/></Interfaces>"
        << "<AllowMulticast>false</AllowMulticast></General>"
        << "<Discovery><ParticipantIndex>" << index << "</ParticipantIndex>"
        << "<MaxAutoParticipantIndex>40</MaxAutoParticipantIndex><Peers>";
    for (const auto& peer : peers) out << "<Peer address=\"" << peer << "\"/>";
    out << "</Peers><LeaseDuration>2 s</LeaseDuration></Discovery>"
        << "<Internal><WriteBatch>true</WriteBatch></Internal></Domain></CycloneDDS>\n";
    return "file://" + (dir / name).string();
  };
  std::vector<std::string> coordinator_peers;
  for (int k = 0; k < shards; ++k) {
    coordinator_peers.push_back("127.0.0.1:" + std::to_string(coordinator_port(k)));
  }
  // With shards, the workers of swarm process p announce themselves to shard p % S only
  // (as a cluster would give each rack its own shard), so each coordinator discovers and
  // tracks only its own workers; the coordinators find each other through their peer lists.
  std::vector<std::string> worker_configs;
  for (int k = 0; k < shards; ++k) {
    worker_configs.push_back(write_config("worker" + std::to_string(k) + ".xml", "auto",
                                          {coordinator_peers[static_cast<std::size_t>(k)]}));
  }
  {
    std::ofstream job(dir / "job.textproto");
    job << "name: \"load\"\n"
        << "problem { name: \"bench.cost\" bench_cost { millis: " << millis << " } }\n"
        << "demes { count: 8 size: 64 engine { generational { tournament_size: 4 p_best: 0.75 "
           "crossover_probability: 0.8 mutation_probability: 0.5 elitism: 1 } }\n"
        << "        variation { vector { crossover: UNIFORM mutation: GAUSSIAN } } }\n"
        << "migration { topology: RING interval: 2000 count: 2 }\n"
        << "budget { evaluations: " << budget << " }\nseed: 11\n"
        << "dispatch { lease_seconds: 20 }\n";
    if (shards > 1) job << "sharding { shards: " << shards << " }\n";
  }
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<pid_t> coordinators;
  std::vector<fs::path> run_dirs;
  for (int k = 0; k < shards; ++k) {
    const std::string config =
        write_config("coordinator" + std::to_string(k) + ".xml", std::to_string(k), coordinator_peers);
    ::setenv("CYCLONEDDS_URI", config.c_str(), 1);
    run_dirs.push_back(shards > 1 ? run_dir / ("s" + std::to_string(k)) : run_dir);
    std::vector<std::string> args = {evo, "coordinator", (dir / "job.textproto").string(),
                                     "--run-dir", run_dirs.back().string(), "--quiet"};
    if (shards > 1) args.insert(args.end(), {"--shard", std::to_string(k)});
    const fs::path out = dir / ("coordinator" + std::to_string(k) + ".out");
    coordinators.push_back(spawn(args, out, out.string() + ".err"));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  std::vector<pid_t> swarms;
  std::vector<fs::path> outputs;
  auto start_swarm = [&](int index) {
    const fs::path out = dir / ("swarm" + std::to_string(index) + ".out");
    outputs.push_back(out);
    ::setenv("CYCLONEDDS_URI", worker_configs[static_cast<std::size_t>(index % shards)].c_str(), 1);
    swarms.push_back(spawn({swarm, "--job", "load", "--workers", std::to_string(workers / procs),
                            "--prefix", "s" + std::to_string(index), "--churn", std::to_string(churn),
                            "--seed", std::to_string(index + 1), "--heartbeat", heartbeat}, out, out.string() + ".err"));
  };
  for (int p = 0; p < procs; ++p) start_swarm(p);

  std::vector<ProcSample> last(coordinators.size());
  std::vector<int> codes(coordinators.size(), -1);
  std::vector<bool> ended(coordinators.size(), false);
  bool killed = false;
  auto all_ended = [&] {
    for (std::size_t k = 0; k < coordinators.size(); ++k) {
      if (!ended[k]) ended[k] = exited(coordinators[k], &codes[k]);
    }
    return std::all_of(ended.begin(), ended.end(), [](bool e) { return e; });
  };
  while (!all_ended()) {
    std::uint64_t done_so_far = 0;
    for (std::size_t k = 0; k < coordinators.size(); ++k) {
      if (ended[k]) continue;
      if (auto s = sample(coordinators[k])) last[k] = *s;
      done_so_far += progress(run_dirs[k]);
    }
    if (!killed && done_so_far >= budget * 4 / 10) {
      ::kill(swarms[0], SIGKILL);  // N/P workers vanish at once
      killed = true;
      start_swarm(procs);
    }
    if (std::chrono::steady_clock::now() - t0 > std::chrono::minutes(10)) {
      for (std::size_t k = 0; k < coordinators.size(); ++k) {
        if (!ended[k]) ::kill(coordinators[k], SIGKILL);
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  int started = 0, left = 0;
  std::vector<double> first_ms;
  for (std::size_t i = 0; i < swarms.size(); ++i) {
    int swarm_code = 0;
    for (int k = 0; k < 400 && !exited(swarms[i], &swarm_code); ++k) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    const std::string out = read_file(outputs[i]);
    if (i == 0 && killed) {
      started += workers / procs;  // killed before it could report
      continue;
    }
    started += static_cast<int>(json_number(out, "started").value_or(0));
    left += static_cast<int>(json_number(out, "left").value_or(0));
    const auto open = out.find('[');
    std::istringstream list(out.substr(open + 1, out.find(']') - open - 1));
    std::string item;
    while (std::getline(list, item, ',')) {
      if (!item.empty()) first_ms.push_back(std::stod(item));
    }
  }
  std::sort(first_ms.begin(), first_ms.end());
  double evaluations = 0, job_wall = 0, applied = 0, reissued = 0, cpu = 0, rss = 0;
  bool done = true;
  int code = 0;
  for (std::size_t k = 0; k < run_dirs.size(); ++k) {
    const std::string summary = read_file(run_dirs[k] / "summary.json");
    evaluations += json_number(summary, "evaluations").value_or(-1);
    job_wall = std::max(job_wall, json_number(summary, "wall_seconds").value_or(wall));
    reissued += json_number(summary, "reissued").value_or(-1);
    if (const auto at = summary.find("\"applied_by_worker\": {"); at != std::string::npos) {
      std::istringstream fields(summary.substr(at + 22, summary.find('}', at) - at - 22));
      std::string field;
      while (std::getline(fields, field, ',')) applied += std::strtod(field.c_str() + field.find(':') + 1, nullptr);
    }
    done = done && summary.find("\"state\": \"DONE\"") != std::string::npos;
    cpu += last[k].cpu_seconds;
    rss = std::max(rss, last[k].peak_rss_mib);
    code = std::max(code, codes[k]);
  }

  std::printf("load_bench: %d workers in %d processes (+1 replacement), bench.cost %.1f ms, budget %llu, %d coordinator shard%s, heartbeat %s s\n",
              workers, procs, millis, static_cast<unsigned long long>(budget), shards, shards > 1 ? "s" : "", heartbeat.c_str());
  std::printf("  %-44s %s\n", "job", done ? "DONE" : "NOT DONE");
  std::printf("  %-44s %.0f (applied once each: %.0f)\n", "evaluations", evaluations, applied);
  std::printf("  %-44s %d started, %d left and were replaced, %d killed (SIGKILL)\n", "workers",
              started, left, killed ? workers / procs : 0);
  std::printf("  %-44s %.0f\n", "re-issued tasks", reissued);
  std::printf("  %-44s %.0f tasks/s over %.1f s\n", "throughput", evaluations / job_wall, job_wall);
  std::printf("  %-44s %.2f s = %.0f%% of one core, %.0f us per task\n",
              shards > 1 ? "coordinator CPU (all shards)" : "coordinator CPU", cpu,
              100.0 * cpu / job_wall, 1e6 * cpu / evaluations);
  for (std::size_t k = 0; shards > 1 && k < last.size(); ++k) {
    std::printf("  %-44s %.2f s = %.0f%% of one core\n", ("  shard " + std::to_string(k)).c_str(),
                last[k].cpu_seconds, 100.0 * last[k].cpu_seconds / job_wall);
  }
  std::printf("  %-44s %.1f MiB\n", shards > 1 ? "coordinator peak RSS (largest shard)" : "coordinator peak RSS", rss);
  std::printf("  %-44s median %.0f ms, p90 %.0f ms, max %.0f ms (%zu workers)\n",
              "discovery: worker start -> first task", percentile(first_ms, 0.5),
              percentile(first_ms, 0.9), first_ms.empty() ? -1.0 : first_ms.back(), first_ms.size());
  std::printf("  run folder %s\n", dir.c_str());
  if (check) {
    bool ok = true;
    auto expect = [&](bool c, const std::string& what) {
      if (!c) std::printf("load_bench: CHECK FAILED: %s\n", what.c_str());
      ok = ok && c;
    };
    expect(code == 0 && done, "the coordinator finished the job (exit " + std::to_string(code) + ")");
    expect(evaluations == static_cast<double>(budget), "evaluations == budget");
    expect(applied == static_cast<double>(budget), "every result applied exactly once");
    expect(started >= workers, "at least the requested number of workers took part");
    expect(churn <= 0 || left > 0, "workers left and joined during the job");
    expect(killed, "a swarm process was killed mid-job");
    return ok ? 0 : 1;
  }
  return 0;
}
