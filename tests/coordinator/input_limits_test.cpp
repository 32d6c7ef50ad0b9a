// The bounds of algorithms/input_limits.hpp as a job file, a --set override and a DDS sample
// meet them: each size is refused before anything is built from it, with the file, the line
// where the field is written, the field and the limit in the message.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "algorithms/contracts.hpp"
#include "algorithms/input_limits.hpp"
#include "coordinator/job_file.hpp"
#include "coordinator/job_override.hpp"
#include "coordinator/worker_table.hpp"
#include "proto/evo.pb.h"
#include "sim/problems/builtin.hpp"
#include "tests/invalid_input.hpp"
#include "transport/participant.hpp"
#include "transport/reader.hpp"

namespace evo::coordinator {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;
using test_support::message_of;

// A valid job, one field per line (line numbers in the comments).
std::string job(const std::string& count = "2", const std::string& size = "10",
                const std::string& dimension = "3", const std::string& extra = "") {
  return "name: \"limits\"\n"                                     // 1
         "problem {\n"                                            // 2
         "  name: \"bench.rastrigin\"\n"                          // 3
         "  bench_rastrigin { dimension: " + dimension + " }\n"   // 4
         "}\n"                                                    // 5
         "demes {\n"                                              // 6
         "  count: " + count + "\n"                               // 7
         "  size: " + size + "\n"                                 // 8
         "  engine { steady_state { crossover_probability: 0.9 mutation_probability: 1 } }\n"  // 9
         "  variation { vector { crossover: UNIFORM mutation: GAUSSIAN } }\n"               // 10
         "}\n"                                                    // 11
         "budget { evaluations: 200 }\n"                          // 12
         "seed: 1\n" +                                            // 13
         extra;                                                   // 14..
}

std::string load_error(const std::string& text) {
  return message_of([&] { (void)load_job_from_text(text, "job.textproto", sim::builtin_problems()); });
}

TEST(InputLimits, TheBaseJobIsWithinEveryLimit) {
  EXPECT_EQ(load_error(job()), "(no InvalidInput)");
}

TEST(InputLimits, AHugeDemeSizeIsAFieldErrorOnItsLineNamingTheLimit) {
  EXPECT_EQ(load_error(job("2", "4000000000")),
            "job.textproto:8: demes.size: 4000000000 exceeds the limit of 1000000 individuals "
            "per deme");
}

TEST(InputLimits, TooManyDemesIsAFieldErrorOnItsLineNamingTheLimit) {
  EXPECT_EQ(load_error(job("100000")),
            "job.textproto:7: demes.count: 100000 exceeds the limit of 4096 demes");
}

TEST(InputLimits, TheIndividualsOfAllDemesTogetherAreBounded) {
  // 4000 demes of 1000: each within its own limit, 4 million together.
  EXPECT_EQ(load_error(job("4000", "1000")),
            "job.textproto:8: demes.size: 4000 demes of 1000 are 4000000 individuals, above the "
            "limit of 2000000 (demes.count x demes.size)");
  EXPECT_EQ(load_error(job("2000", "1000")), "(no InvalidInput)");
}

TEST(InputLimits, TheGenomeValuesOfThePopulationAreBounded) {
  // 100 000 genes (the dimension's own bound) in 4 x 1000 individuals: 4 x 10^8 values.
  EXPECT_EQ(load_error(job("4", "1000", "100000")),
            "job.textproto:8: demes.size: 4000 individuals of up to 100000 genome values each "
            "are 400000000 values, above the limit of 100000000 (demes.count x demes.size x "
            "genome values)");
}

TEST(InputLimits, AJobFileAboveTheLimitIsRefusedBeforeItIsParsed) {
  // Not a job at all: parsing it would give a syntax error, the size check comes first.
  const std::string text(static_cast<std::size_t>(limits::kMaxJobFileBytes) + 1, '{');
  EXPECT_EQ(load_error(text), "job.textproto: the job file has 4194305 bytes, above the limit of "
                              "4194304 (4 MiB) for a job file");
  const std::filesystem::path path = std::filesystem::temp_directory_path() /
                                     ("evo-limits-" + std::to_string(::getpid()) + ".textproto");
  std::ofstream(path) << text;
  EXPECT_EQ(message_of([&] { (void)load_job(path.string(), sim::builtin_problems()); }),
            path.string() + ": the job file has 4194305 bytes, above the limit of 4194304 (4 MiB) "
                            "for a job file");
  std::filesystem::remove(path);
}

TEST(InputLimits, AFolderIsNotAJobFile) {
  const std::string folder = std::filesystem::temp_directory_path().string();
  EXPECT_EQ(message_of([&] { (void)load_job(folder, sim::builtin_problems()); }),
            folder + ": is a folder, not a job file");
}

TEST(InputLimits, ARandomisedGeneRangeBeyondTheGenomeIsRefusedBeforeItIsListed) {
  const std::string seeded = job("2", "10", "3",
                                 "initial_population {\n"                            // 14
                                 "  genome { real { values: [0, 0, 0] } }\n"         // 15
                                 "  randomise: \"0-999999999\"\n"                    // 16
                                 "}\n");
  EXPECT_EQ(load_error(seeded),
            "job.textproto:16: initial_population.randomise: '0-999999999': gene 999999999 is "
            "beyond the 3 genes of bench.rastrigin's genomes (indices 0 to 2)");
}

TEST(InputLimits, TheReuseCapacityIsBounded) {
  const std::string error =
      load_error(job("2", "10", "3", "dispatch { reuse_identical: true reuse_capacity: 4000000000 }\n"));
  EXPECT_EQ(error, "job.textproto:14: dispatch.reuse_capacity: 4000000000 exceeds the limit of "
                   "16777216 remembered genomes");
}

TEST(InputLimits, TheUntypedParameterMapsAreBounded) {
  std::string text = job();
  std::string params;
  for (int i = 0; i <= 1024; ++i) params += "  params { key: \"p" + std::to_string(i) + "\" value: 1 }\n";
  const std::string typed = "  bench_rastrigin { dimension: 3 }\n";
  text.replace(text.find(typed), typed.size(), typed + params);
  EXPECT_THAT(load_error(text),
              HasSubstr("problem.params: 1025 entries in params and options, above the limit of 1024"));
}

TEST(InputLimits, ASetOverrideIsBoundedByTheSameLimits) {
  LoadedJob loaded = load_job_from_text(job(), "job.textproto", sim::builtin_problems());
  set_job_field(loaded.spec, "demes.size", "4000000000");  // a valid uint32: bounded on validation
  EXPECT_EQ(message_of([&] { (void)validate_job(loaded.spec, sim::builtin_problems()); }),
            "demes.size: 4000000000 exceeds the limit of 1000000 individuals per deme");
  const std::string long_value(limits::kMaxSetArgumentBytes, '1');
  proto::JobSpec spec = loaded.spec;
  EXPECT_THAT(message_of([&] { set_job_field(spec, "seed", long_value); }),
              HasSubstr("seed: 65540 bytes of path and value, above the limit of 65536"));
}

TEST(InputLimits, GenomeValuesOfEachRepresentationAreItsLargestGenome) {
  proto::GenomeSchema vector;
  for (int i = 0; i < 5; ++i) vector.add_lower(0.0);
  EXPECT_EQ(genome_values_bound(vector), 5u);
  proto::GenomeSchema lgp;
  lgp.set_kind(proto::GenomeSchema::LGP);
  EXPECT_EQ(genome_values_bound(lgp), 256u * 4u);  // one program of the default 256
  lgp.mutable_lgp()->set_programs(16);
  lgp.mutable_lgp()->set_max_length(65536);
  EXPECT_EQ(genome_values_bound(lgp), limits::kMaxGenomeValues);  // the largest allowed
  proto::GenomeSchema gait;
  gait.set_kind(proto::GenomeSchema::GAIT);
  gait.mutable_gait()->set_servos(17);
  EXPECT_EQ(genome_values_bound(gait), 10u * 18u);  // 10 states of 17 angles and a ramp
  proto::GenomeSchema utility;
  utility.set_kind(proto::GenomeSchema::UTILITY);
  utility.mutable_utility()->add_variables(2);
  utility.mutable_utility()->set_degree(2);
  EXPECT_EQ(genome_values_bound(utility), 6u * 3u);  // C(4, 2) terms of 1 + 2 values
}

TEST(InputLimits, WorkerNamesAreTheNamesACoordinatorServes) {
  EXPECT_TRUE(is_valid_worker_name("lab.pc-2_w1"));
  EXPECT_TRUE(is_valid_worker_name(std::string(limits::kMaxWorkerNameLength, 'w')));
  EXPECT_FALSE(is_valid_worker_name(std::string(limits::kMaxWorkerNameLength + 1, 'w')));
  EXPECT_FALSE(is_valid_worker_name(""));
  EXPECT_FALSE(is_valid_worker_name("bad name!"));
  EXPECT_TRUE(WorkerTable::usable("lab.pc-2_w1", 8));
  EXPECT_FALSE(WorkerTable::usable("bad name!", 8));
}

TEST(InputLimits, ASampleAboveTheMessageLimitIsNotParsed) {
  // A valid EvalTask padded past the limit with an unknown field: parseable, but too big.
  proto::EvalTask task;
  task.set_job("j");
  task.set_task_id(3);
  std::string body = task.SerializeAsString();
  transport::Sample sample;
  sample.body = body;
  ASSERT_TRUE(transport::decode<proto::EvalTask>(sample).has_value());
  body += std::string("\xfa\x3e", 2);  // field 999, length-delimited
  std::string padding(limits::kMaxMessageBytes, 'x');
  std::uint64_t length = padding.size();
  while (length >= 0x80) {
    body += static_cast<char>((length & 0x7f) | 0x80);
    length >>= 7;
  }
  body += static_cast<char>(length);
  body += padding;
  sample.body = body;
  EXPECT_EQ(transport::decode<proto::EvalTask>(sample), std::nullopt);
}

TEST(InputLimits, AGenomeAnnouncedLargerThanItsSampleFailsToParse) {
  // An EvalTask whose genome claims 8 GB of packed doubles (10^9 genes) in a 20-byte body.
  std::string body = "\x22";                        // field 4 (genome), length-delimited
  std::string genome = "\x0a";                      // Genome.real
  std::string real = "\x0a";                        // RealVector.values, packed
  std::uint64_t claimed = 8'000'000'000ull;
  std::string varint;
  while (claimed >= 0x80) {
    varint += static_cast<char>((claimed & 0x7f) | 0x80);
    claimed >>= 7;
  }
  varint += static_cast<char>(claimed);
  real += varint + std::string(8, '\0');
  genome += static_cast<char>(real.size()) + real;
  body += static_cast<char>(genome.size()) + genome;
  transport::Sample sample;
  sample.body = body;
  EXPECT_EQ(transport::decode<proto::EvalTask>(sample), std::nullopt);
}

TEST(InputLimits, TheLoopbackConfigurationCapsSamplesAtTheSampleLimit) {
  EXPECT_THAT(std::string(transport::kLoopbackConfig),
              HasSubstr("<MaxSampleSize>" + std::to_string(limits::kMaxSampleBytes) +
                        " B</MaxSampleSize>"));
}

}  // namespace
}  // namespace evo::coordinator
