#include "tests/support/harness.hpp"
#include "coordinator/checkpoint_file.hpp"
#include "coordinator/job_file.hpp"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <google/protobuf/text_format.h>

#include <unistd.h>

#include "algorithms/contracts.hpp"
#include "algorithms/island_model.hpp"
#include "proto/checkpoint.pb.h"
#include "sim/problems/builtin.hpp"

namespace evo::coordinator {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using ::testing::StartsWith;

// A valid job, one field per line, so that tests can name the line of each field.
std::vector<std::string> base_lines() {
  return {
      "name: \"t\"",                                      // 1
      "problem {",                                        // 2
      "  name: \"bench.rastrigin\"",                      // 3
      "  bench_rastrigin { dimension: 3 }",               // 4
      "}",                                                // 5
      "demes {",                                          // 6
      "  count: 2",                                       // 7
      "  size: 10",                                       // 8
      "  engine { steady_state { crossover_probability: 0.9 mutation_probability: 1 } }",  // 9
      "  variation { vector { crossover: UNIFORM mutation: GAUSSIAN } }",                 // 10
      "}",                                                // 11
      "migration { topology: RING interval: 50 count: 2 }",  // 12
      "budget {",                                         // 13
      "  evaluations: 200",                               // 14
      "}",                                                // 15
      "seed: 1",                                          // 16
  };
}

std::string join(const std::vector<std::string>& lines) {
  std::string text;
  for (const auto& line : lines) text += line + "\n";
  return text;
}

// The base job with line `number` (1-based) replaced by `replacement`.
std::string with_line(int number, const std::string& replacement) {
  auto lines = base_lines();
  lines.at(static_cast<std::size_t>(number - 1)) = replacement;
  return join(lines);
}

LoadedJob load(const std::string& text) {
  return load_job_from_text(text, "job.textproto", sim::builtin_problems());
}

// The message of the InvalidInput thrown by loading `text`, or "" if it loads.
std::string load_error(const std::string& text) {
  try {
    load(text);
  } catch (const InvalidInput& error) {
    return error.what();
  }
  return "";
}

TEST(JobFile, BaseJobLoads) {
  const auto job = load(join(base_lines()));
  EXPECT_EQ(job.spec.name(), "t");
  EXPECT_EQ(job.source, "job.textproto");
  EXPECT_EQ(job.schema.lower_size(), 3);
  EXPECT_EQ(job.text, join(base_lines()));
}

TEST(JobFile, SyntaxErrorNamesFileLineAndColumn) {
  // "  size: }" : the value is missing where the '}' stands, column 9.
  const std::string error = load_error(with_line(8, "  size: }"));
  EXPECT_THAT(error, StartsWith("job.textproto:8:9: ")) << error;
}

TEST(JobFile, ParseJobTextReportsSyntaxErrors) {
  EXPECT_THAT([] { parse_job_text("name: \"a\"\nseed: x\n", "s.textproto"); },
              ::testing::ThrowsMessage<InvalidInput>(StartsWith("s.textproto:2:7: ")));
}

TEST(JobFile, UnknownFieldIsNamed) {
  // Protobuf reports the column of the token after the unknown name.
  const std::string error = load_error(with_line(8, "  sise: 10"));
  EXPECT_THAT(error, StartsWith("job.textproto:8:7: ")) << error;
  EXPECT_THAT(error, HasSubstr("DemeSpec\" has no field named \"sise\"")) << error;
}

TEST(JobFile, PinnedWorkerNamesAreChecked) {
  const std::string good = join(base_lines()) + "dispatch { workers: \"robot-1\" workers: \"lab.pc2\" }\n";
  EXPECT_EQ(load(good).spec.dispatch().workers_size(), 2);
  const std::string error = load_error(join(base_lines()) + "dispatch { workers: \"robot 1\" }\n");
  EXPECT_THAT(error, HasSubstr("dispatch.workers: 'robot 1' is not a worker name")) << error;
}

TEST(JobFile, UnknownEnumValueIsNamed) {
  const std::string error = load_error(with_line(12, "migration { topology: RINGG }"));
  EXPECT_THAT(error, StartsWith("job.textproto:12:")) << error;
  EXPECT_THAT(error, HasSubstr("RINGG")) << error;
}

TEST(JobFile, BadDemeSizeNamesItsLineAndField) {
  const std::string error = load_error(with_line(8, "  size: 3"));
  EXPECT_THAT(error, StartsWith("job.textproto:8: demes.size: ")) << error;
}

TEST(JobFile, DefaultedDemeSizeNamesTheEnclosingMessage) {
  // Without a size the deme size is 0: the error points at "demes {". (No migration, so
  // that the migration count is not the first thing found wrong.)
  auto lines = base_lines();
  lines[7] = "";
  lines[11] = "";
  const std::string error = load_error(join(lines));
  EXPECT_THAT(error, StartsWith("job.textproto:6: demes.size: ")) << error;
}

TEST(JobFile, ATypedParameterOutOfItsBoundsNamesItsLineAndTheRange) {
  const std::string error = load_error(with_line(4, "  bench_rastrigin { dimension: 0 }"));
  EXPECT_THAT(error, StartsWith("job.textproto:4: problem.bench_rastrigin.dimension: 0 is "
                                "outside [1, 100000]")) << error;
  const std::string fraction = load_error(with_line(4, "  bench_rastrigin { dimension: 2.5 }"));
  EXPECT_THAT(fraction, StartsWith("job.textproto:4:")) << fraction;
  EXPECT_THAT(fraction, HasSubstr("integer")) << fraction;
  const std::string misspelt = load_error(with_line(4, "  bench_rastrigin { dimensions: 3 }"));
  EXPECT_THAT(misspelt, StartsWith("job.textproto:4:")) << misspelt;
  EXPECT_THAT(misspelt, HasSubstr("dimensions")) << misspelt;
}

TEST(JobFile, AnOldFormParameterOfATypedProblemNamesTheNewField) {
  const std::string error = load_error(with_line(4, "  params { key: \"dim\" value: 3 }"));
  EXPECT_THAT(error, StartsWith("job.textproto:4: problem.params[\"dim\"]: problem "
                                "bench.rastrigin takes typed parameters: write them in "
                                "problem.bench_rastrigin { ... }")) << error;
  const std::string other = load_error(with_line(4, "  bench_sinc { half_width: 3 }"));
  EXPECT_THAT(other, StartsWith("job.textproto:4: problem.bench_sinc: not a parameter of "
                                "problem bench.rastrigin (its parameters go in "
                                "problem.bench_rastrigin)")) << other;
}

TEST(JobFile, AFieldWhoseAbsencePicksItsDefaultRefusesAValueItCannotHoldNamingTheDefault) {
  // Presence, not "0 = default": an unset field takes its default, a set one is the value.
  for (const auto& [line, error] : std::vector<std::pair<std::string, std::string>>{
           {"  count: 0", "demes.count: 0: at least 1 (unset: 1)"},
           {"  engine { steady_state { in_flight: 0 } }",
            "demes.engine.steady_state.in_flight: 0: at least 1 (unset: 1)"},
           {"  engine { generational { tournament_size: 0 } }",
            "demes.engine.generational.tournament_size: 0: at least 1 (unset: 2)"}}) {
    const std::string message = load_error(with_line(line.find("count") != std::string::npos ? 7 : 9, line));
    EXPECT_THAT(message, HasSubstr(error)) << line;
  }
  auto lines = base_lines();
  lines.push_back("dispatch { lease_seconds: 0 }");
  EXPECT_THAT(load_error(join(lines)),
              HasSubstr("dispatch.lease_seconds: 0 must be above 0 (leave it unset for 60 s)"));
  lines.back() = "stats_every: 0";
  EXPECT_THAT(load_error(join(lines)), HasSubstr("stats_every: 0 must be above 0"));
  lines.back() = "checkpoint { every_seconds: 0 }";
  EXPECT_THAT(load_error(join(lines)), HasSubstr("checkpoint.every_seconds: 0 must be above 0"));
  // Unset, each takes its default: the base job (no dispatch, stats_every or checkpoint) loads.
  lines.pop_back();
  EXPECT_EQ(load_error(join(lines)), "");
}

TEST(JobFile, BadParamInAMultiLineEntryNamesTheValueLine) {
  // The old form's params map (cpg.biped14's "duration", now max_time).
  auto lines = base_lines();
  lines[2] = "  name: \"cpg.biped14\"";
  lines[3] = "  params { key: \"other\" value: 1 }";
  lines.insert(lines.begin() + 4, {"  params {", "    key: \"duration\"", "    value: 0", "  }"});
  // The "duration" entry spans lines 5-8 with its value on line 7 and is named first (the keys
  // in name order), with the field it is now; "other" (line 4) has no typed counterpart.
  const std::string error = load_error(join(lines));
  EXPECT_THAT(error, StartsWith("job.textproto:7: problem.params[\"duration\"]: problem cpg.biped14 "
                                "takes typed parameters"))
      << error;
  EXPECT_THAT(error, HasSubstr("this one is now problem.cpg_biped14.max_time")) << error;
  lines.erase(lines.begin() + 4, lines.begin() + 8);
  const std::string other = load_error(join(lines));
  EXPECT_THAT(other, StartsWith("job.textproto:4: problem.params[\"other\"]: ")) << other;
  EXPECT_THAT(other, Not(HasSubstr("this one is now"))) << other;
}

TEST(JobFile, UnknownProblemNamesTheNameLine) {
  const std::string error = load_error(with_line(3, "  name: \"bench.nope\""));
  EXPECT_THAT(error, StartsWith("job.textproto:3: problem.name: unknown problem")) << error;
}

TEST(JobFile, MissingProblemIsRejectedWithoutALine) {
  auto lines = base_lines();
  lines[1] = lines[2] = lines[3] = lines[4] = "";
  const std::string error = load_error(join(lines));
  EXPECT_THAT(error, StartsWith("job.textproto: problem.name: ")) << error;
}

TEST(JobFile, BadJobNameIsRejected) {
  const std::string error = load_error(with_line(1, "name: \"has space\""));
  EXPECT_THAT(error, StartsWith("job.textproto:1: name: \"has space\" is not a valid job name"))
      << error;
  EXPECT_THAT(load_error(with_line(1, "name: \"" + std::string(65, 'a') + "\"")),
              StartsWith("job.textproto:1: name: "));
  EXPECT_THAT(load_error(with_line(1, "")), StartsWith("job.textproto: name: "));
}

TEST(JobFile, UnboundedBudgetIsRejected) {
  // The budget block is written but empty: the error names its line.
  const std::string error = load_error(with_line(14, ""));
  EXPECT_THAT(error, StartsWith("job.textproto:13: budget: ")) << error;
  EXPECT_THAT(load_error(with_line(14, "  evaluations: 0")),
              StartsWith("job.textproto:13: budget: "));
  auto lines = base_lines();
  lines[12] = lines[13] = lines[14] = "";
  EXPECT_THAT(load_error(join(lines)), StartsWith("job.textproto: budget: "));
}

TEST(JobFile, WallTimeOrTargetIsABudget) {
  EXPECT_EQ(load_error(with_line(14, "  wall_seconds: 2")), "");
  EXPECT_EQ(load_error(with_line(14, "  target_fitness: -1")), "");
}

TEST(JobFile, TheOldHasTargetFlagIsRefusedNamingTargetFitness) {
  EXPECT_THAT(load_error(with_line(14, "  has_target: true target_fitness: -1")),
              StartsWith("job.textproto:14: budget.has_target: not used any more: "
                         "budget.target_fitness alone sets the target"));
}

TEST(JobFile, NegativeTimesAreRejected) {
  EXPECT_THAT(load_error(with_line(16, "checkpoint { every_seconds: -1 }")),
              StartsWith("job.textproto:16: checkpoint.every_seconds: -1"));
  EXPECT_THAT(load_error(with_line(16, "dispatch { lease_seconds: nan }")),
              StartsWith("job.textproto:16: dispatch.lease_seconds: nan"));
  EXPECT_THAT(load_error(with_line(14, "  wall_seconds: -3")),
              StartsWith("job.textproto:14: budget.wall_seconds: -3"));
}

TEST(JobFile, HoldSecondsMayBeNegativeButMustBeFinite) {
  EXPECT_EQ(load_error(with_line(16, "dispatch { hold_seconds: -1 }")), "");  // whole window
  EXPECT_EQ(load_error(with_line(16, "dispatch { hold_seconds: 0.2 }")), "");
  EXPECT_THAT(load_error(with_line(16, "dispatch { hold_seconds: inf }")),
              StartsWith("job.textproto:16: dispatch.hold_seconds: inf is not finite"));
}

TEST(JobFile, JsonIsAccepted) {
  const std::string json = R"({
    "name": "j",
    "problem": {"name": "bench.sinc", "benchSinc": {"halfWidth": 5}},
    "demes": {"count": 2, "size": 8, "engine": {"steadyState": {"crossoverProbability": 0.9,
              "mutationProbability": 1}}},
    "migration": {"topology": "RING", "interval": "40", "count": 1},
    "budget": {"evaluations": "100"}
  })";
  const auto job = load_job_from_text(json, "job.json", sim::builtin_problems());
  EXPECT_EQ(job.spec.problem().name(), "bench.sinc");
  EXPECT_DOUBLE_EQ(job.spec.problem().bench_sinc().half_width(), 5.0);
  EXPECT_EQ(job.spec.budget().evaluations(), 100u);
  EXPECT_DOUBLE_EQ(job.schema.upper(0), 5.0);
}

