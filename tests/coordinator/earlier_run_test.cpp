// earlier_run.hpp: what a folder holds of an earlier run, how it is described, and that
// removing it takes exactly evo's files.
#include "coordinator/earlier_run.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "tests/support/harness.hpp"

namespace evo::coordinator {
namespace {

namespace fs = std::filesystem;
using ::testing::ElementsAre;

void touch(const fs::path& path, const std::string& text = "x\n") {
  fs::create_directories(path.parent_path());
  std::ofstream(path) << text;
}

class EarlierRunTest : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = testing::make_temp_dir("evo-earlier-run"); }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(EarlierRunTest, AMissingOrEmptyFolderOrOneWithOnlyTheUsersFilesHoldsNoRun) {
  EXPECT_TRUE(find_earlier_run(dir_ / "absent").empty());
  EXPECT_TRUE(find_earlier_run(dir_).empty());
  touch(dir_ / "notes.txt");
  touch(dir_ / "s0" / "notes.txt");  // s<k> counts only if it holds run files
  touch(dir_ / "plots" / "fitness.svg");
  EXPECT_TRUE(find_earlier_run(dir_).empty());
}

TEST_F(EarlierRunTest, ListsEvosFilesTemporariesReplaysAndShardFoldersOnly) {
  for (const char* name : {"stats.csv", "checkpoint.pb.tmp", "best_path.svg", "best_path_joints.svg",
                           "report.html", "notes.txt", "stats.csv.bak"}) {
    touch(dir_ / name);
  }
  touch(dir_ / "s1" / "stats.csv");
  const EarlierRun earlier = find_earlier_run(dir_);
  EXPECT_THAT(earlier.entries,
              ElementsAre(dir_ / "best_path.svg", dir_ / "best_path_joints.svg",
                          dir_ / "checkpoint.pb.tmp", dir_ / "report.html", dir_ / "s1",
                          dir_ / "stats.csv"));
  EXPECT_FALSE(earlier.spec.has_value());
  EXPECT_EQ(earlier.describe(), "a run (no checkpoint)");
  remove_earlier_run(earlier);
  EXPECT_TRUE(find_earlier_run(dir_).empty());
  EXPECT_TRUE(fs::exists(dir_ / "notes.txt"));
  EXPECT_TRUE(fs::exists(dir_ / "stats.csv.bak"));
  EXPECT_FALSE(fs::exists(dir_ / "s1"));
}

TEST_F(EarlierRunTest, DescribesTheJobItsStateAndItsCheckpoint) {
  touch(dir_ / "job.textproto", "name: \"ring\"\nproblem { name: \"bench.sinc\" }\n");
  touch(dir_ / "summary.json", "{\n \"job\": \"ring\",\n \"state\": \"INTERRUPTED\"\n}\n");
  EarlierRun earlier = find_earlier_run(dir_);
  ASSERT_TRUE(earlier.spec.has_value());
  EXPECT_EQ(earlier.job, "ring");
  EXPECT_EQ(earlier.describe(), "a run of job ring (INTERRUPTED)");
  EXPECT_EQ(earlier_run_refusal(earlier),
            "run folder " + dir_.string() +
                " holds a run of job ring (INTERRUPTED): --resume continues it, --overwrite replaces it "
                "(removing its 2 files and folders, nothing else), or --run-dir names another folder");
  // A job file this build cannot read and a corrupt checkpoint: still a run, named by its summary.
  touch(dir_ / "job.textproto", "name: \"ring\" problem { no_such_field: 1 }\n");
  touch(dir_ / "checkpoint.pb", "not a checkpoint");
  earlier = find_earlier_run(dir_);
  EXPECT_FALSE(earlier.spec.has_value());
  EXPECT_FALSE(earlier.checkpoint_evaluations.has_value());
  EXPECT_TRUE(earlier.checkpoint_damaged);
  EXPECT_EQ(earlier.describe(), "a run of job ring (INTERRUPTED, checkpoint damaged)");
  EXPECT_EQ(earlier.entries.size(), 3u);
}

}  // namespace
}  // namespace evo::coordinator
