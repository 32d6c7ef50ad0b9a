// evo replay: re-simulates a run's best genome (or any genome) with recording and writes
// the trajectory (CSV), a picture (SVG) and the evaluation (JSON); also used by `evo run`
// and `evo coordinator` after a finished job.
#include <google/protobuf/io/tokenizer.h>
#include <google/protobuf/text_format.h>
#include <spdlog/spdlog.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "algorithms/contracts.hpp"
#include "algorithms/params.hpp"
#include "algorithms/problem.hpp"
#include "cli/args.hpp"
#include "cli/commands.hpp"
#include "coordinator/genome_file.hpp"
#include "coordinator/job_file.hpp"
#include "coordinator/job_override.hpp"
#include "coordinator/report.hpp"
#include "sim/plugins.hpp"

namespace evo::cli {
namespace {

namespace fs = std::filesystem;

proto::Genome read_genome(const fs::path& path, std::optional<double>& fitness) {
  return coordinator::read_genome_file(path, fitness);
}

std::string format_number(double value) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", value);
  return buf;
}

}  // namespace

bool replay_genome(const proto::JobSpec& spec, const proto::Genome& genome, std::uint64_t seed,
                   const fs::path& out_dir, const std::string& stem, bool print) {
  const auto problem = sim::process_problems().make(spec.problem());
  if (print) {
    const algorithms::Evaluation evaluation = problem->evaluate(genome, seed);
    std::printf("problem %s, seed %llu\nfitness %s\n", problem->name().c_str(),
                static_cast<unsigned long long>(seed), format_number(evaluation.fitness).c_str());
    for (const auto& [key, value] : evaluation.measures) {
      std::printf("  %s %s\n", key.c_str(), format_number(value).c_str());
    }
    std::fflush(stdout);
  }
  return problem->write_replay(genome, seed, out_dir, stem);
}

void replay_run_best(const proto::JobSpec& spec, const fs::path& run_dir) {
  try {
    std::optional<double> fitness;
    const proto::Genome genome = read_genome(run_dir / "best.textproto", fitness);
    if (replay_genome(spec, genome, kReplaySeed, run_dir, "best_path", false)) {
      spdlog::info("best genome replayed: picture {}", (run_dir / "best_path.svg").string());
      // The coordinator wrote report.html before the replay existed: add the picture.
      coordinator::write_html_report(run_dir, spec.name() + " (" + spec.problem().name() + ")");
    }
  } catch (const std::exception& error) {
    spdlog::warn("could not replay the best genome: {}", error.what());
  }
}

namespace {
std::string read_file_or_empty(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}
}  // namespace

int report_command(int argc, char** argv) {
  const Args args = parse_command_line("report", argc, argv);
  if (args.positional().size() != 1) throw InvalidInput("usage: evo report RUN_DIR");
  const fs::path run_dir = args.positional()[0];
  std::string title = run_dir.filename().string();
  if (const std::string job = read_file_or_empty(run_dir / "job.textproto"); !job.empty()) {
    proto::JobSpec spec;
    if (google::protobuf::TextFormat::ParseFromString(job, &spec)) {
      title = spec.name() + " (" + spec.problem().name() + ")";
    }
  }
  if (!coordinator::write_html_report(run_dir, title)) {
    throw InvalidInput(run_dir.string() + ": no stats.csv with data to report");
  }
  std::printf("%s\n", (run_dir / "report.html").c_str());
  return kExitOk;
}