TEST(JobFile, JsonErrorsNameTheFile) {
  EXPECT_THAT([] { parse_job_text(R"({"name": "j", "bogus": 1})", "job.json"); },
              ::testing::ThrowsMessage<InvalidInput>(StartsWith("job.json: ")));
  EXPECT_THAT([] { parse_job_text(R"({"name": )", "job.json"); },
              ::testing::ThrowsMessage<InvalidInput>(StartsWith("job.json: ")));
  const std::string semantic = R"({"name": "j", "problem": {"name": "bench.sinc"},
    "demes": {"size": 2}, "budget": {"evaluations": "10"}})";
  EXPECT_THAT([&] { load_job_from_text(semantic, "job.json", sim::builtin_problems()); },
              ::testing::ThrowsMessage<InvalidInput>(StartsWith("job.json: demes.size: ")));
}

TEST(JobFile, LoadJobReadsAFile) {
  const auto path = std::filesystem::temp_directory_path() / "evo_job_file_test.textproto";
  {
    std::ofstream out(path);
    out << with_line(8, "  size: 3");
  }
  EXPECT_THAT([&] { load_job(path.string(), sim::builtin_problems()); },
              ::testing::ThrowsMessage<InvalidInput>(
                  StartsWith(path.string() + ":8: demes.size: ")));
  std::filesystem::remove(path);
}

