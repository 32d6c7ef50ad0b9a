#include "coordinator/run_folder.hpp"

#include "coordinator/checkpoint_file.hpp"

#include <gmock/gmock.h>
#include <google/protobuf/text_format.h>
#include <gtest/gtest.h>

#include "tests/support/harness.hpp"

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "algorithms/island_model.hpp"
#include "proto/checkpoint.pb.h"
#include "proto/evo.pb.h"

namespace evo::coordinator {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

constexpr char kStatsHeader[] =
    "evaluations,deme,best,mean,std,diversity,size,invalid,barrier_waits,migrations_in,"
    "migrations_out\n";
constexpr char kMigrationsHeader[] = "sequence,evaluations,from_deme,to_deme,count,best_fitness\n";
constexpr double kMinusInf = -std::numeric_limits<double>::infinity();

std::string read_file(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

void write_file(const fs::path& file, const std::string& bytes) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out << bytes;
}

std::vector<std::string> split(const std::string& text, char separator) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream in(text);
  while (std::getline(in, part, separator)) parts.push_back(part);
  return parts;
}

proto::DemeStats make_deme(std::uint32_t deme, double best, double mean, double std_dev,
                           double diversity) {
  proto::DemeStats stats;
  stats.set_deme(deme);
  stats.set_evaluations(50 + deme);
  stats.set_best(best);
  stats.set_mean(mean);
  stats.set_std(std_dev);
  stats.set_diversity(diversity);
  stats.set_size(20);
  stats.set_invalid(3 + deme);
  stats.set_barrier_waits(4);
  stats.set_migrations_in(5);
  stats.set_migrations_out(6);
  return stats;
}

algorithms::MigrationRecord make_migration(std::uint64_t evaluations) {
  return algorithms::MigrationRecord{1, 2, 3, 0.5, evaluations};
}

class RunFolderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::make_temp_dir("evo-run-folder");
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }

  fs::path dir_;
};

TEST(RunFolder, FormatDoubleRoundTripsExactlyAndSpellsNonFiniteValues) {
  for (const double value : {0.1, 1.0 / 3.0, -1.5, 1e-300, 4.9406564584124654e-324,
                             std::numeric_limits<double>::max(), -0.0, 123456789.125}) {
    for (const bool json : {false, true}) {
      const std::string text = format_double(value, json);
      EXPECT_EQ(std::strtod(text.c_str(), nullptr), value) << text;
    }
  }
  EXPECT_EQ(format_double(0.1, false), "0.10000000000000001");
  EXPECT_EQ(format_double(kMinusInf, false), "-inf");
  EXPECT_EQ(format_double(-kMinusInf, false), "inf");
  EXPECT_EQ(format_double(std::numeric_limits<double>::quiet_NaN(), false), "nan");
  EXPECT_EQ(format_double(kMinusInf, true), "null");
  EXPECT_EQ(format_double(-kMinusInf, true), "null");
  EXPECT_EQ(format_double(std::numeric_limits<double>::quiet_NaN(), true), "null");
}

TEST_F(RunFolderTest, OpeningCreatesTheFilesWithTheirHeaders) {
  const fs::path run = dir_ / "nested" / "run";
  { RunFolder folder(run, nullptr); }
  EXPECT_EQ(read_file(run / "stats.csv"), kStatsHeader);
  EXPECT_EQ(read_file(run / "migrations.csv"), kMigrationsHeader);
  EXPECT_TRUE(fs::exists(run / "stats.jsonl"));
  EXPECT_EQ(fs::file_size(run / "stats.jsonl"), 0u);
  EXPECT_TRUE(fs::exists(run / "progress.jsonl"));
  EXPECT_EQ(fs::file_size(run / "progress.jsonl"), 0u);
  EXPECT_FALSE(fs::exists(run / "checkpoint.pb"));
}

TEST_F(RunFolderTest, OpeningWithoutACheckpointStartsTheFilesAfresh) {
  {
    RunFolder folder(dir_, nullptr);
    folder.append_stats(10, {make_deme(0, 1.0, 1.0, 0.0, 0.0)});
    folder.append_migration(0, make_migration(10));
    folder.append_progress("{\"evaluations\":10}");
  }
  { RunFolder folder(dir_, nullptr); }
  EXPECT_EQ(read_file(dir_ / "stats.csv"), kStatsHeader);
  EXPECT_EQ(read_file(dir_ / "migrations.csv"), kMigrationsHeader);
  EXPECT_EQ(read_file(dir_ / "stats.jsonl"), "");
  EXPECT_EQ(read_file(dir_ / "progress.jsonl"), "");
}

