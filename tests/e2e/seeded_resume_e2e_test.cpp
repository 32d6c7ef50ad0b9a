// End-to-end: a seeded run (Paper VI's phase 2: `evo coordinator JOB --seed-from RUN_DIR`,
// JobSpec.initial_population) killed with SIGKILL and resumed from its checkpoint over DDS,
// coordinator + 2 workers. The resumed run must finish the budget exactly, resume from the
// seed it started with (not from what the phase-1 folder holds by then) and keep the seed's
// genes in every member: the job evolves only the redrawn hip2 and ankle genes
// (evolve_only_randomised), so every other gene of every member, before and after the
// resume, is the seed's to the bit.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <google/protobuf/text_format.h>
#include <signal.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "coordinator/checkpoint_file.hpp"
#include "proto/checkpoint.pb.h"
#include "proto/evo.pb.h"
#include "tests/support/harness.hpp"

namespace evo::testing {
namespace {

using std::chrono::milliseconds;
using ::testing::HasSubstr;

constexpr std::uint64_t kBudget = 4800;
constexpr std::uint64_t kCheckpointEvery = 480;  // 4 generations of 2 x 60

// Method 3 phase 2's problem and seeding (examples/cpg/method3_phase2.textproto) with
// 0.5 s evaluations, so the test runs in seconds.
std::string phase2_job(const std::string& name) {
  std::ostringstream t;
  t << "name: \"" << name << "\"\n"
    << "problem { name: \"cpg.biped14\"\n"
    << "  cpg_biped14 { support { kind: TWO_POINT duration: FIRST_SECONDS }\n"
    << "    joints { held: [\"left_hip3\", \"right_hip3\"] } max_time: 0.5 } }\n"
    << "initial_population { randomise: \"hip2\" randomise: \"ankles\" evolve_only_randomised: true }\n"
    << "demes { count: 2 size: 60\n"
    << "  engine { generational { tournament_size: 8 p_best: 0.75 crossover_probability: 0\n"
    << "    mutation_probability: 1.0 elitism: 1 } }\n"
    << "  variation { vector { crossover: NO_CROSSOVER mutation: UNIFORM_RESET gene_probability: 0.119 } } }\n"
    << "migration { topology: RING interval: 1200 count: 2 selection: SELECT_BEST replacement: REPLACE_WORST }\n"
    << "checkpoint { every_evaluations: " << kCheckpointEvery << " }\n"
    << "dispatch { lease_seconds: 30 }\n"
    << "budget { evaluations: " << kBudget << " }\n"
    << "seed: 1\n";
  return t.str();
}

proto::Checkpoint read_checkpoint(const std::filesystem::path& file) {
  return coordinator::decode_checkpoint(read_file(file), file.string());
}

std::vector<double> genes_of(const proto::Genome& genome) {
  return {genome.real().values().begin(), genome.real().values().end()};
}

// Every member (parents and bred offspring) of every deme in the checkpoint.
std::vector<std::vector<double>> members(const proto::Checkpoint& checkpoint) {
  std::vector<std::vector<double>> out;
  for (const auto& deme : checkpoint.model().demes()) {
    const auto& g = deme.engine().generational();
    for (const auto& m : g.parents()) out.push_back(genes_of(m.genome()));
    for (const auto& m : g.offspring()) {
      if (m.has_genome()) out.push_back(genes_of(m.genome()));
    }
  }
  return out;
}

struct SeedCheck {
  std::size_t members{0};
  std::size_t kept_genes_differing{0};  // genes outside the randomised set that moved
  std::size_t members_with_new_genes{0};  // members whose randomised genes left the seed's
};

SeedCheck check_seed(const std::vector<std::vector<double>>& population, const std::vector<double>& seed,
                     const std::set<std::uint32_t>& randomised) {
  SeedCheck c;
  for (const auto& genes : population) {
    ++c.members;
    if (genes.size() != seed.size()) {
      ++c.kept_genes_differing;
      continue;
    }
    bool changed = false;
    for (std::size_t i = 0; i < genes.size(); ++i) {
      if (randomised.count(static_cast<std::uint32_t>(i)) > 0) {
        changed = changed || genes[i] != seed[i];
      } else if (genes[i] != seed[i]) {
        ++c.kept_genes_differing;
      }
    }
    if (changed) ++c.members_with_new_genes;
  }
  return c;
}

TEST(SeededRunEndToEnd, KilledSeededCoordinatorResumesWithTheSeedItStartedFrom) {
  TestEnv env("seeded-resume");
  // Phase 1's run folder: its best is the Method 1 walker of examples/cpg/genomes.
  const auto phase1 = env.dir() / "phase1";
  std::filesystem::create_directories(phase1);
  const std::string best_text = read_file(source_dir() / "examples/cpg/genomes/method1_best.textproto");
  ASSERT_FALSE(best_text.empty());
  {
    std::ofstream(phase1 / "best.textproto") << best_text;
  }
  proto::BestIndividual seed_best;
  ASSERT_TRUE(google::protobuf::TextFormat::ParseFromString(best_text, &seed_best));
  const std::vector<double> seed = genes_of(seed_best.genome());
  ASSERT_EQ(seed.size(), 84u);

  const auto job = env.write_file("job.textproto", phase2_job("e2e-seeded"));
  const auto run_dir = env.dir() / "run";
  Process w0(env.dir(), "w0", {"worker", "--jobs", "e2e-seeded", "--name", "w0", "--idle-exit", "60"});
  Process w1(env.dir(), "w1", {"worker", "--jobs", "e2e-seeded", "--name", "w1", "--idle-exit", "60"});
  {
    Process first(env.dir(), "first",
                  {"coordinator", job.string(), "--run-dir", run_dir.string(), "--seed-from", phase1.string()});
    ASSERT_TRUE(eventually([&] { return recorded_evaluations(run_dir) >= 3 * kCheckpointEvery; },
                           milliseconds(120000)))
        << first.err();
    first.kill(SIGKILL);
    first.wait(milliseconds(5000));
    EXPECT_THAT(first.err(), HasSubstr("initial population seeded from"));
  }
  const std::uint64_t seen_before_crash = recorded_evaluations(run_dir);
  ASSERT_LT(seen_before_crash, kBudget) << "the run finished before the kill";
  const proto::Checkpoint crashed = read_checkpoint(run_dir / "checkpoint.pb");
  const std::uint64_t checkpointed = crashed.evaluations();
  EXPECT_GT(checkpointed, 0u);
  // The seed travels inside the job of the checkpoint and of the run folder.
  ASSERT_TRUE(crashed.spec().initial_population().has_genome());
  EXPECT_EQ(genes_of(crashed.spec().initial_population().genome()), seed);
  const auto& resolved = crashed.spec().initial_population().randomise_genes();
  const std::set<std::uint32_t> randomised(resolved.begin(), resolved.end());
  EXPECT_EQ(randomised.size(), 31u);  // hip2 (10), ankle (10), foot (11, with c4)
  const SeedCheck at_crash = check_seed(members(crashed), seed, randomised);
  EXPECT_GE(at_crash.members, 120u);
  EXPECT_EQ(at_crash.kept_genes_differing, 0u);
  EXPECT_GT(at_crash.members_with_new_genes, 60u);

  // Phase 1's folder moves on after the crash (another best): the resume must not read it.
  {
    proto::BestIndividual other = seed_best;
    for (int i = 0; i < other.genome().real().values_size(); ++i) {
      other.mutable_genome()->mutable_real()->set_values(i, 0.5 * other.genome().real().values(i));
    }
    std::string text;
    google::protobuf::TextFormat::PrintToString(other, &text);
    std::ofstream(phase1 / "best.textproto") << text;
  }
  // Resuming with the original command line reads the new best: another job, refused.
  Process refused(env.dir(), "refused", {"coordinator", job.string(), "--run-dir", run_dir.string(), "--seed-from",
                                         phase1.string(), "--resume"});
  const auto refused_code = refused.wait(milliseconds(30000));
  ASSERT_TRUE(refused_code.has_value());
  EXPECT_NE(*refused_code, 0);
  EXPECT_THAT(refused.err(), HasSubstr("the job differs from the one in"));
  // Resuming the run folder's own job (the seed inline) continues the run.
  Process second(env.dir(), "second", {"coordinator", (run_dir / "job.textproto").string(), "--run-dir",
                                       run_dir.string(), "--resume"});
  ASSERT_EQ(second.wait(milliseconds(180000)), 0) << second.err();
  EXPECT_THAT(second.err(), HasSubstr("resumed from the checkpoint"));
  EXPECT_THAT(second.err(), ::testing::Not(HasSubstr("initial population seeded from")));
  EXPECT_EQ(summary_value(run_dir, "evaluations"), static_cast<double>(kBudget));
  EXPECT_EQ(summary_value(run_dir, "resumes"), 1);
  const double resumed_from = summary_value(run_dir, "resumed_from");
  EXPECT_EQ(resumed_from, static_cast<double>(checkpointed));
  EXPECT_EQ(std::fmod(resumed_from, static_cast<double>(kCheckpointEvery)), 0.0);
  EXPECT_GE(resumed_from + summary_value(run_dir, "redone"), static_cast<double>(seen_before_crash));

  const proto::Checkpoint done = read_checkpoint(run_dir / "checkpoint.pb");
  EXPECT_EQ(done.evaluations(), kBudget);
  EXPECT_EQ(done.resumes(), 1u);
  EXPECT_EQ(genes_of(done.spec().initial_population().genome()), seed);
  const SeedCheck at_end = check_seed(members(done), seed, randomised);
  EXPECT_GE(at_end.members, 120u);
  EXPECT_EQ(at_end.kept_genes_differing, 0u);
  EXPECT_GT(at_end.members_with_new_genes, 60u);
  // The run's best is a seeded member too.
  proto::BestIndividual best;
  ASSERT_TRUE(google::protobuf::TextFormat::ParseFromString(read_file(run_dir / "best.textproto"), &best));
  EXPECT_EQ(check_seed({genes_of(best.genome())}, seed, randomised).kept_genes_differing, 0u);
  // The stats read as one run: evaluation points strictly increase per deme.
  std::map<std::string, long> last;
  for (const auto& row : read_csv(run_dir / "stats.csv")) {
    const long e = std::stol(row.at("evaluations"));
    const std::string deme = row.at("deme");
    if (last.count(deme) > 0) {
      EXPECT_GT(e, last[deme]) << "deme " << deme;
    }
    last[deme] = e;
  }
}

std::string bench_job(const std::string& name, int demes, int size, std::uint64_t budget) {
  std::ostringstream t;
  t << "name: \"" << name << "\"\n"
    << "problem { name: \"bench.rastrigin\" bench_rastrigin { dimension: 4 } }\n"
    << "demes { count: " << demes << " size: " << size << "\n"
    << "  engine { steady_state { crossover_probability: 0.9 mutation_probability: 1 } }\n"
    << "  variation { vector { crossover: UNIFORM mutation: GAUSSIAN } } }\n"
    << "migration { topology: NO_TOPOLOGY }\n"
    << "budget { evaluations: " << budget << " }\n"
    << "seed: 4\n";
  return t.str();
}

struct Member {
  std::vector<double> genes;
  double fitness;
};

// The evaluated members of each steady-state deme of a checkpoint, in member order.
std::vector<std::vector<Member>> steady_members(const proto::Checkpoint& checkpoint) {
  std::vector<std::vector<Member>> out;
  for (const auto& deme : checkpoint.model().demes()) {
    auto& members = out.emplace_back();
    for (const auto& m : deme.engine().steady_state().members()) {
      if (m.evaluated()) members.push_back({genes_of(m.genome()), m.fitness()});
    }
  }
  return out;
}

TEST(SeededRunEndToEnd, AWholePopulationPhaseTwoStartsEveryDemeFromPhaseOnesFinalMembers) {
  TestEnv env("whole-population");
  const auto phase1 = env.dir() / "phase1";
  Process first(env.dir(), "first",
                {"run", env.write_file("p1.textproto", bench_job("e2e-p1", 2, 12, 600)).string(),
                 "--workers", "1", "--run-dir", phase1.string(), "--quiet"});
  ASSERT_EQ(first.wait(milliseconds(60000)), 0) << first.err();
  // Phase 2: three demes of 8, and a budget of just their initial members.
  const auto phase2 = env.dir() / "phase2";
  Process second(env.dir(), "second",
                 {"run", env.write_file("p2.textproto", bench_job("e2e-p2", 3, 8, 24)).string(),
                  "--workers", "1", "--run-dir", phase2.string(), "--seed-from", phase1.string(),
                  "--whole-population"});
  ASSERT_EQ(second.wait(milliseconds(60000)), 0) << second.err();
  EXPECT_THAT(second.err(), HasSubstr("initial population: the 24 members of 2 demes of"));

  auto before = steady_members(read_checkpoint(phase1 / "checkpoint.pb"));
  ASSERT_EQ(before.size(), 2u);
  for (auto& deme : before) {
    ASSERT_EQ(deme.size(), 12u);
    std::stable_sort(deme.begin(), deme.end(),
                     [](const Member& a, const Member& b) { return a.fitness > b.fitness; });
  }
  const proto::Checkpoint done = read_checkpoint(phase2 / "checkpoint.pb");
  EXPECT_EQ(done.evaluations(), 24u);
  const auto after = steady_members(done);
  ASSERT_EQ(after.size(), 3u);
  for (std::size_t d = 0; d < 3; ++d) {
    ASSERT_EQ(after[d].size(), 8u) << "deme " << d;
    for (std::size_t i = 0; i < 8; ++i) {
      const Member& source = before[d % 2][i];  // the run's deme d mod 2, best first
      EXPECT_EQ(after[d][i].genes, source.genes) << "deme " << d << " member " << i;
      // Evaluated afresh by the worker: the same deterministic fitness.
      EXPECT_EQ(after[d][i].fitness, source.fitness) << "deme " << d << " member " << i;
    }
  }
  // The population is in the run folder's job, so the run can be resumed or replayed without
  // phase 1's folder; the announcement to the workers leaves it out.
  proto::JobSpec written;
  ASSERT_TRUE(google::protobuf::TextFormat::ParseFromString(read_file(phase2 / "job.textproto"), &written));
  EXPECT_EQ(written.initial_population().population_size(), 2);
  EXPECT_EQ(written.initial_population().population(0).members_size(), 12);
  EXPECT_DOUBLE_EQ(summary_value(phase2, "best"), before[0][0].fitness > before[1][0].fitness
                                                      ? before[0][0].fitness
                                                      : before[1][0].fitness);
}

}  // namespace
}  // namespace evo::testing