TEST(JobFile, MissingFileIsNamed) {
  EXPECT_THAT([] { load_job("/nonexistent/job.textproto", sim::builtin_problems()); },
              ::testing::ThrowsMessage<InvalidInput>(
                  StartsWith("/nonexistent/job.textproto: cannot open the job file")));
}

TEST(JobFile, DefaultJobLoads) {
  const auto job = load_job_from_text(default_job_text(), "<default>", sim::builtin_problems());
  EXPECT_EQ(job.spec.problem().name(), "bench.rastrigin");
  EXPECT_EQ(job.schema.lower_size(), 10);
  EXPECT_EQ(job.spec.demes().count(), 4u);
  EXPECT_EQ(job.spec.demes().size(), 50u);
  EXPECT_TRUE(job.spec.demes().engine().has_steady_state());
  EXPECT_EQ(job.spec.migration().topology(), proto::RING);
  EXPECT_EQ(job.spec.migration().interval(), 500u);
  EXPECT_EQ(job.spec.migration().count(), 5u);
  EXPECT_EQ(job.spec.migration().selection(), proto::SELECT_BEST);
  EXPECT_EQ(job.spec.migration().replacement(), proto::REPLACE_WORST);
  EXPECT_EQ(job.spec.budget().evaluations(), 40000u);
  EXPECT_EQ(job.spec.seed(), 1u);
  EXPECT_DOUBLE_EQ(job.spec.checkpoint().every_seconds(), 5.0);
}

