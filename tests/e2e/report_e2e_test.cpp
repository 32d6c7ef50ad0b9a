// The run folder's HTML report, end to end: real jobs (coordinator + 2 workers over DDS)
// write report.html; headless Chromium opens it from disk (no network) and a probe script,
// run after layout, writes into the DOM what the page shows (the summary's rows, the worker
// table's cells, the replay's picture and measures) and every element that overflows its
// frame; the test asserts on those values and takes a screenshot.
//
// Chromium is part of the test setup (scripts/setup.sh installs chromium-headless-shell):
// without it these tests fail, they do not skip.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "tests/support/harness.hpp"

namespace evo::testing {
namespace {

using std::chrono::milliseconds;
using ::testing::HasSubstr;
using ::testing::MatchesRegex;

std::string find_chromium() {
  for (const char* name : {"chromium-headless-shell", "chromium", "chromium-browser"}) {
    for (const char* dir : {"/usr/bin", "/usr/local/bin", "/usr/lib/chromium", "/snap/bin"}) {
      const std::filesystem::path path = std::filesystem::path(dir) / name;
      if (std::filesystem::exists(path)) return path.string();
    }
  }
  return "";
}

// Runs `chromium --headless ... extra file://page` at `width` x `height` with output to
// `out`; true if it exited 0.
bool chromium(const std::string& binary, const std::filesystem::path& page, const std::string& extra,
              const std::filesystem::path& out, int width = 1000, int height = 2600) {
  const std::string command = "timeout 90 '" + binary +
                              "' --headless --no-sandbox --disable-gpu --disable-dev-shm-usage "
                              "--no-first-run --hide-scrollbars --window-size=" + std::to_string(width) + "," +
                              std::to_string(height) + " " + extra + " 'file://" + page.string() + "' > '" +
                              out.string() + "' 2>'" + out.string() + ".err'";
  return std::system(command.c_str()) == 0;
}

// Appended to a copy of report.html: after the load event (pictures decoded, layout done) it
// writes a <pre id="layout-probe"> of tab-separated lines:
//   overflow  what  how           an element wider than its box (scrollWidth > clientWidth),
//                                 reaching outside its section, or SVG text outside its SVG
//   summary   key  class  name  value     a row of the summary table
//   worker-head  cells  names  names      the worker table's header: its first and last rows
//   worker-row  class  cells  values      a row of its body (cells counting colspans)
//   worker-foot  text             its footer
//   img  section  naturalWidth  naturalHeight  shownWidth
//   caption  text                 a figure's caption
//   measure  name  value          a name-value pair of the replay's measures
constexpr const char* kProbe = R"js(<script>
window.addEventListener('load', () => {
  const out = [];
  const where = el => el.tagName.toLowerCase() + (el.id ? '#' + el.id : '') +
      ' in #' + ((el.closest('section') || {}).id || 'body');
  const root = document.documentElement;
  if (root.scrollWidth > root.clientWidth) out.push(['overflow', 'page', root.scrollWidth + ' > ' + root.clientWidth]);
  for (const el of document.body.querySelectorAll('*')) {
    if (el.closest('svg') && el.tagName.toLowerCase() !== 'svg') continue;
    if (el.tagName === 'SCRIPT') continue;
    if (el.clientWidth > 0 && el.scrollWidth > el.clientWidth + 1) {
      out.push(['overflow', where(el), 'scrollWidth ' + el.scrollWidth + ' > clientWidth ' + el.clientWidth]);
    }
    const frame = el.parentElement.closest('section') || document.body;
    const a = el.getBoundingClientRect(), b = frame.getBoundingClientRect();
    if (a.width > 0 && (a.left < b.left - 1 || a.right > b.right + 1)) {
      out.push(['overflow', where(el), 'box ' + a.left + '..' + a.right + ' outside ' + b.left + '..' + b.right]);
    }
  }
  for (const t of document.querySelectorAll('svg text')) {
    const a = t.getBoundingClientRect(), b = t.ownerSVGElement.getBoundingClientRect();
    if (a.left < b.left - 1 || a.right > b.right + 1 || a.top < b.top - 1 || a.bottom > b.bottom + 1) {
      out.push(['overflow', 'svg text "' + t.textContent + '" in #' + t.closest('section').id,
                a.left + '..' + a.right + ' outside ' + b.left + '..' + b.right]);
    }
  }
  for (const tr of document.querySelectorAll('#summary tr')) {
    out.push(['summary', tr.dataset.key, tr.className, tr.cells[0].textContent, tr.cells[1].textContent]);
  }
  const table = document.getElementById('worker-table');
  const span = tr => Array.from(tr.cells).reduce((n, c) => n + c.colSpan, 0);
  if (table) {
    const head = table.tHead.rows;
    out.push(['worker-head', span(head[0]), Array.from(head[0].cells).map(c => c.textContent).join('|'),
              Array.from(head[head.length - 1].cells).map(c => c.textContent).join('|')]);
    for (const body of table.tBodies) for (const tr of body.rows) {
      out.push(['worker-row', tr.className, span(tr), Array.from(tr.cells).map(c => c.textContent).join('|')]);
    }
    if (table.tFoot) out.push(['worker-foot', table.tFoot.textContent]);
  }
  for (const img of document.images) {
    out.push(['img', img.closest('section').id, img.naturalWidth, img.naturalHeight,
              Math.round(img.getBoundingClientRect().width)]);
  }
  for (const c of document.querySelectorAll('figcaption')) out.push(['caption', c.textContent]);
  for (const dt of document.querySelectorAll('#replay-measures dt')) {
    out.push(['measure', dt.textContent, dt.nextElementSibling.textContent]);
  }
  const pre = document.createElement('pre');
  pre.id = 'layout-probe';
  pre.textContent = '\n' + out.map(r => r.join('\t')).join('\n') + '\n';
  document.body.appendChild(pre);
});
</script>
)js";

struct Probe {
  std::string dom;                             // the whole DOM after the probe ran
  std::vector<std::vector<std::string>> rows;  // the probe's lines, split on tabs

