// Fault tests of checkpoints, with real `evo run` processes over DDS: a damaged checkpoint.pb
// (a byte flipped at many offsets, the file cut at each of its protobuf field boundaries) is
// never resumed silently: the resume falls back to checkpoint.previous.pb, says so, and ends
// with exactly the run an undamaged resume gives; with both generations damaged, --resume,
// --restartable and a plain run exit 2 naming what failed and change nothing. A resume of a
// finished run writes no row a second time.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <google/protobuf/io/coded_stream.h>
#include <google/protobuf/wire_format_lite.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "coordinator/checkpoint_file.hpp"
#include "tests/support/harness.hpp"

namespace evo::testing {
namespace {

namespace fs = std::filesystem;
using std::chrono::milliseconds;
using ::testing::HasSubstr;

constexpr std::uint64_t kBudget = 20000;

std::string job_text(const std::string& name) {
  return "name: \"" + name + "\"\nproblem { name: \"bench.sinc\" }\n"
         "demes { count: 2 size: 20 engine { steady_state { crossover_probability: 0.9 mutation_probability: 1 } } }\n"
         "migration { topology: RING interval: 400 count: 2 }\n"
         "checkpoint { every_evaluations: 1000 }\n"
         "budget { evaluations: " + std::to_string(kBudget) + " }\nseed: 11\n";
}

std::map<std::string, std::string> snapshot(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (entry.is_regular_file()) files[fs::relative(entry.path(), dir).string()] = read_file(entry.path());
  }
  return files;
}

void write_bytes(const fs::path& file, const std::string& bytes) {
  std::ofstream(file, std::ios::binary | std::ios::trunc) << bytes;
}

// Offsets in the checkpoint body where a top-level field of proto::Checkpoint ends.
std::vector<std::size_t> field_boundaries(const std::string& body) {
  std::vector<std::size_t> ends;
  google::protobuf::io::CodedInputStream in(reinterpret_cast<const std::uint8_t*>(body.data()),
                                            static_cast<int>(body.size()));
  while (const std::uint32_t tag = in.ReadTag()) {
    if (!google::protobuf::internal::WireFormatLite::SkipField(&in, tag)) break;
    ends.push_back(static_cast<std::size_t>(in.CurrentPosition()));
  }
  return ends;
}

// The (evaluations, deme) keys of stats.csv, in file order.
std::vector<std::pair<std::uint64_t, int>> stats_points(const fs::path& run_dir) {
  std::vector<std::pair<std::uint64_t, int>> points;
  for (const auto& row : read_csv(run_dir / "stats.csv")) {
    points.emplace_back(std::stoull(row.at("evaluations")), std::stoi(row.at("deme")));
  }
  return points;
}

class DamagedCheckpoints : public ::testing::Test {
 protected:
  DamagedCheckpoints() : env_("checkpoint-faults") {}

  // An interrupted run with two checkpoint generations, as SIGTERM leaves it.
  void SetUp() override {
    job_ = env_.write_file("job.textproto", job_text("ck-faults"));
    pristine_ = env_.dir() / "pristine";
    Process run(env_.dir(), "first", {"run", job_.string(), "--workers", "1", "--run-dir", pristine_.string()});
    ASSERT_TRUE(eventually([&] { return recorded_evaluations(pristine_) >= 4000; }, milliseconds(60000))) << run.err();
    run.kill(SIGTERM);
    ASSERT_EQ(run.wait(milliseconds(30000)), 1) << run.err();
    ASSERT_TRUE(fs::exists(pristine_ / coordinator::kPreviousCheckpointFile));
    newest_ = coordinator::read_checkpoint_file(pristine_ / coordinator::kCheckpointFile)->evaluations();
    previous_ = coordinator::read_checkpoint_file(pristine_ / coordinator::kPreviousCheckpointFile)->evaluations();
    ASSERT_LT(previous_, newest_);
    ASSERT_LT(newest_, kBudget);
  }

  // A copy of the interrupted run, for one variant.
  fs::path copy(const std::string& name) {
    const fs::path dir = env_.dir() / name;
    fs::copy(pristine_, dir, fs::copy_options::recursive);
    return dir;
  }