// The base job with an initial_population block in place of the seed line.
std::string seeded_job(const std::string& block) { return with_line(16, "seed: 1\n" + block); }

std::filesystem::path write_temp(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / name;
  std::ofstream out(path);
  out << text;
  return path;
}

TEST(JobFile, InitialPopulationGenomeFileIsReadIntoTheSpec) {
  const auto path = write_temp("evo_seed_genome.textproto", "real { values: [0.5, -1, 2] }\n");
  const auto job = load(seeded_job("initial_population {\n  genome_file: \"" + path.string() +
                                   "\"\n  randomise: \"1-2\"\n}"));
  ASSERT_TRUE(job.spec.initial_population().has_genome());
  EXPECT_THAT(job.spec.initial_population().genome().real().values(),
              ::testing::ElementsAre(0.5, -1.0, 2.0));
  EXPECT_THAT(job.spec.initial_population().randomise_genes(), ::testing::ElementsAre(1u, 2u));
  std::filesystem::remove(path);
}

TEST(JobFile, InitialPopulationFromRunTakesItsBestGenome) {
  const auto dir = std::filesystem::temp_directory_path() / "evo_seed_run";
  std::filesystem::create_directories(dir);
  {
    std::ofstream out(dir / "best.textproto");
    out << "job: \"p1\" fitness: 7 genome { real { values: [1, 2, 3] } }\n";
  }
  const auto job =
      load(seeded_job("initial_population { from_run: \"" + dir.string() + "\" }"));
  EXPECT_THAT(job.spec.initial_population().genome().real().values(),
              ::testing::ElementsAre(1.0, 2.0, 3.0));
  std::filesystem::remove_all(dir);
}