  std::vector<std::vector<std::string>> of(const std::string& kind) const {
    std::vector<std::vector<std::string>> out;
    for (const auto& r : rows) {
      if (!r.empty() && r[0] == kind) out.push_back(r);
    }
    return out;
  }
  // The summary's value for `key` ("" if it has no such row).
  std::string summary(const std::string& key) const {
    for (const auto& r : of("summary")) {
      if (r.size() == 5 && r[1] == key) return r[4];
    }
    return "";
  }
};

std::string unescape(std::string text) {
  for (const auto& [entity, c] : std::vector<std::pair<std::string, std::string>>{
           {"&lt;", "<"}, {"&gt;", ">"}, {"&quot;", "\""}, {"&nbsp;", " "}, {"&amp;", "&"}}) {
    for (auto at = text.find(entity); at != std::string::npos; at = text.find(entity, at + 1)) {
      text.replace(at, entity.size(), c);
    }
  }
  return text;
}

// Opens run_dir/report.html with the probe in Chromium at `width` and reads what it wrote.
Probe probe(const std::string& browser, const std::filesystem::path& run_dir, const TestEnv& env, int width) {
  const auto page = run_dir / "report-probe.html";
  std::ofstream(page) << read_file(run_dir / "report.html") << kProbe;
  const auto dom_path = env.dir() / ("dom-" + std::to_string(width) + ".html");
  Probe result;
  if (!chromium(browser, page, "--virtual-time-budget=5000 --dump-dom", dom_path, width)) {
    ADD_FAILURE() << "chromium failed: " << read_file(dom_path.string() + ".err");
    return result;
  }
  result.dom = read_file(dom_path);
  const auto begin = result.dom.find("<pre id=\"layout-probe\">");
  const auto end = result.dom.find("</pre>", begin);
  if (begin == std::string::npos || end == std::string::npos) {
    ADD_FAILURE() << "the probe wrote nothing into the DOM";
    return result;
  }
  std::istringstream lines(unescape(result.dom.substr(begin + 23, end - begin - 23)));
  for (std::string line; std::getline(lines, line);) {
    if (line.empty()) continue;
    std::vector<std::string> fields;
    std::istringstream parts(line);
    for (std::string field; std::getline(parts, field, '\t');) fields.push_back(field);
    result.rows.push_back(fields);
  }
  return result;
}

// The significant digits of a number as written ("-0.004975" has 4, "10,900" 3, "2.50" 3).
int significant_digits(const std::string& text) {
  const std::string mantissa = text.substr(0, text.find_first_of("eE"));
  std::string digits;
  for (char c : mantissa) {
    if (std::isdigit(static_cast<unsigned char>(c))) digits += c;
  }
  if (mantissa.find('.') == std::string::npos) digits.erase(digits.find_last_not_of('0') + 1);
  const auto first = digits.find_first_not_of('0');
  return first == std::string::npos ? 1 : static_cast<int>(digits.size() - first);
}

double plain(std::string text) {
  text.erase(std::remove(text.begin(), text.end(), ','), text.end());
  return std::stod(text);
}

// Nothing overflows, the headline figures are there and rounded, no zero counter is shown.
void expect_readable(const Probe& page, const std::filesystem::path& run_dir, const std::string& workers) {
  for (const auto& r : page.of("overflow")) {
    ADD_FAILURE() << "overflows its frame: " << r.at(1) << ": " << (r.size() > 2 ? r[2] : "");
  }
  const std::string summary = read_file(run_dir / "summary.json");
  EXPECT_EQ(page.summary("state"), "done (stopped by budget)");
  const double evaluations = json_number(summary, "evaluations").value_or(-1);
  EXPECT_EQ(plain(page.summary("evaluations").substr(0, page.summary("evaluations").find(' '))), evaluations);
  EXPECT_THAT(page.summary("evaluations"), MatchesRegex("[0-9,]+ of [0-9,]+ \\(100%\\)"));
  // The best to 6 significant digits, with the sense and the deme.
  const std::string best = page.summary("best");
  ASSERT_THAT(best, MatchesRegex("-?[0-9.]+(e[-+][0-9]+)? \\((maximised|minimised), deme [0-9]+\\)")) << best;
  const std::string best_number = best.substr(0, best.find(' '));
  EXPECT_LE(significant_digits(best_number), 6) << best;
  const double recorded = json_number(summary, "best").value_or(NAN);
  EXPECT_NEAR(std::stod(best_number), recorded, 1e-5 * std::max(1.0, std::abs(recorded))) << best;
  EXPECT_THAT(page.summary("time"),
              MatchesRegex("([0-9]\\.[0-9] s|[0-9]+ s|[0-9]+ min [0-9][0-9] s) \\([0-9.,]+ evaluations/s\\)"));
  const std::string rate = page.summary("time").substr(page.summary("time").find('(') + 1);
  EXPECT_LE(significant_digits(rate.substr(0, rate.find(' '))), 3) << rate;
  EXPECT_EQ(page.summary("workers"), workers);
  for (const auto& r : page.of("summary")) {
    ASSERT_EQ(r.size(), 5u);
    EXPECT_NE(r[4], "0") << r[3] << " is a zero counter";
    if (r[2] == "counter") {
      EXPECT_GT(plain(r[4]), 0) << r[3];
    }
    EXPECT_THAT(r[4], ::testing::Not(HasSubstr("00000"))) << r[3] << ": not rounded";
  }
}

// The worker table: every row has the header's columns, the footer says what tasks done and
// applied count, and the applied column adds up to the evaluations.
void expect_worker_table(const Probe& page, const std::filesystem::path& run_dir, std::size_t expected_workers) {
  const auto head = page.of("worker-head");
  ASSERT_EQ(head.size(), 1u);
  EXPECT_EQ(head[0].at(2),
            "worker|host|coordinator's count, at the end|worker's own count, last heartbeat");
  EXPECT_EQ(head[0].at(3), "applied|share|tasks done|failed|mean load");
  double applied = 0, share = 0;
  std::size_t workers = 0;
  for (const auto& r : page.of("worker-row")) {
    EXPECT_EQ(r.at(2), head[0].at(1)) << r.at(3);
    std::vector<std::string> cells;
    std::istringstream parts(r.at(3));
    for (std::string cell; std::getline(parts, cell, '|');) cells.push_back(cell);
    if (r.at(1) == "worker") {
      ++workers;
      ASSERT_EQ(cells.size(), 7u) << r.at(3);
      applied += plain(cells[2]);
      share += plain(cells[3].substr(0, cells[3].size() - 1));
      EXPECT_THAT(cells[3], MatchesRegex("[0-9.]+%"));
      // A worker without a recorded heartbeat shows a dash for the heartbeat's figures.
      EXPECT_THAT(cells[4], MatchesRegex("[0-9,]+|\u2013")) << "tasks done of " << cells[0];
      EXPECT_THAT(cells[6], MatchesRegex("[0-9.]+%|\u2013"));
      EXPECT_LE(significant_digits(cells[6]), 2) << cells[6];
    } else {
      EXPECT_EQ(r.at(1), "total");
      ASSERT_EQ(cells.size(), 5u) << r.at(3);
      EXPECT_EQ(cells[0], "all workers");
      EXPECT_EQ(plain(cells[1]), applied) << "the total row adds up the applied column";
      EXPECT_EQ(cells[2], "100%");
    }
  }
  EXPECT_EQ(workers, expected_workers);
  EXPECT_NEAR(share, 100, 1) << "the shares, rounded to 3 digits, add up to 100%";
  const std::string summary = read_file(run_dir / "summary.json");
  EXPECT_EQ(applied, json_number(summary, "evaluations").value_or(-1) - json_number(summary, "reused").value_or(0));
  const auto foot = page.of("worker-foot");
  ASSERT_EQ(foot.size(), 1u);
  EXPECT_THAT(foot[0].at(1), HasSubstr("tasks done: evaluations the worker finished"));
  EXPECT_THAT(foot[0].at(1), HasSubstr("applied: its results the coordinator applied to a deme"));
}

// A narrow window (640 px): the plots and the picture shrink to the page, tables wrap their
// text (never a number), still nothing overflows.
void expect_nothing_overflows_a_narrow_window(const std::string& browser, const std::filesystem::path& run_dir,
                                              const TestEnv& env) {
  const Probe page = probe(browser, run_dir, env, 640);
  EXPECT_FALSE(page.rows.empty());
  for (const auto& r : page.of("overflow")) {
    ADD_FAILURE() << "at 640 px, overflows its frame: " << r.at(1) << ": " << (r.size() > 2 ? r[2] : "");
  }
}

// A screenshot of the report: a PNG of the window's size with more than a blank page in it.
void expect_screenshot(const std::string& browser, const std::filesystem::path& report, const TestEnv& env,
                       const std::string& name) {
  const auto png = env.dir() / (name + ".png");
  ASSERT_TRUE(chromium(browser, report, "--screenshot='" + png.string() + "'", env.dir() / (name + ".log")))
      << read_file(env.dir() / (name + ".log.err"));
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

TEST(Report, HeadlessChromiumShowsAReadableReportOfARealRun) {
  const std::string browser = find_chromium();
  ASSERT_FALSE(browser.empty()) << "no chromium-headless-shell or chromium: scripts/setup.sh installs it";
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

  const Probe page = probe(browser, run_dir, env, 1000);
  ASSERT_FALSE(page.rows.empty());
  const std::string& html = page.dom;
  for (const char* id : {"summary", "fitness", "migrations", "workers", "best"}) {
    EXPECT_THAT(html, HasSubstr("id=\"" + std::string(id) + "\"")) << id;
  }
  EXPECT_THAT(html, ::testing::Not(HasSubstr("id=\"replay\"")));  // bench.cost has no replay
  EXPECT_THAT(html, HasSubstr("report-job (bench.cost)"));
  expect_readable(page, run_dir, "2");
  expect_worker_table(page, run_dir, 2);

  const double migrations = json_number(read_file(run_dir / "summary.json"), "migrations").value_or(-1);
  EXPECT_GT(migrations, 0);
  EXPECT_EQ(page.summary("migrations"), std::to_string(static_cast<long long>(migrations)));
  EXPECT_EQ(count_of(html, "class=\"migration\""), static_cast<std::size_t>(migrations));
  // Best and mean per deme in the gap plot and in the value plot, and the workers' mean load.
  EXPECT_EQ(count_of(html, "<polyline class=\"best\""), 2u * 3u);
  EXPECT_EQ(count_of(html, "<polyline class=\"mean\""), 2u * 3u);
  EXPECT_EQ(count_of(html, "<polyline"), 2u * 3u * 2u + 1u);
  EXPECT_THAT(html, HasSubstr("log scale"));
  for (const char* remote : {"src=\"http", "href=\"http", "url(http", "@import"}) {
    EXPECT_THAT(html, ::testing::Not(HasSubstr(remote))) << "the report must load nothing: " << remote;
  }

  expect_nothing_overflows_a_narrow_window(browser, run_dir, env);
  expect_screenshot(browser, report, env, "report");
}

// A robot problem: the report shows the replay of the best genome, its picture (embedded, so
// the page stays one file) under a title and its measures, rounded.
TEST(Report, HeadlessChromiumShowsARobotRunsReplayWithItsMeasures) {
  const std::string browser = find_chromium();
  ASSERT_FALSE(browser.empty()) << "no chromium-headless-shell or chromium: scripts/setup.sh installs it";
  TestEnv env("report-robot");
  const auto job = env.write_file(
      "job.textproto",
      "name: \"report-guard\"\n"
      "problem { name: \"uf.guard\"\n"
      "  uf_guard { degree: 1 arena: \"uf/arenas/guard.arena\" } }\n"
      "demes { count: 1 size: 10\n"
      "  engine { generational { tournament_size: 2 p_best: 0.7 crossover_probability: 0.8\n"
      "    mutation_probability: 1.0 elitism: 1 } }\n"
      "  variation { utility { method: SUF mutation_scale: 3 } } }\n"
      "migration { topology: NO_TOPOLOGY }\n"
      "budget { evaluations: 60 }\n"
      "seed: 6\n");
  const auto run_dir = env.dir() / "run";
  Process run(env.dir(), "run", {"run", job.string(), "--workers", "2", "--run-dir", run_dir.string(), "--quiet"});
  ASSERT_EQ(run.wait(milliseconds(120000)), 0) << run.err();
  ASSERT_TRUE(std::filesystem::exists(run_dir / "best_path.svg"));

  const Probe page = probe(browser, run_dir, env, 1000);
  ASSERT_FALSE(page.rows.empty());
  // Every worker that answered is in the table, with or without a recorded heartbeat.
  const std::size_t workers = count_of(read_file(run_dir / "summary.json"), "\"report-guard-");
  EXPECT_GE(workers, 1u);
  expect_readable(page, run_dir, std::to_string(workers));
  expect_worker_table(page, run_dir, workers);
  EXPECT_THAT(page.dom, HasSubstr("No migration happened (the job has one deme)"));

  const auto images = page.of("img");
  ASSERT_EQ(images.size(), 1u);
  EXPECT_EQ(images[0].at(1), "replay");
  EXPECT_GT(std::stoi(images[0].at(2)), 100) << "the picture decoded";
  EXPECT_GT(std::stoi(images[0].at(4)), 400) << "the picture is shown large enough to read";
  EXPECT_THAT(page.dom, HasSubstr("src=\"data:image/svg+xml;base64,"));
  const auto captions = page.of("caption");
  ASSERT_EQ(captions.size(), 1u);
  EXPECT_EQ(captions[0].at(1), "uf.guard: the best genome re-simulated with seed 0");

  const auto measures = page.of("measure");
  ASSERT_GE(measures.size(), 3u);  // the fitness and the problem's measures
  EXPECT_EQ(measures[0].at(1), "fitness");
  const double best = json_number(read_file(run_dir / "summary.json"), "best").value_or(NAN);
  EXPECT_NEAR(std::stod(measures[0].at(2)), best, 1e-5 * std::max(1.0, std::abs(best)));
  const std::string replay = read_file(run_dir / "best_path.json");
  for (std::size_t i = 1; i < measures.size(); ++i) {
    const std::string& value = measures[i].at(2);
    EXPECT_LE(significant_digits(value), 4) << measures[i].at(1) << " " << value;
    std::string key = measures[i].at(1);
    std::replace(key.begin(), key.end(), ' ', '_');
    const auto exact = json_number(replay, key);
    ASSERT_TRUE(exact.has_value()) << key;
    EXPECT_NEAR(std::stod(value), *exact, 1e-3 * std::max(1.0, std::abs(*exact))) << key;
  }
  expect_nothing_overflows_a_narrow_window(browser, run_dir, env);
  expect_screenshot(browser, run_dir / "report.html", env, "robot");
}

}  // namespace
}  // namespace evo::testing
