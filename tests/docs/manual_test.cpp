// The manual as a reader meets it: the README stays short, every link and every examples/
// path the README and docs/ name exists, nothing points outside the repository, and no
// dated diary line is left in the README, the manual or the code's comments.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

const fs::path kRoot = EVO_TEST_SOURCE_DIR;

std::string read_all(const fs::path& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// README.md and every page under docs/.
std::vector<fs::path> manual_pages() {
  std::vector<fs::path> pages = {kRoot / "README.md"};
  for (const auto& entry : fs::recursive_directory_iterator(kRoot / "docs")) {
    if (entry.path().extension() == ".md") pages.push_back(entry.path());
  }
  return pages;
}

// The repository's own text files (sources, scripts, docs, examples), without build trees,
// .git and CI tooling.
std::vector<fs::path> repository_files() {
  const std::set<std::string> skipped = {".git", ".ci", "build", "build-fuzz"};
  const std::set<std::string> text = {".cpp", ".hpp", ".h", ".c", ".proto", ".py", ".sh", ".md",
                                      ".txt", ".cmake", ".textproto", ".set", ".yaml", ".xml",
                                      ".service", ".idl", ".in", ""};
  std::vector<fs::path> files;
  for (auto it = fs::recursive_directory_iterator(kRoot); it != fs::recursive_directory_iterator(); ++it) {
    const std::string name = it->path().filename().string();
    if (it->is_directory() && (skipped.count(name) || name.rfind("build", 0) == 0)) {
      it.disable_recursion_pending();
      continue;
    }
    if (it->is_regular_file() && text.count(it->path().extension().string())) files.push_back(it->path());
  }
  return files;
}

TEST(Manual, TheReadmeIsAtMostTwoHundredLines) {
  const std::string readme = read_all(kRoot / "README.md");
  const auto lines = std::count(readme.begin(), readme.end(), '\n');
  EXPECT_LE(lines, 200);
  EXPECT_GE(lines, 40);  // and still says something
}

TEST(Manual, EveryRelativeLinkInTheReadmeAndTheDocsExists) {
  const std::regex link(R"(\]\(([^)#:\s]+)(#[^)]*)?\))");
  int checked = 0;
  for (const fs::path& page : manual_pages()) {
    const std::string text = read_all(page);
    for (std::sregex_iterator it(text.begin(), text.end(), link), end; it != end; ++it) {
      const fs::path target = page.parent_path() / (*it)[1].str();
      EXPECT_TRUE(fs::exists(target)) << fs::relative(page, kRoot) << " links to " << (*it)[1].str();
      ++checked;
    }
  }
  EXPECT_GE(checked, 30);
}

TEST(Manual, EveryExamplesPathTheManualNamesExists) {
  const std::regex path(R"((examples/[A-Za-z0-9_./{}-]*[A-Za-z0-9_}]))");
  int checked = 0;
  for (const fs::path& page : manual_pages()) {
    const std::string text = read_all(page);
    for (std::sregex_iterator it(text.begin(), text.end(), path), end; it != end; ++it) {
      const std::string named = (*it)[1].str();
      if (named.find('{') != std::string::npos) continue;  // a pattern such as m{1..6}
      EXPECT_TRUE(fs::exists(kRoot / named)) << fs::relative(page, kRoot) << " names " << named;
      ++checked;
    }
  }
  EXPECT_GE(checked, 10);
}

// The folder beside a checkout that only CI tooling may name, spelt in two pieces so that
// this file does not name it.
const std::string kOutside = std::string("../") + "shared";

TEST(Manual, NothingPointsOutsideTheRepository) {
  for (const fs::path& file : repository_files()) {
    const std::string text = read_all(file);
    EXPECT_EQ(text.find(kOutside), std::string::npos) << fs::relative(file, kRoot);
  }
}

TEST(Manual, NoDatedDiaryLinesInTheManualOrTheCodesComments) {
  // A date in a comment or a page is a diary entry ("the runs before 2026-12-18"): findings
  // are written as they hold now.
  const std::regex date(R"(\b20[0-9]{2}-[01][0-9]-[0-3][0-9]\b)");
  for (const fs::path& file : repository_files()) {
    if (fs::relative(file, kRoot) == fs::path("tests/docs/manual_test.cpp")) continue;
    const std::string text = read_all(file);
    std::smatch found;
    EXPECT_FALSE(std::regex_search(text, found, date))
        << fs::relative(file, kRoot) << " has a dated line: " << found.str();
  }
}

}  // namespace
