// docs/problems.md is what `evo problems --markdown` prints for the built-in problems: the
// parameters' documentation lives in their declarations, and the page cannot go stale.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "proto/options.pb.h"
#include "sim/problems/builtin.hpp"
#include "sim/problems/catalogue.hpp"

namespace {

TEST(DocsProblems, TheProblemsPageIsWhatTheCatalogueGenerates) {
  std::ifstream in(std::filesystem::path(EVO_TEST_SOURCE_DIR) / "docs" / "problems.md");
  std::ostringstream page;
  page << in.rdbuf();
  EXPECT_EQ(page.str(), evo::sim::problems_markdown(evo::sim::builtin_problems()))
      << "docs/problems.md is stale: run build/cli/evo problems --markdown > docs/problems.md";
}

TEST(DocsProblems, EveryTypedParameterIsDocumented) {
  const auto& registry = evo::sim::builtin_problems();
  const std::string page = evo::sim::problems_markdown(registry);
  EXPECT_NE(page.find("| `dimension` | int32 | 10 | [1, 100000] |  | Number of genes. |"),
            std::string::npos);
  EXPECT_NE(page.find("| `millis` | double | 5 | [0, 60000] | ms |"), std::string::npos);
  for (const auto& [name, summary] : registry.list()) {
    if (const auto* params = registry.params_descriptor(name)) {
      for (int i = 0; i < params->field_count(); ++i) {
        const auto& options = params->field(i)->options();
        EXPECT_TRUE(options.HasExtension(evo::proto::param))
            << name << "." << params->field(i)->name() << " has no (param) option";
        EXPECT_FALSE(options.GetExtension(evo::proto::param).doc().empty())
            << name << "." << params->field(i)->name() << " has no doc";
      }
    }
  }
}

}  // namespace