proto::Genome three_genes(double a) {
  proto::Genome genome;
  for (const double v : {a, 0.5, -0.5}) genome.mutable_real()->add_values(v);
  return genome;
}

void add_member(google::protobuf::RepeatedPtrField<proto::IndividualState>& members, double gene,
                double fitness, bool evaluated = true) {
  proto::IndividualState& member = *members.Add();
  *member.mutable_genome() = three_genes(gene);
  member.set_fitness(fitness);
  member.set_evaluated(evaluated);
}

// A phase-1 run folder: best.textproto and a checkpoint.pb of `problem` with a steady-state
// deme (members 1 .. 4: fitness 1, 3, NaN, not evaluated) and a generational deme (parent 2).
std::filesystem::path population_run(const std::string& name, const std::string& problem) {
  const auto dir = std::filesystem::temp_directory_path() / (name + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "best.textproto") << "job: \"p1\" fitness: 3 genome { real { values: [2, 2.5, 3] } }\n";
  proto::Checkpoint checkpoint;
  checkpoint.mutable_spec()->mutable_problem()->set_name(problem);
  auto& steady = *checkpoint.mutable_model()->add_demes()->mutable_engine()->mutable_steady_state();
  add_member(*steady.mutable_members(), 1, 1.0);
  add_member(*steady.mutable_members(), 2, 3.0);
  add_member(*steady.mutable_members(), 3, std::nan(""));
  add_member(*steady.mutable_members(), 4, 9.0, false);
  auto& generational = *checkpoint.mutable_model()->add_demes()->mutable_engine()->mutable_generational();
  add_member(*generational.mutable_parents(), 5, 2.0);
  std::ofstream(dir / "checkpoint.pb", std::ios::binary) << encode_checkpoint(checkpoint);
  return dir;
}

std::vector<double> first_genes(const proto::SeedDeme& deme) {
  std::vector<double> out;
  for (const proto::Genome& genome : deme.members()) out.push_back(genome.real().values(0));
  return out;
}

