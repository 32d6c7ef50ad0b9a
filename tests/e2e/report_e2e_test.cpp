// The run folder's HTML report, end to end: a real job (coordinator + 2 workers over DDS)
// writes report.html; headless Chromium opens it from disk (no network), its DOM has every
// section with the job's own values, and a screenshot is taken.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>

#include "tests/support/harness.hpp"

namespace evo::testing {
namespace {

using std::chrono::milliseconds;
using ::testing::HasSubstr;

std::string find_chromium() {
  for (const char* name : {"chromium-headless-shell", "chromium", "chromium-browser"}) {
    for (const char* dir : {"/usr/bin", "/usr/local/bin", "/snap/bin"}) {
      const std::filesystem::path path = std::filesystem::path(dir) / name;
      if (std::filesystem::exists(path)) return path.string();
    }
  }
  return "";
}

// Runs `chromium --headless ... extra file://report` with output to `out`; true if it exited 0.
bool chromium(const std::string& binary, const std::filesystem::path& report, const std::string& extra,
              const std::filesystem::path& out) {
  const std::string command = "timeout 90 '" + binary +
                              "' --headless --no-sandbox --disable-gpu --disable-dev-shm-usage "
                              "--no-first-run --window-size=1000,2600 " + extra + " 'file://" +
                              report.string() + "' > '" + out.string() + "' 2>'" + out.string() + ".err'";
  return std::system(command.c_str()) == 0;
}

TEST(Report, HeadlessChromiumRendersEverySectionOfARealRun) {
  const std::string browser = find_chromium();
  if (browser.empty()) GTEST_SKIP() << "no chromium-headless-shell or chromium (scripts/setup.sh installs it)";
  TestEnv env("report");
  const auto job = env.write_file("job.textproto",
                                  "name: \"report-job\"\n"
                                  "problem { name: \"bench.cost\" bench_cost { millis: 2 } }\n"
                                  "demes { count: 3 size: 20 engine { steady_state { in_flight: 4 } } }\n"
                                  "migration { topology: RING interval: 300 count: 2 }\n"
                                  "budget { evaluations: 3000 }\nseed: 4\n");
  const auto run_dir = env.dir() / "run";
  Process run(env.dir(), "run", {"run", job.string(), "--workers", "2", "--run-dir", run_dir.string(), "--quiet"});
  ASSERT_EQ(run.wait(milliseconds(60000)), 0) << run.err();
  const auto report = run_dir / "report.html";
  ASSERT_TRUE(std::filesystem::exists(report));

  const auto dom = env.dir() / "dom.html";
  ASSERT_TRUE(chromium(browser, report, "--dump-dom", dom)) << read_file(dom.string() + ".err");
  const std::string html = read_file(dom);
  for (const char* id : {"summary", "fitness", "migrations", "workers", "best"}) {
    EXPECT_THAT(html, HasSubstr("id=\"" + std::string(id) + "\"")) << id;
  }
  EXPECT_THAT(html, HasSubstr("report-job (bench.cost)"));
  EXPECT_THAT(html, HasSubstr("<td>3000</td>"));            // evaluations in the summary table
  EXPECT_EQ(count_of(html, "<tr class=\"worker\">"), 2u);    // both workers in the table
  const double migrations = json_number(read_file(run_dir / "summary.json"), "migrations").value_or(-1);
  EXPECT_GT(migrations, 0);
  EXPECT_EQ(count_of(html, "class=\"migration\""), static_cast<std::size_t>(migrations));
  EXPECT_EQ(count_of(html, "<polyline"), 3u * 2u + 1u);      // best + mean per deme, mean load
  for (const char* remote : {"src=\"http", "href=\"http", "url(http", "@import"}) {
    EXPECT_THAT(html, ::testing::Not(HasSubstr(remote))) << "the report must load nothing: " << remote;
  }

  const auto png = env.dir() / "report.png";
  ASSERT_TRUE(chromium(browser, report, "--screenshot='" + png.string() + "'", env.dir() / "shot.log"))
      << read_file(env.dir() / "shot.log.err");
  const std::string image = read_file(png);
  ASSERT_GT(image.size(), 24u);
  EXPECT_EQ(image.substr(1, 3), "PNG");
  auto be32 = [&](std::size_t at) {
    return (static_cast<unsigned char>(image[at]) << 24) | (static_cast<unsigned char>(image[at + 1]) << 16) |
           (static_cast<unsigned char>(image[at + 2]) << 8) | static_cast<unsigned char>(image[at + 3]);
  };
  EXPECT_EQ(be32(16), 1000);  // IHDR width and height: the window
  EXPECT_EQ(be32(20), 2600);
  EXPECT_GT(image.size(), 40000u) << "a blank page compresses to a few kB";
}

}  // namespace
}  // namespace evo::testing