TEST_F(RunFolderTest, AppendStatsWritesOneCsvRowPerDemeAndOneJsonLine) {
  const std::vector<proto::DemeStats> demes = {make_deme(0, 0.1, 1.0 / 3.0, 2.5, 1e-300),
                                               make_deme(1, kMinusInf, -1.5, 0.0, 123456789.125)};
  {
    RunFolder folder(dir_, nullptr);
    folder.append_stats(100, demes);
  }

  const std::vector<std::string> lines = split(read_file(dir_ / "stats.csv"), '\n');
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[1], "100,0,0.10000000000000001,0.33333333333333331,2.5,1e-300,20,3,4,5,6");
  EXPECT_EQ(lines[2], "100,1,-inf,-1.5,0,123456789.125,20,4,4,5,6");
  // Every finite number reads back as the very double that was written.
  for (std::size_t row = 0; row < demes.size(); ++row) {
    const std::vector<std::string> cells = split(lines[row + 1], ',');
    ASSERT_EQ(cells.size(), 11u);
    EXPECT_EQ(std::strtod(cells[2].c_str(), nullptr), demes[row].best());
    EXPECT_EQ(std::strtod(cells[3].c_str(), nullptr), demes[row].mean());
    EXPECT_EQ(std::strtod(cells[4].c_str(), nullptr), demes[row].std());
    EXPECT_EQ(std::strtod(cells[5].c_str(), nullptr), demes[row].diversity());
  }

  EXPECT_EQ(read_file(dir_ / "stats.jsonl"),
            "{\"evaluations\":100,\"demes\":["
            "{\"deme\":0,\"evaluations\":50,\"best\":0.10000000000000001,"
            "\"mean\":0.33333333333333331,\"std\":2.5,\"diversity\":1e-300,"
            "\"size\":20,\"invalid\":3,\"barrier_waits\":4,\"migrations_in\":5,\"migrations_out\":6},"
            "{\"deme\":1,\"evaluations\":51,\"best\":null,\"mean\":-1.5,\"std\":0,"
            "\"diversity\":123456789.125,\"size\":20,\"invalid\":4,\"barrier_waits\":4,\"migrations_in\":5,"
            "\"migrations_out\":6}]}\n");
}

TEST_F(RunFolderTest, AppendMigrationWritesOneRow) {
  {
    RunFolder folder(dir_, nullptr);
    folder.append_migration(7, algorithms::MigrationRecord{2, 3, 4, kMinusInf, 900});
    folder.append_migration(8, algorithms::MigrationRecord{3, 0, 1, 0.1, 950});
  }
  EXPECT_EQ(read_file(dir_ / "migrations.csv"),
            std::string(kMigrationsHeader) + "7,900,2,3,4,-inf\n8,950,3,0,1,0.10000000000000001\n");
}

TEST_F(RunFolderTest, WriteCheckpointIsAtomicAndRecordsTheFileSizes) {
  proto::Checkpoint written;
  {
    RunFolder folder(dir_, nullptr);
    folder.append_stats(10, {make_deme(0, 1.0, 0.5, 0.25, 0.125)});
    folder.append_migration(0, make_migration(10));
    proto::Checkpoint checkpoint;
    checkpoint.set_evaluations(1234);
    checkpoint.set_resumes(2);
    checkpoint.mutable_spec()->set_name("job-a");
    folder.write_checkpoint(checkpoint);

    // Checked while the folder is still open: the sizes must already be on disk.
    EXPECT_FALSE(fs::exists(dir_ / "checkpoint.pb.tmp"));
    const std::optional<proto::Checkpoint> read = RunFolder::read_checkpoint(dir_);
    ASSERT_TRUE(read.has_value());
    written = *read;
    EXPECT_EQ(written.evaluations(), 1234u);
    EXPECT_EQ(written.resumes(), 2u);
    EXPECT_EQ(written.spec().name(), "job-a");
    EXPECT_EQ(written.stats_csv_bytes(), fs::file_size(dir_ / "stats.csv"));
    EXPECT_EQ(written.stats_jsonl_bytes(), fs::file_size(dir_ / "stats.jsonl"));
    EXPECT_EQ(written.migrations_csv_bytes(), fs::file_size(dir_ / "migrations.csv"));
    EXPECT_GT(written.stats_csv_bytes(), sizeof kStatsHeader - 1);
    EXPECT_GT(written.stats_jsonl_bytes(), 0u);

    // A second checkpoint replaces the first.
    checkpoint.set_evaluations(2000);
    folder.write_checkpoint(checkpoint);
    EXPECT_EQ(RunFolder::read_checkpoint(dir_)->evaluations(), 2000u);
  }
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir_)) {
    names.push_back(entry.path().filename().string());
  }
  EXPECT_THAT(names, ::testing::Not(::testing::Contains(HasSubstr(".tmp"))));
}