  // `evo run JOB --resume` (or other flags) into `dir`.
  std::unique_ptr<Process> resume(const std::string& label, const fs::path& dir,
                                  const std::string& how = "--resume") {
    // --restartable is the supervisors' flag, on `evo coordinator`.
    std::vector<std::string> args =
        how == "--restartable"
            ? std::vector<std::string>{"coordinator", job_.string(), "--run-dir", dir.string()}
            : std::vector<std::string>{"run", job_.string(), "--workers", "1", "--run-dir", dir.string()};
    if (!how.empty()) args.push_back(how);
    auto p = std::make_unique<Process>(env_.dir(), label, args);
    p->wait(milliseconds(120000));
    return p;
  }

  TestEnv env_;
  fs::path job_;
  fs::path pristine_;
  std::uint64_t newest_{0};
  std::uint64_t previous_{0};
};

TEST_F(DamagedCheckpoints, EveryDamagedNewestFallsBackToThePreviousAndEndsAsAnUndamagedResume) {
  const fs::path reference = copy("reference");
  auto undamaged = resume("reference", reference);
  ASSERT_EQ(undamaged->wait(milliseconds(1)), 0) << undamaged->err();
  EXPECT_THAT(undamaged->err(), ::testing::Not(HasSubstr("previous checkpoint")));
  const std::string reference_stats = read_file(reference / "stats.csv");
  const std::string reference_jsonl = read_file(reference / "stats.jsonl");
  const std::string reference_migrations = read_file(reference / "migrations.csv");

  const std::string good = read_file(pristine_ / coordinator::kCheckpointFile);
  std::map<std::string, std::string> variants;
  for (const std::size_t offset : {std::size_t{0}, std::size_t{9}, std::size_t{13}, std::size_t{17}, std::size_t{25},
                                   std::size_t{33}, coordinator::kCheckpointHeaderBytes,
                                   coordinator::kCheckpointHeaderBytes + 1, good.size() / 4, good.size() / 2,
                                   3 * good.size() / 4, good.size() - 1}) {
    std::string bytes = good;
    bytes[offset] = static_cast<char>(bytes[offset] ^ 0x04);
    variants["flip-" + std::to_string(offset)] = bytes;
  }
  const std::vector<std::size_t> ends = field_boundaries(good.substr(coordinator::kCheckpointHeaderBytes));
  ASSERT_GE(ends.size(), 8u);  // spec, model, evaluations, the file sizes, ...
  variants["cut-header"] = good.substr(0, coordinator::kCheckpointHeaderBytes);
  for (std::size_t i = 0; i + 1 < ends.size(); ++i) {
    variants["cut-field-" + std::to_string(i + 1)] = good.substr(0, coordinator::kCheckpointHeaderBytes + ends[i]);
  }
  variants["empty"] = "";

  for (const auto& [name, bytes] : variants) {
    SCOPED_TRACE(name);
    const fs::path dir = copy(name);
    write_bytes(dir / coordinator::kCheckpointFile, bytes);
    auto resumed = resume(name, dir);
    ASSERT_EQ(resumed->wait(milliseconds(1)), 0) << resumed->err();
    EXPECT_THAT(resumed->err(), HasSubstr("resuming from the previous checkpoint, " +
                                          (dir / coordinator::kPreviousCheckpointFile).string() + ", at " +
                                          std::to_string(previous_) + " evaluations"));
    EXPECT_THAT(resumed->err(), HasSubstr("resumed from the checkpoint at " + std::to_string(previous_)));
    EXPECT_EQ(read_file(dir / coordinator::kRefusedCheckpointFile), bytes);  // kept for a look
    EXPECT_EQ(summary_value(dir, "evaluations"), static_cast<double>(kBudget));
    EXPECT_EQ(summary_value(dir, "resumed_from"), static_cast<double>(previous_));
    // Same seed, one worker: the run from the older checkpoint is the same run.
    EXPECT_EQ(read_file(dir / "stats.csv"), reference_stats);
    EXPECT_EQ(read_file(dir / "stats.jsonl"), reference_jsonl);
    EXPECT_EQ(read_file(dir / "migrations.csv"), reference_migrations);
    // The next generation kept is a good one: a second resume of the finished run reads it.
    EXPECT_EQ(coordinator::read_checkpoint_file(dir / coordinator::kCheckpointFile)->evaluations(), kBudget);
    EXPECT_NO_THROW(coordinator::read_checkpoint_file(dir / coordinator::kPreviousCheckpointFile));
    fs::remove_all(dir);
  }
}

TEST_F(DamagedCheckpoints, BothGenerationsDamagedAreRefusedWithExitTwoAndChangeNothing) {
  const fs::path dir = copy("both");
  const std::string good = read_file(pristine_ / coordinator::kCheckpointFile);
  write_bytes(dir / coordinator::kCheckpointFile, good.substr(0, good.size() / 2));
  std::string previous = read_file(pristine_ / coordinator::kPreviousCheckpointFile);
  previous[previous.size() / 2] = static_cast<char>(previous[previous.size() / 2] ^ 0x20);
  write_bytes(dir / coordinator::kPreviousCheckpointFile, previous);
  const auto before = snapshot(dir);

  for (const std::string how : {"--resume", "--restartable"}) {
    SCOPED_TRACE(how);
    auto refused = resume(how.substr(2), dir, how);
    EXPECT_EQ(refused->wait(milliseconds(1)), 2) << refused->err();
    EXPECT_THAT(refused->err(), HasSubstr((dir / coordinator::kCheckpointFile).string() + ": cut short: the body is"));
    EXPECT_THAT(refused->err(), HasSubstr("; and the previous generation, " +
                                          (dir / coordinator::kPreviousCheckpointFile).string() +
                                          ": body checksum mismatch"));
    EXPECT_THAT(refused->err(), HasSubstr("--overwrite starts it afresh"));
    EXPECT_EQ(snapshot(dir), before);
  }
  auto plain = resume("plain", dir, "");
  EXPECT_EQ(plain->wait(milliseconds(1)), 2) << plain->err();
  EXPECT_THAT(plain->err(), HasSubstr("holds a run of job ck-faults (INTERRUPTED, checkpoint damaged)"));
  EXPECT_EQ(snapshot(dir), before);
}

TEST(FinishedRuns, AResumeOfAFinishedRunWritesNoRowASecondTime) {
  TestEnv env("checkpoint-done-resume");
  const auto job = env.write_file("job.textproto", job_text("ck-done"));
  const auto dir = env.dir() / "run";
  Process first(env.dir(), "first", {"run", job.string(), "--workers", "1", "--run-dir", dir.string()});
  ASSERT_EQ(first.wait(milliseconds(120000)), 0) << first.err();
  const std::string stats = read_file(dir / "stats.csv");
  const std::string jsonl = read_file(dir / "stats.jsonl");
  const std::string migrations = read_file(dir / "migrations.csv");
  const auto points = stats_points(dir);
  ASSERT_GT(points.size(), 100u);
  EXPECT_EQ(points.back().first, kBudget);
  for (std::size_t i = 1; i < points.size(); ++i) {
    EXPECT_LT(points[i - 1], points[i]) << "row " << i << " repeats a point";
  }
  // Restarted by a supervisor after DONE, twice.
  for (const std::string label : {"again", "and-again"}) {
    Process again(env.dir(), label, {"coordinator", job.string(), "--run-dir", dir.string(), "--restartable"});
    ASSERT_EQ(again.wait(milliseconds(60000)), 0) << again.err();
    EXPECT_THAT(again.out(), HasSubstr("ck-done: DONE (budget), 20000 of 20000 evaluations"));
    EXPECT_EQ(read_file(dir / "stats.csv"), stats);
    EXPECT_EQ(read_file(dir / "stats.jsonl"), jsonl);
    EXPECT_EQ(read_file(dir / "migrations.csv"), migrations);
  }
}

}  // namespace
}  // namespace evo::testing
