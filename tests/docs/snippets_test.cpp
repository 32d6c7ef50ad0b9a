// The manual's code is the code the tests build and run: every code block in docs/*.md that
// follows a `<!-- snippet: PATH -->` line must equal the file PATH of the source tree, byte
// for byte, so a tutorial cannot drift from the examples its tests use.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;

std::string read_all(const fs::path& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(DocsSnippets, EverySnippetEqualsTheFileItNames) {
  const fs::path root = EVO_TEST_SOURCE_DIR;
  const std::string marker = "<!-- snippet: ";
  int snippets = 0;
  for (const auto& entry : fs::directory_iterator(root / "docs")) {
    if (entry.path().extension() != ".md") continue;
    const std::string doc = read_all(entry.path());
    for (std::size_t at = doc.find(marker); at != std::string::npos;
         at = doc.find(marker, at + 1)) {
      const std::size_t name_end = doc.find(" -->", at);
      ASSERT_NE(name_end, std::string::npos) << entry.path();
      const std::string name = doc.substr(at + marker.size(), name_end - at - marker.size());
      const std::size_t fence = doc.find("```", name_end);
      const std::size_t body = doc.find('\n', fence) + 1;
      const std::size_t close = doc.find("\n```", body);
      ASSERT_TRUE(fence != std::string::npos && close != std::string::npos)
          << entry.path() << ": snippet " << name << " has no code block";
      const std::string block = doc.substr(body, close + 1 - body);
      ASSERT_TRUE(fs::exists(root / name)) << entry.path() << ": snippet " << name;
      EXPECT_EQ(block, read_all(root / name))
          << entry.path().filename() << ": the snippet of " << name << " differs from the file";
      ++snippets;
    }
  }
  EXPECT_GE(snippets, 3);
}

}  // namespace