TEST(JobFile, WholePopulationTakesEachDemesEvaluatedMembersBestFirst) {
  const auto dir = population_run("evo_population_run", "bench.rastrigin");
  const auto job = load(seeded_job("initial_population { from_run: \"" + dir.string() +
                                   "\" whole_population: true }"));
  const auto& initial = job.spec.initial_population();
  EXPECT_EQ(initial.genome().real().values(0), 2.0);  // the run's best, as without it
  ASSERT_EQ(initial.population_size(), 2);
  // NaN and unevaluated members are left out; the rest best first.
  EXPECT_THAT(first_genes(initial.population(0)), ::testing::ElementsAre(2.0, 1.0));
  EXPECT_THAT(first_genes(initial.population(1)), ::testing::ElementsAre(5.0));
  // The demes start from them (deme d from the run's deme d mod 2, best first, repeated).
  algorithms::IslandModel model(job.spec, job.schema);
  std::vector<std::vector<double>> asked(2);
  for (int i = 0; i < 20; ++i) {
    auto task = model.ask_one();
    ASSERT_TRUE(task.has_value());
    asked.at(task->deme).push_back(task->genome.real().values(0));
  }
  EXPECT_THAT(asked[0], ::testing::ElementsAre(2, 1, 2, 1, 2, 1, 2, 1, 2, 1));
  EXPECT_THAT(asked[1], ::testing::Each(5.0));
  // A job whose population is resolved (a run folder's job.textproto) does not read the run again.
  std::filesystem::remove_all(dir);
  std::string text;
  google::protobuf::TextFormat::PrintToString(job.spec, &text);
  const auto again = load(text);
  EXPECT_EQ(again.spec.initial_population().population_size(), 2);
}

TEST(JobFile, WholePopulationErrorsNameTheFieldAndTheFile) {
  EXPECT_EQ(load_error(seeded_job("initial_population {\n  whole_population: true\n}")),
            "job.textproto:18: initial_population.whole_population: needs from_run (the run "
            "folder whose final population seeds the demes)");
  const auto dir = population_run("evo_population_other", "bench.sphere");
  EXPECT_EQ(load_error(seeded_job("initial_population {\n  from_run: \"" + dir.string() +
                                  "\"\n  whole_population: true\n}")),
            "job.textproto:18: initial_population.from_run: " + (dir / "checkpoint.pb").string() +
                ": a run of bench.sphere, not of this job's bench.rastrigin");
  std::filesystem::remove(dir / "checkpoint.pb");
  EXPECT_EQ(load_error(seeded_job("initial_population {\n  from_run: \"" + dir.string() +
                                  "\"\n  whole_population: true\n}")),
            "job.textproto:18: initial_population.from_run: " + (dir / "checkpoint.pb").string() +
                " does not exist (a whole population is read from the run's checkpoint)");
  std::filesystem::remove_all(dir);
  const auto run = population_run("evo_population_randomise", "bench.rastrigin");
  EXPECT_THAT(load_error(seeded_job("initial_population { from_run: \"" + run.string() +
                                    "\" whole_population: true randomise: \"1\" }")),
              HasSubstr("initial_population.whole_population: a run's whole population is taken "
                        "as it is"));
  std::filesystem::remove_all(run);
}