int replay_command(int argc, char** argv) {
  const Args args = parse_command_line("replay", argc, argv);
  const auto& positional = args.positional();
  if (positional.empty() || positional.size() > 2) {
    throw InvalidInput("usage: evo replay RUN_DIR [--out DIR] [--seed S] [--duration SECONDS] "
                       "[--schedule EVENTS] [--switch-to GENOME_FILE] [--set FIELD.PATH=VALUE]..., "
                       "or evo replay JOB_FILE|RUN_DIR GENOME_FILE [...]");
  }
  const std::uint64_t seed = args.unsigned_integer("seed", kReplaySeed);
  fs::path job_path;
  fs::path genome_path;
  fs::path out_dir;
  if (positional.size() == 1) {
    const fs::path run_dir = positional[0];
    if (!fs::is_directory(run_dir)) throw InvalidInput(run_dir.string() + ": not a run folder");
    job_path = run_dir / "job.textproto";
    genome_path = run_dir / "best.textproto";
    out_dir = run_dir;
  } else {
    // Another genome of a run (e.g. a pinned one) under the run's own job: RUN_DIR stands
    // for RUN_DIR/job.textproto.
    job_path = fs::is_directory(positional[0]) ? fs::path(positional[0]) / "job.textproto" : fs::path(positional[0]);
    genome_path = positional[1];
    out_dir = genome_path.parent_path().empty() ? fs::path(".") : genome_path.parent_path();
  }
  if (!fs::exists(job_path)) throw InvalidInput(job_path.string() + ": job file not found");
  if (!fs::exists(genome_path)) throw InvalidInput(genome_path.string() + ": genome file not found");
  out_dir = args.value_or("out", out_dir.string());
  // A replay evaluates one genome: the population the job would start from (e.g. a phase 2's
  // from_run, perhaps not on this machine) is not needed.
  coordinator::LoadedJob job = coordinator::load_job(job_path.string(), sim::process_problems(),
                                                     [](proto::JobSpec& spec) { spec.clear_initial_population(); });
  if (const auto duration = args.value("duration")) {
    // The simulated time of the replay, for the problems with a max_time (robots).
    const double seconds = args.number("duration", 0.0);
    (void)duration;
    // The episode length is the problem's max_time parameter, wherever its message has it
    // (lgp.biped26: stop.max_time); untyped problems read it from params.
    std::string path = "problem.params.max_time";
    const std::string& name = job.spec.problem().name();
    if (const auto* params = sim::process_problems().params_descriptor(name)) {
      const auto* field = algorithms::problem_spec_field(*params);
      const std::string inner = algorithms::find_param(*params, "max_time");
      if (field == nullptr || inner.empty()) {
        throw InvalidInput("--duration: problem " + name + " has no episode length (max_time)");
      }
      path = "problem." + field->name() + "." + inner;
    }
    coordinator::set_job_field(job.spec, path, format_number(seconds));
  }
  apply_set_options(args, job);
  // Gait modulation at run time (cpg.biped14, thesis §5.5.2): the schedule of bias, time-scale,
  // stop, go and switch events, and the genome a switch changes to. A replay runs one schedule:
  // --schedule replaces the job's schedule and schedules.
  const bool modulated = args.value("schedule") || args.value("switch-to");
  if (modulated && job.spec.problem().name() != "cpg.biped14") {
    throw InvalidInput(std::string(args.value("schedule") ? "--schedule" : "--switch-to") +
                       ": only for cpg.biped14 (gait modulation)");
  }
  if (const auto schedule = args.value("schedule")) {
    auto* modulation = job.spec.mutable_problem()->mutable_cpg_biped14()->mutable_modulation();
    modulation->clear_schedules();
    modulation->add_schedules(*schedule);
  }
  if (const auto other = args.value("switch-to")) {
    job.spec.mutable_problem()->mutable_cpg_biped14()->mutable_modulation()->set_switch_genome(*other);
  }
  if (modulated) {
    try {
      sim::process_problems().make(job.spec.problem());
    } catch (const InvalidInput& error) {
      throw InvalidInput(std::string(args.value("schedule") ? "--schedule: " : "--switch-to: ") + error.what());
    }
  }
  std::optional<double> recorded;
  const proto::Genome genome = read_genome(genome_path, recorded);
  if (recorded) std::printf("recorded fitness %s\n", format_number(*recorded).c_str());
  if (!replay_genome(job.spec, genome, seed, out_dir, "best_path", true)) {
    std::printf("problem %s has nothing to replay\n", job.spec.problem().name().c_str());
    return kExitOk;
  }
  std::printf("wrote %s, %s and %s\n", (out_dir / "best_path.svg").string().c_str(),
              (out_dir / "best_path.csv").string().c_str(),
              (out_dir / "best_path.json").string().c_str());
  return kExitOk;
}

}  // namespace evo::cli
