// The checkpoint file format: every damaged variant of a real checkpoint (each byte flipped,
// each length cut) is refused naming the check that failed; a run folder keeps two
// generations and falls back to the older one.
#include "coordinator/checkpoint_file.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <utility>

#include "algorithms/island_model.hpp"
#include "coordinator/job_file.hpp"
#include "coordinator/run_folder.hpp"
#include "sim/problems/builtin.hpp"
#include "tests/support/harness.hpp"

namespace evo::coordinator {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

// A checkpoint of a real model: the quickstart ring after 300 evaluations.
proto::Checkpoint real_checkpoint() {
  const LoadedJob job = load_job((testing::source_dir() / "examples/quickstart/rastrigin_ring.textproto").string(),
                                 sim::builtin_problems());
  const auto problem = sim::builtin_problems().make(job.spec.problem());
  algorithms::IslandModel model(job.spec, problem->schema());
  for (int i = 0; i < 300; ++i) {
    auto task = model.ask_one();
    if (!task) break;
    model.tell(task->id, problem->evaluate(task->genome, task->id).fitness);
  }
  proto::Checkpoint checkpoint;
  *checkpoint.mutable_spec() = job.spec;
  *checkpoint.mutable_model() = model.snapshot();
  checkpoint.set_evaluations(model.evaluations());
  checkpoint.set_stats_csv_bytes(1234);
  return checkpoint;
}

std::string refusal(const std::string& bytes) {
  try {
    (void)decode_checkpoint(bytes, "ck");
  } catch (const CorruptCheckpoint& error) {
    return error.what();
  }
  return "";
}

// Rewrites the header's own checksum after a field of it was changed on purpose.
void reseal(std::string& bytes) {
  const std::uint32_t crc = crc32c(std::string_view(bytes).substr(0, 32));
  for (int i = 0; i < 4; ++i) bytes[32 + i] = static_cast<char>((crc >> (8 * i)) & 0xff);
}

TEST(CheckpointFile, Crc32cOfTheCheckStringIsTheStandardValue) {
  EXPECT_EQ(crc32c("123456789"), 0xE3069283u);
  EXPECT_EQ(crc32c(""), 0u);
}

TEST(CheckpointFile, AnEncodedCheckpointDecodesToTheSameMessage) {
  const proto::Checkpoint checkpoint = real_checkpoint();
  const std::string bytes = encode_checkpoint(checkpoint);
  ASSERT_EQ(bytes.size(), kCheckpointHeaderBytes + checkpoint.ByteSizeLong());
  EXPECT_EQ(bytes.substr(0, 8), "EVOCKPT\n");
  EXPECT_EQ(decode_checkpoint(bytes, "ck").SerializeAsString(), checkpoint.SerializeAsString());
}

TEST(CheckpointFile, EveryFlippedByteIsRefused) {
  const std::string good = encode_checkpoint(real_checkpoint());
  ASSERT_GT(good.size(), 2000u);
  int refused = 0;
  for (std::size_t offset = 0; offset < good.size(); ++offset) {
    for (const unsigned char mask : {0x01, 0x80, 0xff}) {
      std::string bytes = good;
      bytes[offset] = static_cast<char>(bytes[offset] ^ mask);
      const std::string why = refusal(bytes);
      ASSERT_THAT(why, StartsWith("ck: ")) << "byte " << offset << " ^ " << int(mask) << " was accepted";
      ++refused;
    }
  }
  EXPECT_EQ(refused, static_cast<int>(3 * good.size()));
  // Where the damage is decides the check that names it.
  std::string body = good;
  body[good.size() / 2] ^= 0x10;
  EXPECT_THAT(refusal(body), HasSubstr("body checksum mismatch (CRC32C stored"));
  std::string header = good;
  header[20] ^= 0x10;
  EXPECT_THAT(refusal(header), HasSubstr("header checksum mismatch"));
  std::string magic = good;
  magic[0] = 'X';
  EXPECT_THAT(refusal(magic), HasSubstr("not an evo checkpoint"));
}

TEST(CheckpointFile, EveryCutIsRefused) {
  const std::string good = encode_checkpoint(real_checkpoint());
  for (std::size_t length = 0; length < good.size(); ++length) {
    ASSERT_THAT(refusal(good.substr(0, length)), HasSubstr("cut short")) << "cut at " << length;
  }
  EXPECT_THAT(refusal(good + "x"), HasSubstr("longer than the"));
  // A body made of whole leading fields (spec and model only) under a resealed header.
  const proto::Checkpoint full = real_checkpoint();
  proto::Checkpoint part;
  *part.mutable_spec() = full.spec();
  *part.mutable_model() = full.model();
  std::string cut = encode_checkpoint(full).substr(0, kCheckpointHeaderBytes) + part.SerializeAsString();
  EXPECT_THAT(refusal(cut), HasSubstr("cut short: the body is"));
}

TEST(CheckpointFile, AnotherFormatVersionOrABodyOfAnotherJobIsRefused) {
  const proto::Checkpoint checkpoint = real_checkpoint();
  std::string version = encode_checkpoint(checkpoint);
  version[8] = 2;
  reseal(version);
  EXPECT_EQ(refusal(version), "ck: format version 2, and this evo reads version 1");

  std::string other = encode_checkpoint(checkpoint);
  other[24] ^= 0x01;  // the job hash
  reseal(other);
  EXPECT_THAT(refusal(other), HasSubstr("job hash mismatch"));
}

TEST(CheckpointFile, TheJobHashIgnoresTheEvaluationBudgetOnly) {
  const proto::JobSpec spec = real_checkpoint().spec();
  proto::JobSpec raised = spec;
  raised.mutable_budget()->set_evaluations(spec.budget().evaluations() * 2);
  EXPECT_EQ(checkpoint_job_hash(spec), checkpoint_job_hash(raised));
  proto::JobSpec reseeded = spec;
  reseeded.set_seed(spec.seed() + 1);
  EXPECT_NE(checkpoint_job_hash(spec), checkpoint_job_hash(reseeded));
}

class CheckpointGenerations : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = testing::make_temp_dir("evo-checkpoint-generations"); }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  // Writes two checkpoints through a RunFolder, the second 100 evaluations after the first.
  std::pair<proto::Checkpoint, proto::Checkpoint> write_two_generations() {
    proto::Checkpoint first = real_checkpoint();
    proto::Checkpoint second = first;
    second.set_evaluations(first.evaluations() + 100);
    RunFolder folder(dir_, nullptr);
    folder.write_checkpoint(first);
    after_first_ = !std::filesystem::exists(dir_ / kPreviousCheckpointFile);
    folder.write_checkpoint(second);
    return {first, second};
  }
  void damage(const char* name) {
    std::fstream f(dir_ / name, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(100);
    f.put('\x5a');
  }
  std::filesystem::path dir_;
  bool after_first_{false};  // no previous generation after the first checkpoint
};

