// Every example the repository ships, checked by the built CLI as a user would: `evo validate`
// on each job file and `evo experiment --dry-run` on each experiment set. A job that seeds
// from an earlier stage's run folder (initial_population.from_run) cannot validate before
// that stage has run: it is refused with exit 2, naming the field and the folder (its set
// file's `stage` lines run it seeded from the stage before). Every example folder has a
// README.md that names each of its job and set files, and every paper page names existing
// examples and a committed picture.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <regex>
#include <set>
#include <vector>

#include "tests/support/harness.hpp"

namespace evo::testing {
namespace {

using std::chrono::milliseconds;
using ::testing::HasSubstr;

std::vector<std::filesystem::path> examples(const std::string& extension) {
  std::vector<std::filesystem::path> out;
  const auto root = source_dir() / "examples";
  for (const auto& entry : std::filesystem::recursive_directory_iterator(root)) {
    // Plugins' examples need their plugin built and loaded (tests/e2e/plugin_e2e_test.cpp).
    if (entry.path().string().find("/plugins/") != std::string::npos) continue;
    if (entry.path().string().find("/genomes/") != std::string::npos) continue;
    if (entry.path().extension() == extension) out.push_back(entry.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

TEST(Examples, EveryJobFileValidatesOrNamesTheStageItSeedsFrom) {
  TestEnv env("examples-validate");
  int validated = 0, staged = 0;
  for (const auto& job : examples(".textproto")) {
    SCOPED_TRACE(job.string());
    Process validate(env.dir(), "validate", {"validate", job.string()});
    const auto code = validate.wait(milliseconds(60000));
    ASSERT_TRUE(code.has_value());
    const bool seeded = read_file(job).find("from_run:") != std::string::npos;
    if (seeded) {
      EXPECT_EQ(*code, 2) << validate.err();
      EXPECT_THAT(validate.err(), HasSubstr("initial_population.from_run: "));
      EXPECT_THAT(validate.err(), HasSubstr("is not a run folder"));
      ++staged;
    } else {
      EXPECT_EQ(*code, 0) << validate.err();
      ++validated;
    }
  }
  EXPECT_GE(validated, 40);
  EXPECT_GE(staged, 1);
}

TEST(Examples, EveryExperimentSetPassesADryRun) {
  TestEnv env("examples-sets");
  int checked = 0;
  for (const auto& set : examples(".set")) {
    SCOPED_TRACE(set.string());
    Process dry(env.dir(), "dry-run",
                {"experiment", set.string(), "--dry-run", "--out", (env.dir() / "out").string()});
    const auto code = dry.wait(milliseconds(60000));
    ASSERT_TRUE(code.has_value());
    EXPECT_EQ(*code, 0) << dry.err();
    ++checked;
  }
  EXPECT_GE(checked, 8);
}

TEST(Examples, EveryFolderHasAReadmeNamingEachOfItsJobsAndSets) {
  const auto root = source_dir() / "examples";
  std::set<std::filesystem::path> folders;
  for (const auto& extension : {".textproto", ".set"}) {
    for (const auto& file : examples(extension)) folders.insert(file.parent_path());
  }
  for (const char* paper : {"quickstart", "uf", "lgp-bipeds", "cpg", "gaits", "external"}) {
    EXPECT_EQ(folders.count(root / paper), 1u) << paper;
  }
  int named = 0;
  for (const auto& folder : folders) {
    SCOPED_TRACE(folder.string());
    const std::string readme = read_file(folder / "README.md");
    ASSERT_FALSE(readme.empty()) << "no README.md";
    for (const auto& entry : std::filesystem::directory_iterator(folder)) {
      const auto extension = entry.path().extension();
      if (extension != ".textproto" && extension != ".set") continue;
      EXPECT_NE(readme.find(entry.path().filename().string()), std::string::npos)
          << "README.md does not name " << entry.path().filename().string();
      ++named;
    }
  }
  EXPECT_GE(named, 60);
}

TEST(Examples, EveryPaperPageNamesExistingExamplesAndAPicture) {
  const auto root = source_dir();
  const std::regex path(R"(examples/[A-Za-z0-9_./-]*[A-Za-z0-9_])");
  const std::regex picture(R"(!\[[^\]]*\]\((img/[^)]+)\))");
  int pages = 0;
  for (const char* page : {"uf", "lgp-bipeds", "cpg", "gaits"}) {
    SCOPED_TRACE(page);
    const auto file = root / "docs" / "papers" / (std::string(page) + ".md");
    const std::string text = read_file(file);
    ASSERT_FALSE(text.empty());
    EXPECT_NE(text.find("\n## Headlines\n"), std::string::npos);
    EXPECT_TRUE(std::filesystem::is_directory(root / "examples" / page));
    int named = 0;
    for (std::sregex_iterator it(text.begin(), text.end(), path), end; it != end; ++it) {
      const std::string name = it->str();
      // A glob or a brace list names several files (examples/cpg/genomes/method3_phase{1,2}...).
      const auto after = static_cast<std::size_t>(it->position() + it->length());
      if (after < text.size() && (text[after] == '{' || text[after] == '*')) continue;
      EXPECT_TRUE(std::filesystem::exists(root / name)) << name;
      ++named;
    }
    EXPECT_GE(named, 5);
    int pictures = 0;
    for (std::sregex_iterator it(text.begin(), text.end(), picture), end; it != end; ++it) {
      const auto image = file.parent_path() / (*it)[1].str();
      EXPECT_TRUE(std::filesystem::exists(image)) << image;
      EXPECT_GT(read_file(image).size(), 1000u) << image;
      ++pictures;
    }
    EXPECT_GE(pictures, 1);
    ++pages;
  }
  EXPECT_EQ(pages, 4);
}

}  // namespace
}  // namespace evo::testing