TEST_F(RunFolderTest, ResumeCutsTheAppendOnlyFilesBackToTheCheckpoint) {
  std::string stats_csv;
  std::string stats_jsonl;
  std::string migrations_csv;
  {
    RunFolder folder(dir_, nullptr);
    folder.append_stats(10, {make_deme(0, 1.0, 0.5, 0.25, 0.125)});
    folder.append_migration(0, make_migration(10));
    folder.append_progress("{\"evaluations\":10}");
    proto::Checkpoint checkpoint;
    checkpoint.mutable_spec()->set_name("resume-test");
    folder.write_checkpoint(checkpoint);
    stats_csv = read_file(dir_ / "stats.csv");
    stats_jsonl = read_file(dir_ / "stats.jsonl");
    migrations_csv = read_file(dir_ / "migrations.csv");
    // Work after the checkpoint that a crash makes the resumed run redo.
    folder.append_stats(20, {make_deme(0, 2.0, 0.5, 0.25, 0.125)});
    folder.append_migration(1, make_migration(20));
    folder.append_progress("{\"evaluations\":20}");
  }
  ASSERT_GT(fs::file_size(dir_ / "stats.csv"), stats_csv.size());
  const std::optional<proto::Checkpoint> checkpoint = RunFolder::read_checkpoint(dir_);
  ASSERT_TRUE(checkpoint.has_value());

  {
    RunFolder folder(dir_, &*checkpoint);
    EXPECT_EQ(read_file(dir_ / "stats.csv"), stats_csv);
    EXPECT_EQ(read_file(dir_ / "stats.jsonl"), stats_jsonl);
    EXPECT_EQ(read_file(dir_ / "migrations.csv"), migrations_csv);
    // The progress log of the dead run is kept.
    EXPECT_EQ(read_file(dir_ / "progress.jsonl"), "{\"evaluations\":10}\n{\"evaluations\":20}\n");
    // Sizes recorded right after a resume are the truncated sizes.
    proto::Checkpoint sizes;
    folder.record_sizes(sizes);
    EXPECT_EQ(sizes.stats_csv_bytes(), stats_csv.size());
    EXPECT_EQ(sizes.stats_jsonl_bytes(), stats_jsonl.size());
    EXPECT_EQ(sizes.migrations_csv_bytes(), migrations_csv.size());

    folder.append_stats(20, {make_deme(0, 3.0, 0.5, 0.25, 0.125)});
    folder.append_migration(1, make_migration(21));
    folder.append_progress("{\"evaluations\":21}");
  }
  // New rows follow the checkpointed bytes, with no second header.
  EXPECT_EQ(read_file(dir_ / "stats.csv"), stats_csv + "20,0,3,0.5,0.25,0.125,20,3,4,5,6\n");
  EXPECT_EQ(read_file(dir_ / "migrations.csv"), migrations_csv + "1,21,1,2,3,0.5\n");
  const std::string jsonl = read_file(dir_ / "stats.jsonl");
  ASSERT_EQ(jsonl.compare(0, stats_jsonl.size(), stats_jsonl), 0);
  EXPECT_EQ(split(jsonl.substr(stats_jsonl.size()), '\n').size(), 1u);
  EXPECT_THAT(jsonl.substr(stats_jsonl.size()), HasSubstr("\"evaluations\":20,\"demes\""));
  EXPECT_EQ(read_file(dir_ / "progress.jsonl"),
            "{\"evaluations\":10}\n{\"evaluations\":20}\n{\"evaluations\":21}\n");
}