TEST_F(CheckpointGenerations, TheReplacedCheckpointBecomesThePreviousGeneration) {
  const auto [first, second] = write_two_generations();
  EXPECT_TRUE(after_first_);
  EXPECT_EQ(read_checkpoint_file(dir_ / kCheckpointFile)->evaluations(), second.evaluations());
  EXPECT_EQ(read_checkpoint_file(dir_ / kPreviousCheckpointFile)->evaluations(), first.evaluations());
  const auto good = read_good_checkpoint(dir_);
  ASSERT_TRUE(good.has_value());
  EXPECT_EQ(good->file, dir_ / kCheckpointFile);
  EXPECT_EQ(good->newer_refused, "");
  EXPECT_FALSE(std::filesystem::exists(dir_ / "checkpoint.pb.tmp"));
}

TEST_F(CheckpointGenerations, ADamagedNewestFallsBackToThePreviousNamingWhy) {
  const auto [first, second] = write_two_generations();
  damage(kCheckpointFile);
  const auto good = read_good_checkpoint(dir_);
  ASSERT_TRUE(good.has_value());
  EXPECT_EQ(good->file, dir_ / kPreviousCheckpointFile);
  EXPECT_EQ(good->checkpoint.evaluations(), first.evaluations());
  EXPECT_THAT(good->newer_refused, StartsWith((dir_ / kCheckpointFile).string() + ": body checksum mismatch"));

  // A missing newest falls back too (a crash between the two renames of a write).
  std::filesystem::remove(dir_ / kCheckpointFile);
  EXPECT_EQ(read_good_checkpoint(dir_)->newer_refused, (dir_ / kCheckpointFile).string() + " is missing");

  // Both damaged: refused, naming both.
  std::ofstream(dir_ / kCheckpointFile, std::ios::binary) << encode_checkpoint(second).substr(0, 50);
  damage(kPreviousCheckpointFile);
  try {
    (void)read_good_checkpoint(dir_);
    FAIL() << "two damaged generations were accepted";
  } catch (const CorruptCheckpoint& error) {
    EXPECT_THAT(error.what(), HasSubstr((dir_ / kCheckpointFile).string() + ": cut short: the body is 14 of"));
    EXPECT_THAT(error.what(), HasSubstr("; and the previous generation, " +
                                        (dir_ / kPreviousCheckpointFile).string() + ": body checksum mismatch"));
  }
  EXPECT_TRUE(has_checkpoint(dir_));
}

TEST_F(CheckpointGenerations, AFolderWithoutEitherFileHasNoCheckpoint) {
  EXPECT_FALSE(has_checkpoint(dir_));
  EXPECT_EQ(read_good_checkpoint(dir_), std::nullopt);
}

}  // namespace
}  // namespace evo::coordinator