TEST(JobFile, ASeedGenomeNextToTheJobFileIsFoundFromAnyWorkingDirectory) {
  // examples/cpg/pd_exact_endurance.textproto names "genomes/...": relative to itself.
  const auto dir = std::filesystem::temp_directory_path() /
                   ("evo_job_dir_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir / "genomes");
  {
    std::ofstream out(dir / "genomes" / "seed.textproto");
    out << "real { values: [0.25, 1, -2] }\n";
  }
  {
    std::ofstream out(dir / "job.textproto");
    out << seeded_job("initial_population { genome_file: \"genomes/seed.textproto\" }");
  }
  ASSERT_FALSE(std::filesystem::exists("genomes/seed.textproto"));  // not from the working directory
  const auto job = load_job((dir / "job.textproto").string(), sim::builtin_problems());
  EXPECT_EQ(job.spec.initial_population().genome_file(), (dir / "genomes" / "seed.textproto").string());
  EXPECT_THAT(job.spec.initial_population().genome().real().values(), ::testing::ElementsAre(0.25, 1.0, -2.0));
  // A path found nowhere is named as it was given.
  {
    std::ofstream out(dir / "job.textproto");
    out << seeded_job("initial_population { genome_file: \"genomes/none.textproto\" }");
  }
  EXPECT_THAT([&] { load_job((dir / "job.textproto").string(), sim::builtin_problems()); },
              ::testing::ThrowsMessage<InvalidInput>(
                  ::testing::HasSubstr("initial_population.genome_file: genomes/none.textproto does not exist")));
  std::filesystem::remove_all(dir);
}

TEST(JobFile, MissingSeedFileIsANamedError) {
  EXPECT_EQ(load_error(seeded_job("initial_population {\n  genome_file: \"/nonexistent/g.textproto\"\n}")),
            "job.textproto:18: initial_population.genome_file: /nonexistent/g.textproto does not "
            "exist");
  EXPECT_EQ(load_error(seeded_job("initial_population { from_run: \"/nonexistent/run\" }")),
            "job.textproto:17: initial_population.from_run: '/nonexistent/run' is not a run "
            "folder");
}

TEST(JobFile, ASeedFileMustBeARegularFile) {
  EXPECT_THAT(load_error(seeded_job("initial_population { genome_file: \"/dev/zero\" }")),
              StartsWith("job.textproto:17: initial_population.genome_file: /dev/zero is not a "
                         "genome file (a regular file of at most 16 MiB)"));
}

TEST(JobFile, SeedOfTheWrongShapeIsANamedError) {
  const auto path = write_temp("evo_seed_short.textproto", "real { values: [0.5, -1] }\n");
  EXPECT_THAT(load_error(seeded_job("initial_population { genome_file: \"" + path.string() + "\" }")),
              StartsWith("job.textproto:17: initial_population.genome: the seed does not fit the "
                         "problem's genomes"));
  std::filesystem::remove(path);
}

TEST(JobFile, RandomisedGenesOutsideTheGenomeOrUnknownNamesAreNamedErrors) {
  const std::string genome = "  genome { real { values: [0, 0, 0] } }\n";
  EXPECT_THAT(load_error(seeded_job("initial_population {\n" + genome + "  randomise: \"3\"\n}")),
              HasSubstr("initial_population.randomise_genes: gene 3 is outside the genome"));
  EXPECT_THAT(load_error(seeded_job("initial_population {\n" + genome + "  randomise: \"hip2\"\n}")),
              StartsWith("job.textproto:19: initial_population.randomise: 'hip2' is not a gene "
                         "index, a range a-b or a gene group of bench.rastrigin (it has none)"));
}

TEST(JobFile, CpgBiped14GeneGroupsResolveToTheirGenes) {
  std::string genome = "  genome { real { values: [";
  for (int i = 0; i < 84; ++i) genome += (i ? ", " : "") + std::string("0");
  genome += "] } }\n";
  auto lines = base_lines();
  lines[2] = "  name: \"cpg.biped14\"";
  lines[3] = "  cpg_biped14 { max_time: 1 }";
  lines[15] += "\ninitial_population {\n" + genome +
               "  randomise: \"hip2\"\n  randomise: \"waist2\"\n}";
  const auto job = load(join(lines));
  // hip2: connections 0-3 (presence 0-3, weights 32-35) and feedback w4 (70, 71); waist2:
  // connections 28-31 (28-31, 60-63) and w2 (66, 67).
  EXPECT_THAT(job.spec.initial_population().randomise_genes(),
              ::testing::ElementsAre(0u, 1u, 2u, 3u, 28u, 29u, 30u, 31u, 32u, 33u, 34u, 35u, 60u,
                                     61u, 62u, 63u, 66u, 67u, 70u, 71u));
}

TEST(JobFile, EveryExampleLoads) {
  const char* from_environment = std::getenv("EVO_SOURCE_DIR");
  const std::string source_dir =
      from_environment != nullptr ? from_environment : EVO_SOURCE_DIR_DEFAULT;
  const auto examples = std::filesystem::path(source_dir) / "examples";
  int loaded = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(examples)) {
    if (entry.path().extension() != ".textproto") continue;
    // Genomes are not jobs; plugin and external jobs need their plugin or program
    // (tests/e2e/plugin_e2e_test.cpp, external_e2e_test.cpp).
    const std::string where = entry.path().parent_path().filename().string();
    if (where == "genomes" || entry.path().string().find("/plugins/") != std::string::npos ||
        where == "external") {
      continue;
    }
    SCOPED_TRACE(entry.path().string());
    EXPECT_NO_THROW({
      try {
        std::ifstream in(entry.path());
        std::stringstream text;
        text << in.rdbuf();
        proto::JobSpec spec = parse_job_text(text.str(), entry.path().string());
        if (spec.has_initial_population() && !spec.initial_population().has_genome()) {
          // Phase 2 of a two-phase run seeds from a phase 1 run folder that a test does not
          // have: seed from a genome of the right shape (the lower bounds, or a one-instruction
          // program) instead.
          const proto::GenomeSchema schema =
              sim::builtin_problems().make(spec.problem())->schema();
          auto* initial = spec.mutable_initial_population();
          initial->clear_from_run();
          initial->clear_genome_file();
          if (schema.kind() == proto::GenomeSchema::LGP) {
            // One instruction: the first calculation register = r0 + r0.
            auto* program = initial->mutable_genome()->mutable_lgp()->add_programs();
            for (const std::uint32_t x : {0u, 0u, 1u, schema.lgp().io_registers()}) program->add_code(x);
          } else {
            for (const double lower : schema.lower()) initial->mutable_genome()->mutable_real()->add_values(lower);
          }
          // A whole population: that genome as a one-member population.
          if (initial->whole_population()) *initial->add_population()->add_members() = initial->genome();
          resolve_initial_population(spec, sim::builtin_problems());
          validate_job(spec, sim::builtin_problems());
        } else {
          load_job(entry.path().string(), sim::builtin_problems());
        }
      } catch (const InvalidInput& error) {
        ADD_FAILURE() << error.what();
      }
    });
    ++loaded;
  }
  EXPECT_GE(loaded, 45);
}