TEST_F(RunFolderTest, ResumeWithAMissingStatsFileThrowsNamingIt) {
  proto::Checkpoint checkpoint;
  checkpoint.set_stats_csv_bytes(10);
  try {
    RunFolder folder(dir_, &checkpoint);
    FAIL() << "resume into an empty folder did not throw";
  } catch (const std::runtime_error& error) {
    EXPECT_EQ(std::string(error.what()),
              "resume: " + (dir_ / "stats.csv").string() + " is missing");
  }
}

TEST_F(RunFolderTest, LastRecordedEvaluationsIsTheMaximumAndSurvivesATornLine) {
  EXPECT_EQ(RunFolder::last_recorded_evaluations(dir_), 0u);  // no progress.jsonl
  write_file(dir_ / "progress.jsonl",
             "{\"wall\":1.5,\"evaluations\":100,\"eta\":3}\n"
             "{\"wall\":2.5,\"evaluations\":300,\"eta\":2}\n"
             "{\"note\":\"no count here\"}\n"
             "{\"wall\":3.5,\"evaluations\":200,\"eta\":1}\n"
             "{\"wall\":4.5,\"evaluations\":");
  EXPECT_EQ(RunFolder::last_recorded_evaluations(dir_), 300u);
}

TEST_F(RunFolderTest, LastRecordedEvaluationsReadsWhatAppendProgressWrote) {
  {
    RunFolder folder(dir_, nullptr);
    folder.append_progress("{\"evaluations\":40,\"workers\":2}");
    folder.append_progress("{\"evaluations\":80,\"workers\":2}");
    // Flushed per line: readable while the run is still going.
    EXPECT_EQ(RunFolder::last_recorded_evaluations(dir_), 80u);
  }
}

TEST_F(RunFolderTest, ReadCheckpointOfGarbageThrowsNamingTheFileAndTheCheck) {
  write_file(dir_ / "checkpoint.pb", "this is not a checkpoint, though it is long enough");
  try {
    RunFolder::read_checkpoint(dir_);
    FAIL() << "garbage parsed as a checkpoint";
  } catch (const CorruptCheckpoint& error) {
    EXPECT_EQ(std::string(error.what()),
              (dir_ / "checkpoint.pb").string() +
                  ": not an evo checkpoint (its first bytes are not the checkpoint header); and "
                  "there is no previous generation (checkpoint.previous.pb) to fall back to");
  }
}

TEST_F(RunFolderTest, ReadCheckpointOfAnEmptyFileThrows) {
  write_file(dir_ / "checkpoint.pb", "");  // parses as an empty message: still corrupt
  EXPECT_THROW(RunFolder::read_checkpoint(dir_), std::runtime_error);
}

TEST_F(RunFolderTest, ReadCheckpointOfAFolderWithoutOneIsNullopt) {
  EXPECT_EQ(RunFolder::read_checkpoint(dir_), std::nullopt);
  EXPECT_EQ(RunFolder::read_checkpoint(dir_ / "does-not-exist"), std::nullopt);
}

TEST_F(RunFolderTest, WriteJobAndBestLeaveReadableTextProtos) {
  proto::JobSpec spec;
  spec.set_name("job-b");
  spec.set_seed(42);
  proto::BestIndividual best;
  best.set_job("job-b");
  best.set_fitness(0.1);
  {
    RunFolder folder(dir_, nullptr);
    folder.write_job(spec);
    folder.write_best(best);
    folder.write_summary("{\"done\":true}");
  }
  proto::JobSpec spec_back;
  ASSERT_TRUE(
      google::protobuf::TextFormat::ParseFromString(read_file(dir_ / "job.textproto"), &spec_back));
  EXPECT_EQ(spec_back.name(), "job-b");
  EXPECT_EQ(spec_back.seed(), 42u);
  proto::BestIndividual best_back;
  ASSERT_TRUE(google::protobuf::TextFormat::ParseFromString(read_file(dir_ / "best.textproto"),
                                                            &best_back));
  EXPECT_EQ(best_back.fitness(), 0.1);
  EXPECT_EQ(read_file(dir_ / "summary.json"), "{\"done\":true}");
  EXPECT_FALSE(fs::exists(dir_ / "job.textproto.tmp"));
  EXPECT_FALSE(fs::exists(dir_ / "best.textproto.tmp"));
}

}  // namespace
}  // namespace evo::coordinator