// problem.external.working_directory: relative or empty means the job file's folder, made
// absolute; a job given as text without a file resolves against the current directory.
TEST(JobFile, ExternalWorkingDirectoryIsAnchoredAtTheJobFilesFolder) {
  const std::filesystem::path dir = evo::testing::make_temp_dir("evo-jobfile-external");
  std::filesystem::create_directory(dir / "eval");
  const auto job_with = [](const std::string& working_directory) {
    std::vector<std::string> lines = base_lines();
    lines[2] = "  name: \"external\"";
    lines[3] = "  external { command: \"/bin/sh\" " + working_directory +
               " genome { dimension: 3 lower: -1 upper: 1 } }";
    return join(lines);
  };
  for (const auto& [field, expected] :
       std::vector<std::pair<std::string, std::filesystem::path>>{
           {"", dir}, {"working_directory: \"eval\"", dir / "eval"},
           {"working_directory: \"./eval/\"", dir / "eval"},
           {"working_directory: \"" + (dir / "eval").string() + "\"", dir / "eval"}}) {
    std::ofstream(dir / "job.textproto") << job_with(field);
    const auto job = load_job((dir / "job.textproto").string(), sim::builtin_problems());
    EXPECT_EQ(job.spec.problem().external().working_directory(), expected.string()) << field;
  }
  const auto text = load_job_from_text(job_with(""), "<text>", sim::builtin_problems());
  EXPECT_EQ(text.spec.problem().external().working_directory(),
            std::filesystem::current_path().string());
  // A folder that does not exist is named.
  std::ofstream(dir / "job.textproto") << job_with("working_directory: \"missing\"");
  EXPECT_THAT([&] { load_job((dir / "job.textproto").string(), sim::builtin_problems()); },
              ::testing::ThrowsMessage<InvalidInput>(HasSubstr(
                  "problem.external.working_directory: " + (dir / "missing").string() +
                  " is not a folder")));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace evo::coordinator
